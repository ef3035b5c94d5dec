#include "learning/policy_checkpoint.h"

#include <cstdio>
#include <fstream>
#include <random>

#include <gtest/gtest.h>

#include "learning/proto/policy_checkpoint.pb.h"

namespace skyshield::learning {
namespace {

LearningControllerConfig Config(std::vector<int> hidden = {16, 12}) {
  LearningControllerConfig c;
  c.policy.hidden_sizes = std::move(hidden);
  return c;
}

// A controller that has trained and skipped a few steps.
LearningController Trained(const LearningControllerConfig& cfg = Config()) {
  LearningController c(cfg);
  for (int i = 0; i < 25; ++i) {
    const ActionProposal p = c.Propose(State::Constant(0.01 * i), State::Zero());
    c.Learn(p, Input(0.3, 0.01 * i, -0.02), i % 4 != 0);
  }
  return c;
}

void ExpectSameState(const LearnerState& a, const LearnerState& b) {
  EXPECT_EQ(a.layer_sizes, b.layer_sizes);
  EXPECT_EQ(a.parameters, b.parameters);
  EXPECT_EQ(a.adam_step, b.adam_step);
  EXPECT_EQ(a.adam_first_moment, b.adam_first_moment);
  EXPECT_EQ(a.adam_second_moment, b.adam_second_moment);
  EXPECT_EQ(a.trained_steps, b.trained_steps);
  EXPECT_EQ(a.skipped_steps, b.skipped_steps);
  EXPECT_EQ(a.rng_state, b.rng_state);
  EXPECT_EQ(a.action_center, b.action_center);
  EXPECT_EQ(a.action_half_range, b.action_half_range);
}

TEST(PolicyCheckpointTest, RoundTripIsExactAndTrainingContinuesIdentically) {
  LearningController original = Trained();
  const std::string bytes = EncodePolicyCheckpoint(original.ExportState());
  LearningControllerConfig other_seeds = Config();
  other_seeds.sampling_seed = 1234;
  other_seeds.policy.init_seed = 77;
  LearningController restored(other_seeds);
  RestorePolicyCheckpoint(bytes, &restored);
  ExpectSameState(restored.ExportState(), original.ExportState());
  EXPECT_EQ(restored.trained_steps(), 18);
  EXPECT_EQ(restored.skipped_steps(), 7);
  // Same RNG, weights and optimizer state: the next steps are bit-identical.
  for (int i = 0; i < 10; ++i) {
    const ActionProposal a = original.Propose(State::Constant(0.1), State::Zero());
    const ActionProposal b = restored.Propose(State::Constant(0.1), State::Zero());
    ASSERT_EQ(a.action, b.action);
    original.Learn(a, Input(0.31, 0.0, 0.0), true);
    restored.Learn(b, Input(0.31, 0.0, 0.0), true);
  }
  EXPECT_EQ(original.policy().parameters(), restored.policy().parameters());
}

TEST(PolicyCheckpointTest, FileRoundTrip) {
  const std::string path = ::testing::TempDir() + "/policy_checkpoint_test.pb";
  const LearningController original = Trained();
  SavePolicyCheckpoint(original, path);
  LearningController restored(Config());
  LoadPolicyCheckpoint(path, &restored);
  ExpectSameState(restored.ExportState(), original.ExportState());
  std::remove(path.c_str());
  EXPECT_THROW(LoadPolicyCheckpoint(path, &restored), CheckpointError);
  EXPECT_THROW(SavePolicyCheckpoint(original, "/nonexistent-dir/x.pb"), CheckpointError);
}

TEST(PolicyCheckpointTest, CorruptedBytesAreRejected) {
  const std::string bytes = EncodePolicyCheckpoint(Trained().ExportState());
  std::mt19937_64 rng(4);
  std::vector<size_t> positions;
  for (size_t i = 0; i < 64 && i < bytes.size(); ++i) positions.push_back(i);
  for (size_t i = bytes.size() - 16; i < bytes.size(); ++i) positions.push_back(i);
  std::uniform_int_distribution<size_t> any(0, bytes.size() - 1);
  for (int i = 0; i < 200; ++i) positions.push_back(any(rng));
  for (size_t pos : positions) {
    for (unsigned char mask : {0x01, 0x80, 0xFF}) {
      std::string bad = bytes;
      bad[pos] = static_cast<char>(bad[pos] ^ mask);
      LearningController c(Config());
      const LearnerState before = c.ExportState();
      EXPECT_THROW(RestorePolicyCheckpoint(bad, &c), CheckpointError)
          << "byte " << pos << " ^ " << int(mask);
      ExpectSameState(c.ExportState(), before);
    }
  }
}

TEST(PolicyCheckpointTest, TruncatedBytesAreRejected) {
  const std::string bytes = EncodePolicyCheckpoint(Trained().ExportState());
  for (size_t len : {size_t{0}, size_t{1}, size_t{5}, size_t{40}, bytes.size() / 3,
                     bytes.size() / 2, bytes.size() - 9, bytes.size() - 8, bytes.size() - 1}) {
    LearningController c(Config());
    EXPECT_THROW(RestorePolicyCheckpoint(bytes.substr(0, len), &c), CheckpointError) << len;
  }
  LearningController c(Config());
  EXPECT_THROW(RestorePolicyCheckpoint("not a checkpoint at all", &c), CheckpointError);
}

TEST(PolicyCheckpointTest, OtherShapesAreRejectedWithBothShapesNamed) {
  const std::string bytes = EncodePolicyCheckpoint(Trained(Config({16, 12})).ExportState());
  LearningController c(Config({16, 13}));
  const LearnerState before = c.ExportState();
  try {
    RestorePolicyCheckpoint(bytes, &c);
    FAIL() << "mismatched shapes accepted";
  } catch (const CheckpointError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("[6, 16, 12, 3]"), std::string::npos) << what;
    EXPECT_NE(what.find("[6, 16, 13, 3]"), std::string::npos) << what;
  }
  ExpectSameState(c.ExportState(), before);
  LearningController deeper(Config({16, 12, 4}));
  EXPECT_THROW(RestorePolicyCheckpoint(bytes, &deeper), CheckpointError);
  LearningControllerConfig other_scale = Config({16, 12});
  other_scale.policy.action_half_range(0) = 0.2;
  LearningController scaled(other_scale);
  EXPECT_THROW(RestorePolicyCheckpoint(bytes, &scaled), CheckpointError);
}

// A well-formed envelope (right hash) around an inconsistent payload.
std::string Rewrap(const proto::PolicyCheckpoint& payload, const std::string& reference) {
  proto::PolicyCheckpointFile file;
  EXPECT_TRUE(file.ParseFromString(reference));
  std::string p;
  payload.SerializeToString(&p);
  file.set_payload(p);
  std::uint64_t h = 14695981039346656037ull;  // FNV-1a 64
  for (unsigned char ch : p) {
    h ^= ch;
    h *= 1099511628211ull;
  }
  file.set_payload_fnv1a64(h);
  std::string out;
  file.SerializeToString(&out);
  return out;
}

TEST(PolicyCheckpointTest, InconsistentPayloadIsRejectedEvenWithValidHash) {
  const std::string bytes = EncodePolicyCheckpoint(Trained().ExportState());
  proto::PolicyCheckpointFile file;
  ASSERT_TRUE(file.ParseFromString(bytes));
  proto::PolicyCheckpoint good;
  ASSERT_TRUE(good.ParseFromString(file.payload()));
  {  // Sanity: re-wrapping the untouched payload is accepted.
    LearningController c(Config());
    EXPECT_NO_THROW(RestorePolicyCheckpoint(Rewrap(good, bytes), &c));
  }
  const auto expect_rejected = [&](auto mutate) {
    proto::PolicyCheckpoint p = good;
    mutate(&p);
    LearningController c(Config());
    EXPECT_THROW(RestorePolicyCheckpoint(Rewrap(p, bytes), &c), CheckpointError);
  };
  expect_rejected([](proto::PolicyCheckpoint* p) { p->mutable_parameters()->RemoveLast(); });
  expect_rejected([](proto::PolicyCheckpoint* p) { p->set_parameters(3, NAN); });
  expect_rejected([](proto::PolicyCheckpoint* p) { p->mutable_adam()->set_second_moment(0, -1.0); });
  expect_rejected([](proto::PolicyCheckpoint* p) { p->mutable_adam()->mutable_first_moment()->Clear(); });
  expect_rejected([](proto::PolicyCheckpoint* p) { p->clear_rng_state(); });
  expect_rejected([](proto::PolicyCheckpoint* p) { p->set_rng_state("garbage"); });
  expect_rejected([](proto::PolicyCheckpoint* p) { p->set_layer_sizes(1, 0); });
  expect_rejected([](proto::PolicyCheckpoint* p) { p->clear_action_center(); });
  proto::PolicyCheckpointFile wrong_version = file;
  wrong_version.set_format_version(2);
  std::string s;
  wrong_version.SerializeToString(&s);
  LearningController c(Config());
  EXPECT_THROW(RestorePolicyCheckpoint(s, &c), CheckpointError);
}

}  // namespace
}  // namespace skyshield::learning
