// The IDL's bounds at the encoder: free text is cut at its bound (at a UTF-8 boundary), keys and worlds beyond
// theirs are refused, and what fits round-trips through the type's CDR.
#include "dds/codec.h"

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <gtest/gtest.h>

#include "dds/health_publisher.h"

namespace skyshield::dds {
namespace {

TEST(CodecBoundsTest, FreeTextIsCutAtItsBoundOnACharacterBoundary) {
  EXPECT_EQ(BoundedText("safe", kReasonBound), "safe");
  const std::string long_text(2000, 'x');
  EXPECT_EQ(BoundedText(long_text, kDetailBound).size(), kDetailBound);
  EXPECT_EQ(BoundedText(long_text, kDetailBound).substr(kDetailBound - 3), "...");
  // "é" is two bytes: a cut never splits it.
  std::string accents;
  for (int i = 0; i < 100; ++i) accents += "\xc3\xa9";
  const std::string cut = BoundedText(accents, 64);
  EXPECT_LE(cut.size(), 64u);
  EXPECT_EQ(cut.substr(cut.size() - 3), "...");
  EXPECT_EQ((cut.size() - 3) % 2, 0u);
}

TEST(CodecBoundsTest, KeysAndWorldsBeyondTheirBoundsAreRefused) {
  loop::StateSample s;
  s.drone_id = std::string(65, 'd');
  EXPECT_THROW(Encode(s), std::invalid_argument);
  s.drone_id = std::string(64, 'd');
  EXPECT_EQ(Encode(s).drone_id().size(), 64u);
  loop::WorldSample w;
  w.drone_id = "cf1";
  w.obstacles.resize(kObstaclesBound + 1, loop::PrismSample{{{0, 0}, {1, 0}, {0, 1}}, 0.0, 1.0});
  EXPECT_THROW(Encode(w), std::invalid_argument);
  w.obstacles.resize(1);
  w.obstacles[0].polygon_xy.assign(kPolygonVerticesBound + 1, Eigen::Vector2d::Zero());
  EXPECT_THROW(Encode(w), std::invalid_argument);
  loop::HealthReport r;
  r.service = "safety_verifier";
  r.drone_id = "cf1";
  r.detail = std::string(5000, 'r');
  EXPECT_EQ(Encode(r).detail().size(), kDetailBound);
}

// mocap_pose: every field through Encode and Decode, the quaternion in x, y, z, w order; its key is bounded.
TEST(CodecBoundsTest, AMocapPoseRoundTripsAndItsKeyIsBounded) {
  loop::MocapPoseSample s;
  s.drone_id = "cf3";
  s.seq = 123456789012ull;
  s.stamp_ns = -42;
  s.position_m << 1.25, -2.5, 0.125;
  s.quaternion_xyzw << 0.1, 0.2, 0.3, 0.9273618495495704;
  const msg::MocapPose m = Encode(s);
  EXPECT_EQ(m.drone_id(), "cf3");
  EXPECT_EQ(m.position_m().y(), -2.5);
  EXPECT_EQ(m.quaternion_xyzw()[0], 0.1);
  EXPECT_EQ(m.quaternion_xyzw()[3], 0.9273618495495704);
  const loop::MocapPoseSample back = Decode(m);
  EXPECT_EQ(back.drone_id, s.drone_id);
  EXPECT_EQ(back.seq, s.seq);
  EXPECT_EQ(back.stamp_ns, s.stamp_ns);
  EXPECT_EQ(back.position_m, s.position_m);
  EXPECT_EQ(back.quaternion_xyzw, s.quaternion_xyzw);
  s.drone_id = std::string(65, 'd');
  EXPECT_THROW(Encode(s), std::invalid_argument);
}

// The largest world the bounds allow serializes into the type's maximum size (so a writer's buffer sized by
// the type holds it) and decodes back.
TEST(CodecBoundsTest, TheLargestWorldFitsTheTypesMaximumSize) {
  loop::WorldSample w;
  w.drone_id = std::string(kDroneIdBound, 'd');
  w.scenario_name = std::string(kScenarioNameBound, 's');
  loop::PrismSample prism;
  for (size_t i = 0; i < kPolygonVerticesBound; ++i) prism.polygon_xy.emplace_back(static_cast<double>(i), 1.0);
  prism.z_min_m = 0.0;
  prism.z_max_m = 1.0;
  w.obstacles.assign(kObstaclesBound, prism);
  const msg::World m = Encode(w);
  const size_t max_size = msg::World::getMaxCdrSerializedSize();
  eprosima::fastcdr::FastBuffer buffer;
  eprosima::fastcdr::Cdr cdr(buffer);
  m.serialize(cdr);
  EXPECT_LE(cdr.getSerializedDataLength(), max_size);
  const loop::WorldSample back = Decode(m);
  EXPECT_EQ(back.obstacles.size(), kObstaclesBound);
  EXPECT_EQ(back.obstacles.back().polygon_xy.size(), kPolygonVerticesBound);
}

}  // namespace
}  // namespace skyshield::dds
