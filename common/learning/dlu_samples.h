#pragma once

#include <Eigen/Core>

#include "learning/experience_log.h"
#include "learning/learning_types.h"

// Training samples of the disturbance learning unit, paper §IV-C eq. (16)–(17).

namespace skyshield::learning {

/// n_i = (n_x + n_u) N + n_x + 2 (paper §IV-C), the regressor's input size, n_x the prediction model's state
/// size (6, or 8 with the attitude lag: the features grow with the state, as eq. (16) says).
/// @throws std::invalid_argument if horizon < 1 or state_dim is not 6 or 8.
int DluFeatureCount(int horizon, int state_dim = kStateSize);

/// Mean and population standard deviation of one disturbance component over N steps.
struct DisturbanceMoments {
  double mean = 0.0;
  double std = 0.0;
};

/// μ = Σ w_i / N, σ = sqrt(Σ (w_i − μ)² / N) (paper eq. (16)–(17): population std around the
/// window's own mean).
/// @throws std::invalid_argument if w is empty.
DisturbanceMoments ComputeDisturbanceMoments(const Eigen::Ref<const Eigen::RowVectorXd>& w);

/// Paper eq. (16), for disturbance dimension `dim` at time t:
///
///     S_I = [x_{t−N}ᵀ … x_tᵀ, u_{t−N}ᵀ … u_{t−1}ᵀ, μ_d, σ_d]
///
/// with μ_d, σ_d the moments of component `dim` of the last N *observed* disturbances
/// w_{t−N} … w_{t−1}. (The paper writes w_{t−i}, i = 0..N−1, which would include w_t; but w_t is
/// only known once x_{t+1} is, and it belongs to the target of eq. (17), so the input uses the N
/// disturbances before it.)
///
/// @param states n_x × (N+1): x_{t−N} … x_t, oldest first (n_x = 6 or 8).
/// @param inputs 3 × N: u_{t−N} … u_{t−1}.
/// @param disturbances 6 × N: w_{t−N} … w_{t−1}.
/// @param dim disturbance component in [0, 6).
/// @param features output, resized to DluFeatureCount(N).
/// @throws std::invalid_argument if the window sizes disagree (N >= 1) or dim is out of range.
void BuildDluFeatures(const Eigen::Ref<const Eigen::MatrixXd>& states,
                      const Eigen::Ref<const Eigen::MatrixXd>& inputs,
                      const Eigen::Ref<const Eigen::MatrixXd>& disturbances, int dim,
                      Eigen::VectorXd* features);

/// Paper eq. (17): S_O = [μ̂_d, σ̂_d], moments of component `dim` of w_t … w_{t+N−1}.
/// @param future_disturbances 6 × N: w_t … w_{t+N−1}.
/// @throws std::invalid_argument if the window is empty or dim is out of range.
DisturbanceMoments BuildDluTarget(const Eigen::Ref<const Eigen::MatrixXd>& future_disturbances,
                                  int dim);

/// Features for the prediction at the newest time T of the log (x_{T−N..T}, u_{T−N..T−1},
/// w_{T−N..T−1}).
/// @return false (features untouched) if the log holds fewer than N+1 states.
/// @throws std::invalid_argument as BuildDluFeatures.
bool BuildCurrentDluFeatures(const ExperienceLog& log, int horizon, int dim,
                             Eigen::VectorXd* features);

/// The sample taken at t = T − N that has just become trainable: its features (as
/// BuildCurrentDluFeatures gave them at t) and its target over w_t … w_{T−1}.
/// @return false (outputs untouched) if the log holds fewer than 2N+1 states.
/// @throws std::invalid_argument as BuildDluFeatures.
bool BuildTrainableDluSample(const ExperienceLog& log, int horizon, int dim,
                             Eigen::VectorXd* features, DisturbanceMoments* target);

}  // namespace skyshield::learning
