// The drone gateway's `mocap_pose` reader on a real DDS domain (loopback, a leased domain): a motion-capture
// bridge's poses reach the backend through the node's loop; poses of another drone and invalid ones are rejected
// and counted in the gateway's rejections, never handed over.
#include "drone_gateway/drone_gateway_node.h"

#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "dds/codec.h"
#include "dds/msg/skyshieldPubSubTypes.h"
#include "dds/qos_profiles.h"
#include "dds/typed_endpoints.h"
#include "domain_lease.h"

namespace skyshield::drone_gateway {
namespace {

using namespace std::chrono_literals;

/// A drone at rest that keeps the poses it is given (OnMocapPose runs on the node's loop thread).
class PoseKeepingBackend final : public DroneBackend {
 public:
  loop::StateSample Measure() const override {
    loop::StateSample s;
    s.x << 0.0, 0.0, 0.5, 0.0, 0.0, 0.0;
    return s;
  }
  dynamics::Input Apply(const dynamics::Input& u) override { return u; }
  std::optional<loop::TruthSample> Truth() const override { return std::nullopt; }
  bool collided() const override { return false; }
  std::string name() const override { return "pose_keeping"; }
  void OnMocapPose(const loop::MocapPoseSample& pose) override {
    std::lock_guard<std::mutex> lock(*mutex_);
    poses_->push_back(pose);
  }

  std::shared_ptr<std::mutex> mutex_ = std::make_shared<std::mutex>();
  std::shared_ptr<std::vector<loop::MocapPoseSample>> poses_ = std::make_shared<std::vector<loop::MocapPoseSample>>();
};

loop::MocapPoseSample Pose(const std::string& drone, uint64_t seq) {
  loop::MocapPoseSample m;
  m.drone_id = drone;
  m.seq = seq;
  m.stamp_ns = dds::NowNs();
  m.position_m << 0.01 * static_cast<double>(seq), -0.5, 0.7;
  m.quaternion_xyzw << 0.0, 0.0, 0.0, 1.0;
  return m;
}

TEST(DroneGatewayMocapDds, PosesOfTheDroneReachTheBackendAndOthersAreRejected) {
  const testing::DomainLease lease;
  const std::string qos = dds::QosFilePath(dds::QosFile::kDefault);
  auto backend = std::make_unique<PoseKeepingBackend>();
  const auto mutex = backend->mutex_;
  const auto poses = backend->poses_;
  DroneGatewayConfig config;  // lockstep: with no verifier, a fail-safe step every 2 s
  DroneGatewayNodeOptions options;
  options.wait_for_services = {};
  options.wait_for_state_readers = 0;
  options.match_timeout = 100ms;
  DroneGatewayNode node(dds::Participant::Options{lease.id(), qos, "gateway", {}, {}}, config, std::move(backend), options);
  std::thread running([&node] { node.Run(); });

  dds::Participant bridge(dds::Participant::Options{lease.id(), qos, "mocap_bridge", {}, {}});
  dds::TypedWriter<msg::MocapPosePubSubType> writer(bridge, dds::kMocapPoseTopic);
  ASSERT_TRUE(writer.WaitForReaders(1, 10s)) << "the gateway's mocap_pose reader did not match";

  const auto count = [&] {
    std::lock_guard<std::mutex> lock(*mutex);
    return poses->size();
  };
  // Best effort: keep sending until enough arrived; every frame is followed by another drone's and a bad one.
  uint64_t seq = 0;
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  while (count() < 20 && std::chrono::steady_clock::now() < deadline) {
    ++seq;
    writer.Write(dds::Encode(Pose("cf1", seq)));
    writer.Write(dds::Encode(Pose("cf2", seq)));
    loop::MocapPoseSample bad = Pose("cf1", seq + 1);
    bad.quaternion_xyzw << 0.0, 0.0, 0.0, 0.5;  // not a unit quaternion
    writer.Write(dds::Encode(bad));
    std::this_thread::sleep_for(5ms);
  }
  node.Stop();
  running.join();

  std::lock_guard<std::mutex> lock(*mutex);
  ASSERT_GE(poses->size(), 20u);
  uint64_t previous = 0;
  for (const loop::MocapPoseSample& p : *poses) {
    EXPECT_EQ(p.drone_id, "cf1");
    EXPECT_NEAR(p.quaternion_xyzw.norm(), 1.0, 1e-12);
    EXPECT_GT(p.seq, previous) << "frames in order, none repeated";
    EXPECT_EQ(p.position_m.x(), 0.01 * static_cast<double>(p.seq));
    previous = p.seq;
  }
  EXPECT_GT(node.core().rejections().count("mocap_pose"), 0u);
  const std::string summary = node.core().rejections().Summary();
  EXPECT_NE(summary.find("mocap_pose"), std::string::npos) << summary;
}

}  // namespace
}  // namespace skyshield::drone_gateway
