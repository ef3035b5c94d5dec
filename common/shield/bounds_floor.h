#pragma once

#include <Eigen/Core>

namespace skyshield::shield {

/// What the verifier makes of the predictor's per-step bounds before the shield uses them (README "Hostile
/// samples and faults"): [lower, upper] clipped into the worst-case envelope [env_lower, env_upper], then every
/// interval narrower than `fraction` of the envelope's width widened about its centre to that width, kept
/// inside the envelope. Widening W only shrinks what the shield proves (every reachable set grows), so this is
/// sound; it stops a zero-width box (hostile, or a degenerate model) from proving almost anything.
/// @param fraction  in [0, 1]; 0 only clips.
/// @return true if the result differs from [lower, upper].
bool FloorAndClipBounds(const Eigen::Ref<const Eigen::VectorXd>& lower, const Eigen::Ref<const Eigen::VectorXd>& upper,
                        const Eigen::Ref<const Eigen::VectorXd>& env_lower, const Eigen::Ref<const Eigen::VectorXd>& env_upper,
                        double fraction, Eigen::VectorXd* out_lower, Eigen::VectorXd* out_upper);

}  // namespace skyshield::shield
