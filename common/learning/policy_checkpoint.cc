#include "learning/policy_checkpoint.h"

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <sstream>

#include "learning/proto/policy_checkpoint.pb.h"

#include "util/shape_text.h"

namespace skyshield::learning {
namespace {

constexpr const char* kMagic = "skyshield.learning.PolicyCheckpoint";

// FNV-1a, 64 bit (Fowler, Noll, Vo).
std::uint64_t Fnv1a64(const std::string& bytes) {
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

template <typename Repeated>
Eigen::VectorXd ToVector(const Repeated& r) {
  Eigen::VectorXd v(r.size());
  for (int i = 0; i < r.size(); ++i) v(i) = r.Get(i);
  return v;
}

template <typename Repeated>
void FromVector(const Eigen::Ref<const Eigen::VectorXd>& v, Repeated* r) {
  r->Reserve(static_cast<int>(v.size()));
  for (Eigen::Index i = 0; i < v.size(); ++i) r->Add(v(i));
}


}  // namespace

std::string EncodePolicyCheckpoint(const LearnerState& state) {
  proto::PolicyCheckpoint ckpt;
  for (int s : state.layer_sizes) ckpt.add_layer_sizes(static_cast<std::uint32_t>(s));
  FromVector(state.parameters, ckpt.mutable_parameters());
  ckpt.mutable_adam()->set_step(state.adam_step);
  FromVector(state.adam_first_moment, ckpt.mutable_adam()->mutable_first_moment());
  FromVector(state.adam_second_moment, ckpt.mutable_adam()->mutable_second_moment());
  ckpt.set_trained_steps(static_cast<std::uint64_t>(state.trained_steps));
  ckpt.set_skipped_steps(static_cast<std::uint64_t>(state.skipped_steps));
  ckpt.set_rng_state(state.rng_state);
  FromVector(state.action_center, ckpt.mutable_action_center());
  FromVector(state.action_half_range, ckpt.mutable_action_half_range());

  proto::PolicyCheckpointFile file;
  file.set_magic(kMagic);
  file.set_format_version(kPolicyCheckpointFormatVersion);
  if (!ckpt.SerializeToString(file.mutable_payload())) {
    throw CheckpointError("policy checkpoint: serialization of the payload failed");
  }
  file.set_payload_fnv1a64(Fnv1a64(file.payload()));
  std::string out;
  if (!file.SerializeToString(&out)) {
    throw CheckpointError("policy checkpoint: serialization of the envelope failed");
  }
  return out;
}

LearnerState DecodePolicyCheckpoint(const std::string& bytes) {
  proto::PolicyCheckpointFile file;
  if (!file.ParseFromString(bytes)) {
    throw CheckpointError("policy checkpoint: not a checkpoint file (" +
                          std::to_string(bytes.size()) +
                          " bytes do not parse; truncated or corrupted?)");
  }
  if (file.magic() != kMagic) {
    throw CheckpointError("policy checkpoint: wrong magic '" + file.magic() + "', expected '" +
                          kMagic + "'");
  }
  if (file.format_version() != kPolicyCheckpointFormatVersion) {
    throw CheckpointError("policy checkpoint: format version " +
                          std::to_string(file.format_version()) + " is not the supported " +
                          std::to_string(kPolicyCheckpointFormatVersion));
  }
  if (Fnv1a64(file.payload()) != file.payload_fnv1a64()) {
    throw CheckpointError("policy checkpoint: payload hash mismatch (truncated or corrupted)");
  }
  proto::PolicyCheckpoint ckpt;
  if (!ckpt.ParseFromString(file.payload())) {
    throw CheckpointError("policy checkpoint: payload does not parse");
  }
  LearnerState s;
  for (std::uint32_t v : ckpt.layer_sizes()) {
    if (v == 0 || v > (1u << 20)) {
      throw CheckpointError("policy checkpoint: invalid layer width " + std::to_string(v));
    }
    s.layer_sizes.push_back(static_cast<int>(v));
  }
  if (s.layer_sizes.size() < 2) {
    throw CheckpointError("policy checkpoint: needs at least 2 layer sizes, got " +
                          util::ShapeText(s.layer_sizes));
  }
  // Expected parameter count from the shapes: Σ (in·out + out) + output width (log σ).
  std::int64_t expected = s.layer_sizes.back();
  for (size_t l = 0; l + 1 < s.layer_sizes.size(); ++l) {
    expected += static_cast<std::int64_t>(s.layer_sizes[l]) * s.layer_sizes[l + 1] +
                s.layer_sizes[l + 1];
  }
  if (ckpt.parameters_size() != expected || ckpt.adam().first_moment_size() != expected ||
      ckpt.adam().second_moment_size() != expected) {
    throw CheckpointError("policy checkpoint: layer sizes " + util::ShapeText(s.layer_sizes) + " need " +
                          std::to_string(expected) + " parameters, found " +
                          std::to_string(ckpt.parameters_size()) + " (moments " +
                          std::to_string(ckpt.adam().first_moment_size()) + ", " +
                          std::to_string(ckpt.adam().second_moment_size()) + ")");
  }
  if (ckpt.action_center_size() != kInputSize || ckpt.action_half_range_size() != kInputSize) {
    throw CheckpointError("policy checkpoint: action scaling must have 3 entries each");
  }
  if (ckpt.rng_state().empty()) {
    throw CheckpointError("policy checkpoint: missing RNG state");
  }
  const std::uint64_t max_count = static_cast<std::uint64_t>(INT64_MAX);
  if (ckpt.trained_steps() > max_count || ckpt.skipped_steps() > max_count) {
    throw CheckpointError("policy checkpoint: step counter out of range");
  }
  s.parameters = ToVector(ckpt.parameters());
  s.adam_step = ckpt.adam().step();
  s.adam_first_moment = ToVector(ckpt.adam().first_moment());
  s.adam_second_moment = ToVector(ckpt.adam().second_moment());
  s.trained_steps = static_cast<std::int64_t>(ckpt.trained_steps());
  s.skipped_steps = static_cast<std::int64_t>(ckpt.skipped_steps());
  s.rng_state = ckpt.rng_state();
  s.action_center = ToVector(ckpt.action_center());
  s.action_half_range = ToVector(ckpt.action_half_range());
  return s;
}

void RestorePolicyCheckpoint(const std::string& bytes, LearningController* controller) {
  const LearnerState state = DecodePolicyCheckpoint(bytes);
  try {
    controller->ImportState(state);
  } catch (const std::invalid_argument& e) {
    throw CheckpointError(std::string("policy checkpoint does not fit this controller: ") +
                          e.what());
  }
}

void SavePolicyCheckpoint(const LearningController& controller, const std::string& path) {
  const std::string bytes = EncodePolicyCheckpoint(controller.ExportState());
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw CheckpointError("policy checkpoint: cannot open '" + tmp + "' for writing");
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.flush();
    if (!out) throw CheckpointError("policy checkpoint: writing '" + tmp + "' failed");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw CheckpointError("policy checkpoint: cannot rename '" + tmp + "' to '" + path + "'");
  }
}

void LoadPolicyCheckpoint(const std::string& path, LearningController* controller) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CheckpointError("policy checkpoint: cannot open '" + path + "'");
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw CheckpointError("policy checkpoint: reading '" + path + "' failed");
  try {
    RestorePolicyCheckpoint(bytes, controller);
  } catch (const CheckpointError& e) {
    throw CheckpointError("'" + path + "': " + e.what());
  }
}

}  // namespace skyshield::learning
