#pragma once

#include <stdexcept>
#include <string>

#include "learning/learning_controller.h"

// Checkpoints of the learning controller as Protobuf (schema: learning/proto/policy_checkpoint.proto):
// weights, Adam state, counters, layer shapes and the sampling RNG's state.

namespace skyshield::learning {

/// A checkpoint that cannot be written, read, or used: I/O failure, wrong magic or version,
/// truncated or corrupted bytes (hash mismatch, unparsable message), or shapes that do not fit the
/// controller. what() says which.
class CheckpointError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Format version written by EncodePolicyCheckpoint.
inline constexpr unsigned kPolicyCheckpointFormatVersion = 1;

/// Serializes the state: a PolicyCheckpointFile envelope (magic, version, payload, FNV-1a 64 of the
/// payload) around a PolicyCheckpoint.
/// @throws CheckpointError if serialization fails.
std::string EncodePolicyCheckpoint(const LearnerState& state);

/// Parses and checks the envelope and the payload's internal consistency (sizes agree with the
/// layer shapes, the RNG state is present). Shapes are checked against a controller by
/// RestorePolicyCheckpoint.
/// @throws CheckpointError if the bytes are not a valid checkpoint of this format.
LearnerState DecodePolicyCheckpoint(const std::string& bytes);

/// Decodes and imports into *controller; all or nothing.
/// @throws CheckpointError if decoding fails or the checkpoint does not fit the controller (the
///         message names both shapes).
void RestorePolicyCheckpoint(const std::string& bytes, LearningController* controller);

/// Writes the controller's checkpoint to `path` (via a temporary file renamed into place).
/// @throws CheckpointError if the file cannot be written.
void SavePolicyCheckpoint(const LearningController& controller, const std::string& path);

/// Reads `path` and restores it into *controller; all or nothing.
/// @throws CheckpointError if the file cannot be read or RestorePolicyCheckpoint throws.
void LoadPolicyCheckpoint(const std::string& path, LearningController* controller);

}  // namespace skyshield::learning
