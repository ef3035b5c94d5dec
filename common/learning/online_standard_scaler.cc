#include "learning/online_standard_scaler.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace skyshield::learning {

OnlineStandardScaler::OnlineStandardScaler(int n_features) {
  if (n_features <= 0) {
    throw std::invalid_argument("OnlineStandardScaler: n_features must be > 0, got " +
                                std::to_string(n_features));
  }
  mean_ = Eigen::VectorXd::Zero(n_features);
  var_ = Eigen::VectorXd::Zero(n_features);
  scale_ = Eigen::VectorXd::Ones(n_features);
}

void OnlineStandardScaler::PartialFit(const Eigen::Ref<const Eigen::VectorXd>& x) {
  if (x.size() != mean_.size()) {
    throw std::invalid_argument("OnlineStandardScaler::PartialFit: x has " +
                                std::to_string(x.size()) + " features, expected " +
                                std::to_string(mean_.size()));
  }
  if (!x.allFinite()) {
    throw std::invalid_argument("OnlineStandardScaler::PartialFit: non-finite feature");
  }
  const double n = static_cast<double>(n_);
  const double n1 = n + 1.0;
  constexpr double eps = std::numeric_limits<double>::epsilon();
  for (Eigen::Index j = 0; j < mean_.size(); ++j) {
    const double last_sum = mean_(j) * n;
    const double mean = (last_sum + x(j)) / n1;
    double var;
    if (n_ == 0) {
      var = 0.0;
    } else {
      // sklearn: last_unnormalized + new_unnormalized (0 for one sample)
      //          + last_over_new_count / updated_count · (last_sum / last_over_new_count − new_sum)²
      const double d = last_sum / n - x(j);
      var = (var_(j) * n + n / n1 * d * d) / n1;
    }
    mean_(j) = mean;
    var_(j) = var;
    const double bound = n1 * eps * var + (n1 * mean * eps) * (n1 * mean * eps);
    scale_(j) = var <= bound ? 1.0 : std::sqrt(var);
  }
  ++n_;
}

void OnlineStandardScaler::Transform(const Eigen::Ref<const Eigen::VectorXd>& x,
                                     Eigen::VectorXd* z) const {
  if (x.size() != mean_.size()) {
    throw std::invalid_argument("OnlineStandardScaler::Transform: x has " +
                                std::to_string(x.size()) + " features, expected " +
                                std::to_string(mean_.size()));
  }
  *z = (x - mean_).cwiseQuotient(scale_);
}

Eigen::VectorXd OnlineStandardScaler::Transform(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  Eigen::VectorXd z;
  Transform(x, &z);
  return z;
}

void OnlineStandardScaler::Reset() {
  mean_.setZero();
  var_.setZero();
  scale_.setOnes();
  n_ = 0;
}

}  // namespace skyshield::learning
