#include "zonotope/minkowski_difference.h"

#include <stdexcept>
#include <string>

namespace skyshield::zonotope {

std::optional<Box> BoxMinusZonotope(const Box& box, const Zonotope& z) {
  if (box.dimension() != z.dimension()) {
    throw std::invalid_argument("BoxMinusZonotope: box has dimension " + std::to_string(box.dimension()) +
                                ", zonotope has dimension " + std::to_string(z.dimension()));
  }
  const Eigen::VectorXd r = z.generators().cwiseAbs().rowwise().sum();
  const Eigen::VectorXd lower = box.lower() - z.center() + r;
  const Eigen::VectorXd upper = box.upper() - z.center() - r;
  if ((lower.array() > upper.array()).any()) return std::nullopt;
  return Box(lower, upper);
}

}  // namespace skyshield::zonotope
