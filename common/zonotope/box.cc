#include "zonotope/box.h"

#include <sstream>
#include <stdexcept>
#include <utility>

namespace skyshield::zonotope {
namespace {

std::string Describe(const Eigen::VectorXd& v) {
  std::ostringstream out;
  out << '[' << v.transpose() << ']';
  return out.str();
}

}  // namespace

Box::Box(Eigen::VectorXd lower, Eigen::VectorXd upper) : lower_(std::move(lower)), upper_(std::move(upper)) {
  if (lower_.size() != upper_.size()) {
    throw std::invalid_argument("Box: lower has size " + std::to_string(lower_.size()) + " but upper has size " +
                                std::to_string(upper_.size()));
  }
  if (lower_.size() == 0) {
    throw std::invalid_argument("Box: dimension must be at least 1, got 0");
  }
  if (!lower_.allFinite() || !upper_.allFinite()) {
    throw std::invalid_argument("Box: non-finite corner, lower " + Describe(lower_) + ", upper " + Describe(upper_));
  }
  for (Eigen::Index i = 0; i < lower_.size(); ++i) {
    if (lower_[i] > upper_[i]) {
      throw std::invalid_argument("Box: lower[" + std::to_string(i) + "] = " + std::to_string(lower_[i]) +
                                  " exceeds upper[" + std::to_string(i) + "] = " + std::to_string(upper_[i]));
    }
  }
}

void Box::Assign(const Eigen::Ref<const Eigen::VectorXd>& lower, const Eigen::Ref<const Eigen::VectorXd>& upper) {
  const bool valid_in_place = lower.size() == lower_.size() && upper.size() == upper_.size() && lower.allFinite() &&
                              upper.allFinite() && (lower.array() <= upper.array()).all();
  if (!valid_in_place) {
    *this = Box(lower, upper);  // a new dimension, or the constructor's exception
    return;
  }
  lower_ = lower;
  upper_ = upper;
}

Box Box::FromCenterRadius(const Eigen::VectorXd& center, const Eigen::VectorXd& radius) {
  if (center.size() != radius.size()) {
    throw std::invalid_argument("Box::FromCenterRadius: center has size " + std::to_string(center.size()) +
                                " but radius has size " + std::to_string(radius.size()));
  }
  if (!center.allFinite() || !radius.allFinite()) {
    throw std::invalid_argument("Box::FromCenterRadius: non-finite center " + Describe(center) + " or radius " +
                                Describe(radius));
  }
  if ((radius.array() < 0.0).any()) {
    throw std::invalid_argument("Box::FromCenterRadius: negative radius " + Describe(radius));
  }
  return Box(center - radius, center + radius);
}

Eigen::VectorXd Box::center() const { return 0.5 * (lower_ + upper_); }

Eigen::VectorXd Box::radius() const { return (0.5 * (upper_ - lower_)).cwiseMax(0.0); }

bool Box::Contains(const Eigen::Ref<const Eigen::VectorXd>& p, double tol) const {
  if (p.size() != lower_.size()) {
    throw std::invalid_argument("Box::Contains: point has size " + std::to_string(p.size()) + ", box has dimension " +
                                std::to_string(lower_.size()));
  }
  for (Eigen::Index i = 0; i < p.size(); ++i) {
    // Written so that a NaN coordinate fails.
    if (!(p[i] >= lower_[i] - tol && p[i] <= upper_[i] + tol)) return false;
  }
  return true;
}

bool Box::ContainsBox(const Box& other) const {
  if (other.dimension() != dimension()) {
    throw std::invalid_argument("Box::ContainsBox: dimensions differ, " + std::to_string(other.dimension()) + " vs " +
                                std::to_string(dimension()));
  }
  return (other.lower_.array() >= lower_.array()).all() && (other.upper_.array() <= upper_.array()).all();
}

}  // namespace skyshield::zonotope
