#include "learning/dlu_samples.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace skyshield::learning {
namespace {

void CheckDim(const char* what, int dim) {
  if (dim < 0 || dim >= kStateSize) {
    throw std::invalid_argument(std::string(what) + ": disturbance dimension must be in [0, 6), got " +
                                std::to_string(dim));
  }
}

}  // namespace

int DluFeatureCount(int horizon, int state_dim) {
  if (horizon < 1) {
    throw std::invalid_argument("DluFeatureCount: horizon must be >= 1, got " +
                                std::to_string(horizon));
  }
  if (!IsModelStateSize(state_dim)) {
    throw std::invalid_argument("DluFeatureCount: state_dim must be 6 or 8, got " + std::to_string(state_dim));
  }
  return (state_dim + kInputSize) * horizon + state_dim + 2;
}

DisturbanceMoments ComputeDisturbanceMoments(const Eigen::Ref<const Eigen::RowVectorXd>& w) {
  if (w.size() == 0) {
    throw std::invalid_argument("ComputeDisturbanceMoments: empty window");
  }
  const double n = static_cast<double>(w.size());
  DisturbanceMoments m;
  m.mean = w.sum() / n;
  m.std = std::sqrt((w.array() - m.mean).square().sum() / n);
  return m;
}

void BuildDluFeatures(const Eigen::Ref<const Eigen::MatrixXd>& states,
                      const Eigen::Ref<const Eigen::MatrixXd>& inputs,
                      const Eigen::Ref<const Eigen::MatrixXd>& disturbances, int dim,
                      Eigen::VectorXd* features) {
  CheckDim("BuildDluFeatures", dim);
  const Eigen::Index N = inputs.cols();
  const Eigen::Index n_x = states.rows();
  if (N < 1 || !IsModelStateSize(n_x) || states.cols() != N + 1 ||
      inputs.rows() != kInputSize || disturbances.rows() != kStateSize ||
      disturbances.cols() != N) {
    throw std::invalid_argument(
        "BuildDluFeatures: expected states 6x(N+1) or 8x(N+1), inputs 3xN, disturbances 6xN with N >= 1, got "
        "states " + std::to_string(states.rows()) + "x" + std::to_string(states.cols()) +
        ", inputs " + std::to_string(inputs.rows()) + "x" + std::to_string(inputs.cols()) +
        ", disturbances " + std::to_string(disturbances.rows()) + "x" +
        std::to_string(disturbances.cols()));
  }
  features->resize(DluFeatureCount(static_cast<int>(N), static_cast<int>(n_x)));
  // x_h = [x_{t−N}ᵀ … x_tᵀ]: column-major storage of the n_x×(N+1) window is exactly that order.
  const Eigen::Index nx = n_x * (N + 1);
  const Eigen::Index nu = kInputSize * N;
  for (Eigen::Index c = 0; c <= N; ++c) features->segment(n_x * c, n_x) = states.col(c);
  for (Eigen::Index c = 0; c < N; ++c) {
    features->segment(nx + kInputSize * c, kInputSize) = inputs.col(c);
  }
  const DisturbanceMoments m = ComputeDisturbanceMoments(disturbances.row(dim));
  (*features)(nx + nu) = m.mean;
  (*features)(nx + nu + 1) = m.std;
}

DisturbanceMoments BuildDluTarget(const Eigen::Ref<const Eigen::MatrixXd>& future_disturbances,
                                  int dim) {
  CheckDim("BuildDluTarget", dim);
  if (future_disturbances.rows() != kStateSize || future_disturbances.cols() < 1) {
    throw std::invalid_argument("BuildDluTarget: expected 6xN disturbances with N >= 1, got " +
                                std::to_string(future_disturbances.rows()) + "x" +
                                std::to_string(future_disturbances.cols()));
  }
  return ComputeDisturbanceMoments(future_disturbances.row(dim));
}

bool BuildCurrentDluFeatures(const ExperienceLog& log, int horizon, int dim,
                             Eigen::VectorXd* features) {
  if (horizon < 1) {
    throw std::invalid_argument("BuildCurrentDluFeatures: horizon must be >= 1, got " +
                                std::to_string(horizon));
  }
  if (log.num_states() < horizon + 1) return false;
  BuildDluFeatures(log.States(horizon + 1), log.Inputs(horizon), log.Disturbances(horizon), dim,
                   features);
  return true;
}

bool BuildTrainableDluSample(const ExperienceLog& log, int horizon, int dim,
                             Eigen::VectorXd* features, DisturbanceMoments* target) {
  if (horizon < 1) {
    throw std::invalid_argument("BuildTrainableDluSample: horizon must be >= 1, got " +
                                std::to_string(horizon));
  }
  if (log.num_states() < 2 * horizon + 1) return false;
  // Taken at t = T − N: x_{t−N..t} skips the N newest states; u, w_{t−N..t−1} skip the N newest.
  BuildDluFeatures(log.States(horizon + 1, horizon), log.Inputs(horizon, horizon),
                   log.Disturbances(horizon, horizon), dim, features);
  *target = BuildDluTarget(log.Disturbances(horizon), dim);
  return true;
}

}  // namespace skyshield::learning
