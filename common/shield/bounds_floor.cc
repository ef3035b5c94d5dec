#include "shield/bounds_floor.h"

#include <algorithm>

namespace skyshield::shield {

bool FloorAndClipBounds(const Eigen::Ref<const Eigen::VectorXd>& lower, const Eigen::Ref<const Eigen::VectorXd>& upper,
                        const Eigen::Ref<const Eigen::VectorXd>& env_lower, const Eigen::Ref<const Eigen::VectorXd>& env_upper,
                        double fraction, Eigen::VectorXd* out_lower, Eigen::VectorXd* out_upper) {
  Eigen::VectorXd& lo = *out_lower;
  Eigen::VectorXd& hi = *out_upper;
  lo = lower.cwiseMax(env_lower).cwiseMin(env_upper);
  hi = upper.cwiseMax(env_lower).cwiseMin(env_upper);
  for (Eigen::Index i = 0; i < lo.size(); ++i) {
    const double width = fraction * (env_upper(i) - env_lower(i));
    if (hi(i) - lo(i) >= width) continue;
    const double centre = 0.5 * (lo(i) + hi(i));
    // Centred where possible; against an edge of the envelope, shifted inside it.
    lo(i) = std::max(env_lower(i), std::min(centre - 0.5 * width, env_upper(i) - width));
    hi(i) = std::min(env_upper(i), lo(i) + width);
  }
  return lo != lower || hi != upper;
}

}  // namespace skyshield::shield
