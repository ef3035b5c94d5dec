#include "crtp_sim/simulated_copter.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <map>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "crtp/commander_packets.h"
#include "crtp/crtp_packet.h"
#include "crtp/link_packets.h"
#include "crtp/localization_packets.h"
#include "crtp/log_packets.h"
#include "crtp/log_value_decoder.h"
#include "crtp/param_packets.h"
#include "crtp/thrust_model.h"
#include "dynamics/crazyflie_thrust_model.h"

namespace skyshield::crtp_sim {
namespace {

using std::chrono::milliseconds;
using Packets = std::vector<radio::Packet>;

constexpr double kPi = 3.14159265358979323846;

// Synthetic time: boot at an arbitrary epoch, then milliseconds after it.
Clock::time_point T(int64_t ms) { return Clock::time_point(std::chrono::hours(1)) + milliseconds(ms); }

crtp::ByteSpan Span(const radio::Packet& p) { return crtp::AsSpan(p); }

// Packets of a port and channel among the copter's replies.
Packets Only(const Packets& packets, crtp::Port port, uint8_t channel) {
  Packets selected;
  for (const radio::Packet& p : packets) {
    if (!p.empty() && (p[0] >> 4) == static_cast<uint8_t>(port) && (p[0] & 0x03) == channel) selected.push_back(p);
  }
  return selected;
}

Packets LogData(const Packets& packets) { return Only(packets, crtp::Port::kLog, crtp::kLogDataChannel); }

crtp::LogControlReply OneControlReply(const Packets& replies) {
  const Packets control = Only(replies, crtp::Port::kLog, crtp::kLogControlChannel);
  EXPECT_EQ(control.size(), 1u);
  if (control.empty()) return {};
  const auto reply = crtp::DecodeLogControlReply(Span(control[0]));
  EXPECT_TRUE(reply.ok()) << reply.error().message;
  return reply.ok() ? reply.value() : crtp::LogControlReply{};
}

struct TocVariable {
  uint16_t id;
  crtp::LogVariableType type;
};

// The host's TOC download: info, then every item by id.
std::map<std::string, TocVariable> DownloadLogToc(SimulatedCopter& copter, Clock::time_point now) {
  const Packets info_replies = copter.Handle(crtp::EncodeLogTocInfoRequest(), now);
  EXPECT_EQ(info_replies.size(), 1u);
  const auto info = crtp::DecodeLogTocInfoReply(Span(info_replies.at(0)));
  EXPECT_TRUE(info.ok());
  std::map<std::string, TocVariable> toc;
  for (uint16_t id = 0; id < info.value().variable_count; ++id) {
    const Packets replies = copter.Handle(crtp::EncodeLogTocItemRequest(id), now);
    EXPECT_EQ(replies.size(), 1u);
    const auto item = crtp::DecodeLogTocItemReply(Span(replies.at(0)));
    EXPECT_TRUE(item.ok()) << item.error().message;
    EXPECT_EQ(item.value().id, id);
    toc[item.value().group + "." + item.value().name] = TocVariable{id, item.value().type};
  }
  return toc;
}

// Creates block `id` with `names` (as their TOC types) and returns their layout.
crtp::LogBlockLayout CreateBlock(SimulatedCopter& copter, const std::map<std::string, TocVariable>& toc, uint8_t id,
                                 const std::vector<std::string>& names, Clock::time_point now) {
  crtp::LogCreateBlock create;
  create.block_id = id;
  std::vector<crtp::LogVariableType> types;
  for (const std::string& name : names) {
    create.variables.push_back({toc.at(name).type, toc.at(name).id});
    types.push_back(toc.at(name).type);
  }
  const crtp::LogControlReply reply = OneControlReply(copter.Handle(crtp::EncodeLogCreateBlock(create), now));
  EXPECT_EQ(reply.command, crtp::LogControlCommand::kCreateBlockV2);
  EXPECT_EQ(reply.block_id, id);
  EXPECT_EQ(reply.status, crtp::kLogStatusOk);
  return crtp::LogBlockLayout(types);
}

Packets StartBlock(SimulatedCopter& copter, uint8_t id, uint32_t period_ms, Clock::time_point now) {
  const Packets replies = copter.Handle(crtp::EncodeLogStartBlock({id, period_ms}), now);
  const crtp::LogControlReply reply = OneControlReply(replies);
  EXPECT_EQ(reply.command, crtp::LogControlCommand::kStartBlock);
  EXPECT_EQ(reply.status, crtp::kLogStatusOk);
  return replies;
}

std::vector<double> Values(const crtp::LogBlockLayout& layout, const radio::Packet& packet, uint8_t block_id,
                           uint32_t* timestamp_ms = nullptr) {
  const auto data = crtp::DecodeLogData(Span(packet));
  EXPECT_TRUE(data.ok());
  EXPECT_EQ(data.value().block_id, block_id);
  if (timestamp_ms != nullptr) *timestamp_ms = data.value().timestamp_ms;
  const auto values = crtp::DecodeLogValues(layout, crtp::AsSpan(data.value().values));
  EXPECT_TRUE(values.ok()) << values.error().message;
  return values.value();
}

const std::vector<std::string> kEstimate = {"stateEstimate.x",  "stateEstimate.y",  "stateEstimate.z",
                                            "stateEstimate.vx", "stateEstimate.vy", "stateEstimate.vz"};

CopterConfig AirborneConfig(ClockMode mode = ClockMode::kWall) {
  CopterConfig config;
  config.start_position_m = Eigen::Vector3d(0.0, 0.0, 0.5);
  config.clock_mode = mode;
  return config;
}

// ---- TOC ----

TEST(SimulatedCopterLogToc, DownloadByIdResolvesEveryName) {
  SimulatedCopter copter{CopterConfig{}};
  const Packets info_replies = copter.Handle(crtp::EncodeLogTocInfoRequest(), T(0));
  ASSERT_EQ(info_replies.size(), 1u);
  EXPECT_EQ(info_replies[0][0], 0x50);  // CRTP_HEADER(5, 0): the copter's link bits are clear
  const auto info = crtp::DecodeLogTocInfoReply(Span(info_replies[0]));
  ASSERT_TRUE(info.ok());
  EXPECT_EQ(info.value().variable_count, DefaultLogToc().size());
  EXPECT_EQ(info.value().crc, copter.log_toc_crc());
  EXPECT_EQ(info.value().max_blocks, 16);
  EXPECT_EQ(info.value().max_operations, 128);

  const auto toc = DownloadLogToc(copter, T(0));
  const std::map<std::string, crtp::LogVariableType> expected = {
      {"stateEstimate.x", crtp::LogVariableType::kFloat},
      {"stateEstimate.y", crtp::LogVariableType::kFloat},
      {"stateEstimate.z", crtp::LogVariableType::kFloat},
      {"stateEstimate.vx", crtp::LogVariableType::kFloat},
      {"stateEstimate.vy", crtp::LogVariableType::kFloat},
      {"stateEstimate.vz", crtp::LogVariableType::kFloat},
      {"stabilizer.roll", crtp::LogVariableType::kFloat},
      {"stabilizer.pitch", crtp::LogVariableType::kFloat},
      {"stabilizer.yaw", crtp::LogVariableType::kFloat},
      {"pm.vbat", crtp::LogVariableType::kFloat},
      {"sim.x", crtp::LogVariableType::kFloat},
      {"sim.y", crtp::LogVariableType::kFloat},
      {"sim.z", crtp::LogVariableType::kFloat},
      {"sim.vx", crtp::LogVariableType::kFloat},
      {"sim.vy", crtp::LogVariableType::kFloat},
      {"sim.vz", crtp::LogVariableType::kFloat},
      {"sim.roll", crtp::LogVariableType::kFloat},
      {"sim.pitch", crtp::LogVariableType::kFloat},
      {"sim.collided", crtp::LogVariableType::kUint8},
      {"sim.wall_clearance", crtp::LogVariableType::kFloat},
      {"kalman.varX", crtp::LogVariableType::kFloat},
      {"kalman.varY", crtp::LogVariableType::kFloat},
      {"kalman.varZ", crtp::LogVariableType::kFloat},
  };
  ASSERT_EQ(toc.size(), expected.size());
  for (const auto& [name, type] : expected) {
    ASSERT_EQ(toc.count(name), 1u) << name;
    EXPECT_EQ(toc.at(name).type, type) << name;
  }

  // An id past the end: the single byte [0x02].
  const Packets out_of_range = copter.Handle(crtp::EncodeLogTocItemRequest(static_cast<uint16_t>(expected.size())), T(0));
  ASSERT_EQ(out_of_range.size(), 1u);
  EXPECT_EQ(out_of_range[0], (radio::Packet{0x50, 0x02}));
  EXPECT_EQ(copter.counters().malformed_packets + copter.counters().unknown_packets, 0u);
}

// Expected values from Python: zlib.crc32(struct.pack('<I', crc) + bytes([type]) + name.encode()) chained over
// [(0x81,'g'), (0x07,'v'), (0x01,'w'), (0x80,'stop_g'), (0x81,'h'), (0x02,'u'), (0x80,'stop_h')] from crc = 0
// → 0xc84173b7; and for the param TOC [(0x81,'g'), (0x28,'p'), (0x80,'stop_g')] → 0x24324ee3 (uint8 | CORE).
TEST(SimulatedCopterLogToc, CrcIsTheFirmwaresChainedCrc32) {
  CopterConfig config;
  config.log_toc = {{"g", "v", crtp::LogVariableType::kFloat, LogSource::kTrueX},
                    {"g", "w", crtp::LogVariableType::kUint8, LogSource::kCollided},
                    {"h", "u", crtp::LogVariableType::kUint16, LogSource::kCollided}};
  config.param_toc = {{"g", "p", crtp::ParamValueType::kUint8, true, false, 1.0}};
  const SimulatedCopter copter(config);
  EXPECT_EQ(copter.log_toc_crc(), 0xc84173b7u);
  EXPECT_EQ(copter.param_toc_crc(), 0x24324ee3u);

  // Stable for the same list, different when a name changes.
  EXPECT_EQ(SimulatedCopter(CopterConfig{}).log_toc_crc(), SimulatedCopter(CopterConfig{}).log_toc_crc());
  config.log_toc[1].name = "w2";
  EXPECT_NE(SimulatedCopter(config).log_toc_crc(), 0xc84173b7u);
}

// ---- Log blocks ----

// Block 1 (kEstimate) as Tick(T(ms)) sends it, ms = first..last: each run's timestamp, when it went out and the
// physics steps flown by then; every run's values must be the measurement's at that moment (float32).
struct LogRuns {
  std::vector<uint32_t> timestamps;
  std::vector<uint32_t> emitted_at_ms;
  std::vector<int64_t> steps_at_emission;
};
LogRuns TickEveryMs(SimulatedCopter& copter, const crtp::LogBlockLayout& layout, int first_ms, int last_ms) {
  LogRuns runs;
  for (int ms = first_ms; ms <= last_ms; ++ms) {
    const Packets data = LogData(copter.Tick(T(ms)));
    EXPECT_LE(data.size(), 1u);
    if (data.empty()) continue;
    uint32_t timestamp = 0;
    const std::vector<double> values = Values(layout, data[0], 1, &timestamp);
    runs.timestamps.push_back(timestamp);
    runs.emitted_at_ms.push_back(static_cast<uint32_t>(ms));
    runs.steps_at_emission.push_back(copter.Summary().steps);
    const dynamics::State& x = copter.measurement().state;
    for (int i = 0; i < 6; ++i) EXPECT_EQ(values[i], static_cast<double>(static_cast<float>(x(i)))) << i;
  }
  return runs;
}

TEST(SimulatedCopterLog, DataAtThePeriodWithTheMeasurementsValues) {
  SimulatedCopter copter(AirborneConfig());
  const auto toc = DownloadLogToc(copter, T(0));
  const crtp::LogBlockLayout layout = CreateBlock(copter, toc, 1, kEstimate, T(0));
  StartBlock(copter, 1, 100, T(0));

  const LogRuns runs = TickEveryMs(copter, layout, 1, 1000);
  for (size_t i = 0; i < runs.timestamps.size(); ++i) {
    EXPECT_EQ(runs.timestamps[i], runs.emitted_at_ms[i]);  // due exactly at start + k·period
  }
  const std::vector<uint32_t>& timestamps = runs.timestamps;
  EXPECT_EQ(timestamps, (std::vector<uint32_t>{100, 200, 300, 400, 500, 600, 700, 800, 900, 1000}));
  EXPECT_EQ(copter.Summary().steps, 50);  // 50 Hz on absolute deadlines
  EXPECT_EQ(copter.counters().log_data_packets, 10u);

  // A late Tick catches up in time order: 10 more packets by 2000 ms.
  EXPECT_EQ(LogData(copter.Tick(T(2000))).size(), 10u);
  EXPECT_EQ(copter.Summary().steps, 100);

  // Stopped: no more data; started again at 30 ms.
  EXPECT_EQ(
      OneControlReply(copter.Handle(crtp::EncodeLogBlockCommand({crtp::LogControlCommand::kStopBlock, 1}), T(2000)))
          .status,
      crtp::kLogStatusOk);
  EXPECT_TRUE(LogData(copter.Tick(T(3000))).empty());
  StartBlock(copter, 1, 30, T(3000));
  EXPECT_EQ(LogData(copter.Tick(T(3300))).size(), 10u);
}

// When a block started between physics steps runs: LogPhase::kTimer one period after the start command, as the
// firmware's timer (each sample then reports a state up to a period old: here 7 ms); kPhysics right after the
// physics steps (at the same instant, the step first), so each sample reports the state just computed.
TEST(SimulatedCopterLog, ThePhysicsPhaseRunsRightAfterTheStepsTheTimerPhaseOnePeriodAfterTheStart) {
  for (const LogPhase phase : {LogPhase::kTimer, LogPhase::kPhysics}) {
    CopterConfig config = AirborneConfig();
    config.log_phase = phase;
    SimulatedCopter copter(config);
    const auto toc = DownloadLogToc(copter, T(0));
    const crtp::LogBlockLayout layout = CreateBlock(copter, toc, 1, kEstimate, T(0));
    StartBlock(copter, 1, 20, T(7));
    const LogRuns runs = TickEveryMs(copter, layout, 8, 100);
    const std::vector<uint32_t>& timestamps = runs.timestamps;
    const std::vector<int64_t>& steps_at_emission = runs.steps_at_emission;
    if (phase == LogPhase::kTimer) {
      EXPECT_EQ(timestamps, (std::vector<uint32_t>{27, 47, 67, 87}));
      EXPECT_EQ(steps_at_emission, (std::vector<int64_t>{1, 2, 3, 4}));  // the state of the step 7 ms before
    } else {
      EXPECT_EQ(timestamps, (std::vector<uint32_t>{40, 60, 80, 100}));
      EXPECT_EQ(steps_at_emission, (std::vector<int64_t>{2, 3, 4, 5}));  // the step just flown
    }
  }
  // A period that is no whole number of control periods runs on the timer's phase in either.
  CopterConfig config = AirborneConfig();
  config.log_phase = LogPhase::kPhysics;
  SimulatedCopter copter(config);
  const auto toc = DownloadLogToc(copter, T(0));
  CreateBlock(copter, toc, 1, kEstimate, T(0));
  StartBlock(copter, 1, 30, T(7));
  EXPECT_TRUE(LogData(copter.Tick(T(36))).empty());
  EXPECT_EQ(LogData(copter.Tick(T(37))).size(), 1u);
}

TEST(SimulatedCopterLog, AttitudeSimAndBatteryValues) {
  SimulatedCopter copter(AirborneConfig());
  const auto toc = DownloadLogToc(copter, T(0));
  const crtp::LogBlockLayout layout = CreateBlock(
      copter, toc, 7,
      {"stabilizer.roll", "stabilizer.pitch", "stabilizer.yaw", "pm.vbat", "sim.roll", "sim.pitch", "sim.collided"},
      T(0));
  StartBlock(copter, 7, 500, T(0));
  copter.Handle(crtp::EncodeRpytSetpoint(0, 0, 0, 0), T(0));  // unlock
  const uint16_t hover = crtp::ThrustModel().CommandFromThrustNewtons(0.032 * 9.81);
  Packets data;
  for (int ms = 20; ms <= 500; ms += 20) {
    const Packets out = copter.Handle(crtp::EncodeRpytSetpoint(5.0, 8.0, 0.0, hover), T(ms));
    for (const auto& p : LogData(out)) data.push_back(p);
  }
  ASSERT_EQ(data.size(), 1u);
  const std::vector<double> v = Values(layout, data[0], 7);
  const sim::Measurement& m = copter.measurement();
  const double kDeg = 180.0 / kPi;
  EXPECT_NEAR(v[0], m.attitude_rad(0) * kDeg, 1e-4);
  EXPECT_NEAR(v[1], -m.attitude_rad(1) * kDeg, 1e-4);  // legacy CF2 frame: pitch inverted
  EXPECT_GT(m.attitude_rad(1), 0.1);                   // a positive cflib pitch is a positive physical pitch
  EXPECT_LT(v[1], -5.0);
  EXPECT_EQ(v[2], 0.0);
  EXPECT_NEAR(v[3], 4.1 - 1e-3 * 0.5, 1e-6);  // 25 steps of 20 ms
  EXPECT_NEAR(v[4], copter.truth().attitude_rad(0) * kDeg, 1e-4);
  EXPECT_NEAR(v[5], copter.truth().attitude_rad(1) * kDeg, 1e-4);  // sim.pitch: right-handed
  EXPECT_EQ(v[6], 0.0);
  EXPECT_GT(copter.truth().state(3), 0.0);  // positive pitch accelerates towards +x
}

TEST(SimulatedCopterLog, FetchAsAnotherTypeConvertsLikeTheFirmware) {
  SimulatedCopter copter(AirborneConfig());
  const auto toc = DownloadLogToc(copter, T(0));
  crtp::LogCreateBlock create{3,
                              {{crtp::LogVariableType::kInt16, toc.at("stateEstimate.z").id},
                               {crtp::LogVariableType::kFp16, toc.at("pm.vbat").id},
                               {crtp::LogVariableType::kFloat, toc.at("sim.collided").id},
                               {crtp::LogVariableType::kFloat, toc.at("sim.wall_clearance").id}}};
  EXPECT_EQ(OneControlReply(copter.Handle(crtp::EncodeLogCreateBlock(create), T(0))).status, crtp::kLogStatusOk);
  const Packets out = copter.Handle(crtp::EncodeLogStartBlock({3, 0}), T(0));  // period 0: once, after the reply
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0][0] & 0x03, crtp::kLogControlChannel);
  const crtp::LogBlockLayout layout({crtp::LogVariableType::kInt16, crtp::LogVariableType::kFp16,
                                     crtp::LogVariableType::kFloat, crtp::LogVariableType::kFloat});
  const std::vector<double> v = Values(layout, out[1], 3);
  EXPECT_EQ(v[0], 0.0);  // 0.5 m truncated to an integer
  EXPECT_NEAR(v[1], 4.1, 2e-3);
  EXPECT_EQ(v[2], 0.0);
  EXPECT_EQ(v[3], 1000.0);  // no walls: +∞ clearance sent as 1000 m (log floats must be finite)
  EXPECT_TRUE(LogData(copter.Tick(T(1000))).empty());  // a single run, not a timer
}

TEST(SimulatedCopterLog, FirmwareErrorReplies) {
  SimulatedCopter copter{CopterConfig{}};
  const auto toc = DownloadLogToc(copter, T(0));
  CreateBlock(copter, toc, 1, kEstimate, T(0));
  const auto create = [&](uint8_t id, uint16_t variable) {
    return OneControlReply(
        copter.Handle(crtp::EncodeLogCreateBlock({id, {{crtp::LogVariableType::kFloat, variable}}}), T(0)));
  };
  EXPECT_EQ(create(1, 0).status, crtp::kLogStatusExists);
  const crtp::LogControlReply unknown_variable = create(2, 200);
  EXPECT_EQ(unknown_variable.status, crtp::kLogStatusNoEntry);
  EXPECT_EQ(unknown_variable.block_id, 2);
  // The block stays created (empty), as logCreateBlockV2 leaves it.
  EXPECT_EQ(create(2, 0).status, crtp::kLogStatusExists);

  // Append v2 [0x07][id][type][u16]: the 7th float is over 26 bytes.
  const Packets too_big = copter.Handle(crtp::EncodePacket(crtp::Port::kLog, 1, {0x07, 1, 0x07, 0x00, 0x00}), T(0));
  ASSERT_EQ(too_big.size(), 1u);
  EXPECT_EQ(too_big[0], (radio::Packet{0x51, 0x07, 1, crtp::kLogStatusTooBig}));

  for (const auto command : {crtp::LogControlCommand::kStopBlock, crtp::LogControlCommand::kDeleteBlock}) {
    EXPECT_EQ(OneControlReply(copter.Handle(crtp::EncodeLogBlockCommand({command, 9}), T(0))).status,
              crtp::kLogStatusNoEntry);
  }
  EXPECT_EQ(OneControlReply(copter.Handle(crtp::EncodeLogStartBlock({9, 100}), T(0))).status, crtp::kLogStatusNoEntry);

  // An unknown command: ENOEXEC, [cmd][byte 1][8].
  const Packets noexec = copter.Handle(crtp::EncodePacket(crtp::Port::kLog, 1, {0x0A, 4}), T(0));
  ASSERT_EQ(noexec.size(), 1u);
  EXPECT_EQ(noexec[0], (radio::Packet{0x51, 0x0A, 4, crtp::kLogStatusNoExec}));

  // 16 blocks at most: blocks 1 and 2 exist, 3..16 fit, the 17th is ENOMEM.
  for (uint8_t id = 3; id <= 16; ++id) EXPECT_EQ(create(id, 0).status, crtp::kLogStatusOk) << int{id};
  EXPECT_EQ(create(17, 0).status, crtp::kLogStatusNoMemory);

  // Delete frees a slot; reset frees all.
  EXPECT_EQ(
      OneControlReply(copter.Handle(crtp::EncodeLogBlockCommand({crtp::LogControlCommand::kDeleteBlock, 16}), T(0)))
          .status,
      crtp::kLogStatusOk);
  EXPECT_EQ(create(17, 0).status, crtp::kLogStatusOk);
  EXPECT_EQ(OneControlReply(copter.Handle(crtp::EncodeLogReset(), T(0))).status, crtp::kLogStatusOk);
  EXPECT_EQ(OneControlReply(copter.Handle(crtp::EncodeLogStartBlock({1, 100}), T(0))).status, crtp::kLogStatusNoEntry);
  EXPECT_EQ(create(1, 0).status, crtp::kLogStatusOk);
}

TEST(SimulatedCopterLog, OperationPoolOf128) {
  SimulatedCopter copter{CopterConfig{}};
  // 14 blocks of 9 uint8 variables = 126 operations, then 2 more fit and the third is ENOMEM.
  for (uint8_t id = 0; id < 14; ++id) {
    crtp::LogCreateBlock create{id, std::vector<crtp::LogBlockVariable>(9, {crtp::LogVariableType::kUint8, 18})};
    EXPECT_EQ(OneControlReply(copter.Handle(crtp::EncodeLogCreateBlock(create), T(0))).status, crtp::kLogStatusOk);
  }
  crtp::LogCreateBlock last{20, std::vector<crtp::LogBlockVariable>(3, {crtp::LogVariableType::kUint8, 18})};
  EXPECT_EQ(OneControlReply(copter.Handle(crtp::EncodeLogCreateBlock(last), T(0))).status, crtp::kLogStatusNoMemory);
}

// ---- Param ----

TEST(SimulatedCopterParam, TocReadAndWrite) {
  SimulatedCopter copter{CopterConfig{}};
  const Packets info_replies = copter.Handle(crtp::EncodeParamTocInfoRequest(), T(0));
  ASSERT_EQ(info_replies.size(), 1u);
  const auto info = crtp::DecodeParamTocInfoReply(Span(info_replies[0]));
  ASSERT_TRUE(info.ok());
  EXPECT_EQ(info.value().parameter_count, 5);
  EXPECT_EQ(info.value().crc, copter.param_toc_crc());

  std::map<std::string, crtp::ParamTocItem> toc;
  for (uint16_t id = 0; id < info.value().parameter_count; ++id) {
    const auto item =
        crtp::DecodeParamTocItemReply(Span(copter.Handle(crtp::EncodeParamTocItemRequest(id), T(0)).at(0)));
    ASSERT_TRUE(item.ok()) << item.error().message;
    EXPECT_TRUE(item.value().core);
    toc[item.value().group + "." + item.value().name] = item.value();
  }
  ASSERT_EQ(toc.count("stabilizer.estimator"), 1u);
  ASSERT_EQ(toc.count("commander.enHighLevel"), 1u);
  ASSERT_EQ(toc.count("locSrv.extQuatStdDev"), 1u);
  ASSERT_EQ(toc.count("kalman.resetEstimation"), 1u);
  EXPECT_EQ(copter.Handle(crtp::EncodeParamTocItemRequest(5), T(0)).at(0), (radio::Packet{0x20, 0x02}));

  const auto read = [&](const crtp::ParamTocItem& item) {
    const auto reply =
        crtp::DecodeParamReadReply(Span(copter.Handle(crtp::EncodeParamReadRequest(item.id), T(0)).at(0)), item.type);
    EXPECT_TRUE(reply.ok());
    EXPECT_EQ(reply.value().status, crtp::kParamStatusOk);
    return reply.value().value;
  };
  EXPECT_EQ(read(toc["stabilizer.estimator"]), 2.0);
  EXPECT_EQ(read(toc["commander.enHighLevel"]), 0.0);
  EXPECT_EQ(read(toc["locSrv.extQuatStdDev"]), static_cast<double>(4.5e-3f));

  // Write: the request comes back, link bits clear; the value reads back.
  const crtp::ParamTocItem& quat = toc["locSrv.extQuatStdDev"];
  const radio::Packet write = crtp::EncodeParamWrite(quat.id, quat.type, 0.02);
  const Packets echo = copter.Handle(write, T(0));
  ASSERT_EQ(echo.size(), 1u);
  radio::Packet expected = write;
  expected[0] &= crtp::kHeaderMask;
  EXPECT_EQ(echo[0], expected);
  const auto echoed = crtp::DecodeParamWriteReply(Span(echo[0]), quat.type);
  ASSERT_TRUE(echoed.ok());
  EXPECT_TRUE(echoed.value().found);
  EXPECT_EQ(read(quat), static_cast<double>(0.02f));
  EXPECT_EQ(copter.counters().param_writes, 1u);

  // Unknown ids: [id][2].
  const auto unknown_read = crtp::DecodeParamReadReply(
      Span(copter.Handle(crtp::EncodeParamReadRequest(40), T(0)).at(0)), crtp::ParamValueType::kFloat);
  ASSERT_TRUE(unknown_read.ok());
  EXPECT_EQ(unknown_read.value().status, crtp::kParamStatusNotFound);
  const auto unknown_write = crtp::DecodeParamWriteReply(
      Span(copter.Handle(crtp::EncodeParamWrite(40, crtp::ParamValueType::kFloat, 1.0), T(0)).at(0)),
      crtp::ParamValueType::kFloat);
  ASSERT_TRUE(unknown_write.ok());
  EXPECT_FALSE(unknown_write.value().found);
}

TEST(SimulatedCopterParam, ReadOnlyWriteGetsNoReply) {
  CopterConfig config;
  config.param_toc.push_back({"sys", "id", crtp::ParamValueType::kUint16, true, true, 7.0});
  SimulatedCopter copter(config);
  EXPECT_TRUE(copter.Handle(crtp::EncodeParamWrite(5, crtp::ParamValueType::kUint16, 3.0), T(0)).empty());
  const auto reply = crtp::DecodeParamReadReply(Span(copter.Handle(crtp::EncodeParamReadRequest(5), T(0)).at(0)),
                                                crtp::ParamValueType::kUint16);
  ASSERT_TRUE(reply.ok());
  EXPECT_EQ(reply.value().value, 7.0);
}

// ---- Link and platform ----

TEST(SimulatedCopterLink, EchoNullSourceAndVersions) {
  CopterConfig config;
  config.firmware_version = "2025.02";
  SimulatedCopter copter(config);
  const Packets echo = copter.Handle(crtp::EncodeLinkEcho({1, 2, 3}), T(0));
  ASSERT_EQ(echo.size(), 1u);
  EXPECT_EQ(echo[0], (radio::Packet{0xF0, 1, 2, 3}));
  EXPECT_TRUE(copter.Handle(crtp::EncodeNullPacket(), T(0)).empty());
  EXPECT_EQ(copter.counters().null_packets, 1u);

  const auto source = crtp::DecodeLinkSourceReply(Span(copter.Handle(crtp::EncodeLinkSourceRequest(), T(0)).at(0)));
  ASSERT_TRUE(source.ok());
  EXPECT_EQ(std::string(reinterpret_cast<const char*>(source.value().data())), "Bitcraze Crazyflie");
  EXPECT_TRUE(copter.Handle(crtp::EncodeLinkSink({9, 9}), T(0)).empty());

  const auto protocol =
      crtp::DecodeProtocolVersionReply(Span(copter.Handle(crtp::EncodeProtocolVersionRequest(), T(0)).at(0)));
  ASSERT_TRUE(protocol.ok());
  EXPECT_EQ(protocol.value(), 12);
  const auto firmware =
      crtp::DecodeFirmwareVersionReply(Span(copter.Handle(crtp::EncodeFirmwareVersionRequest(), T(0)).at(0)));
  ASSERT_TRUE(firmware.ok());
  EXPECT_EQ(firmware.value(), "2025.02");
  EXPECT_EQ(copter.counters().malformed_packets + copter.counters().unknown_packets, 0u);
}

// ---- Setpoints ----

TEST(SimulatedCopterSetpoint, ThrustLockUntilAZeroThrustSetpoint) {
  SimulatedCopter copter(AirborneConfig());
  const crtp::ThrustModel model;
  EXPECT_TRUE(copter.thrust_locked());
  copter.Handle(crtp::EncodeRpytSetpoint(0, 0, 0, 40000), T(0));
  EXPECT_EQ(copter.HeldCommand()(0), 0.0);  // locked: motors off whatever the packet says
  EXPECT_TRUE(copter.thrust_locked());
  copter.Handle(crtp::EncodeRpytSetpoint(0, 0, 0, 0), T(10));
  EXPECT_FALSE(copter.thrust_locked());
  copter.Handle(crtp::EncodeRpytSetpoint(2.0, -3.0, 0, 40000), T(20));
  EXPECT_DOUBLE_EQ(copter.HeldCommand()(0), model.ThrustNewtonsFromCommand(40000));
  EXPECT_DOUBLE_EQ(copter.HeldCommand()(1), 2.0 * kPi / 180.0);
  EXPECT_NEAR(copter.HeldCommand()(2), -3.0 * kPi / 180.0, 1e-9);  // physical pitch (wire negation undone)
  copter.Handle(crtp::EncodeRpytSetpoint(0, 0, 0, 999), T(30));
  EXPECT_EQ(copter.HeldCommand()(0), 0.0);  // below MIN_THRUST
  copter.Handle(crtp::EncodeRpytSetpoint(0, 0, 0, 60000), T(40));
  EXPECT_DOUBLE_EQ(copter.HeldCommand()(0), model.MaxThrustNewtons());
  copter.Handle(crtp::EncodePacket(crtp::Port::kSetpoint, 0, {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0xFF, 0xFF}), T(50));
  EXPECT_DOUBLE_EQ(copter.HeldCommand()(0), model.MaxThrustNewtons());  // 65535 clipped at MAX_THRUST 60000
  EXPECT_EQ(copter.counters().rpyt_setpoints, 6u);
}

TEST(SimulatedCopterSetpoint, GenericStopAndNotifyStop) {
  SimulatedCopter copter(AirborneConfig());
  copter.Handle(crtp::EncodeRpytSetpoint(0, 0, 0, 0), T(0));
  copter.Handle(crtp::EncodeRpytSetpoint(0, 0, 0, 40000), T(10));
  copter.Handle(crtp::EncodeNotifySetpointsStop(100), T(20));
  EXPECT_GT(copter.HeldCommand()(0), 0.0);  // notify-stop only relaxes the priority: the setpoint stays
  copter.Handle(crtp::EncodeStopSetpoint(), T(30));
  EXPECT_EQ(copter.HeldCommand(), Eigen::Vector3d::Zero());
  EXPECT_FALSE(copter.thrust_locked());  // not a re-lock: the next RPYT thrust flies
  copter.Handle(crtp::EncodeRpytSetpoint(0, 0, 0, 40000), T(40));
  EXPECT_GT(copter.HeldCommand()(0), 0.0);
  copter.Handle(crtp::EncodePositionSetpoint({1, 2, 3, 0}), T(50));
  EXPECT_EQ(copter.counters().unsupported_setpoints, 1u);
  EXPECT_EQ(copter.counters().stop_setpoints, 1u);
  EXPECT_EQ(copter.counters().notify_setpoints_stop, 1u);
}

// Flies at hover thrust with 20 ms setpoints until last_ms, ticking every 10 ms.
void FlyUntil(SimulatedCopter& copter, uint16_t thrust, int last_ms, double roll_deg = 3.0) {
  copter.Handle(crtp::EncodeRpytSetpoint(0, 0, 0, 0), T(0));
  for (int ms = 20; ms <= last_ms; ms += 20) copter.Handle(crtp::EncodeRpytSetpoint(roll_deg, 0, 0, thrust), T(ms));
}

TEST(SimulatedCopterWatchdog, LevelOutAt500MsAndLockAt2000Ms) {
  SimulatedCopter copter(AirborneConfig());
  const uint16_t hover = crtp::ThrustModel().CommandFromThrustNewtons(0.032 * 9.81);
  FlyUntil(copter, hover, 1000);
  EXPECT_EQ(copter.supervisor_state(), SupervisorState::kFlying);
  const double thrust_n = copter.HeldCommand()(0);

  // Last setpoint at 1000 ms; steps fall on multiples of 20 ms: age 500 at 1500 is not yet "> 500".
  copter.Tick(T(1500));
  EXPECT_EQ(copter.supervisor_state(), SupervisorState::kFlying);
  copter.Tick(T(1520));
  EXPECT_EQ(copter.supervisor_state(), SupervisorState::kWarningLevelOut);
  EXPECT_EQ(copter.counters().watchdog_level_outs, 1u);
  EXPECT_EQ(copter.HeldCommand(), Eigen::Vector3d(thrust_n, 0.0, 0.0));  // level, thrust kept

  copter.Tick(T(3000));
  EXPECT_EQ(copter.supervisor_state(), SupervisorState::kWarningLevelOut);
  copter.Tick(T(3020));
  EXPECT_EQ(copter.supervisor_state(), SupervisorState::kLocked);
  EXPECT_EQ(copter.lock_reason(), LockReason::kWatchdog);
  EXPECT_EQ(copter.counters().watchdog_shutdowns, 1u);
  EXPECT_EQ(copter.HeldCommand(), Eigen::Vector3d::Zero());

  // Locked until reboot: setpoints no longer fly.
  copter.Handle(crtp::EncodeRpytSetpoint(0, 0, 0, 0), T(3040));
  copter.Handle(crtp::EncodeRpytSetpoint(0, 0, 0, hover), T(3060));
  EXPECT_EQ(copter.HeldCommand(), Eigen::Vector3d::Zero());
  EXPECT_EQ(copter.Summary().lock_reason, LockReason::kWatchdog);
}

TEST(SimulatedCopterWatchdog, AFreshSetpointEndsTheLevelOut) {
  SimulatedCopter copter(AirborneConfig());
  const uint16_t hover = crtp::ThrustModel().CommandFromThrustNewtons(0.032 * 9.81);
  FlyUntil(copter, hover, 400);
  copter.Tick(T(1000));
  EXPECT_EQ(copter.supervisor_state(), SupervisorState::kWarningLevelOut);
  copter.Handle(crtp::EncodeRpytSetpoint(3.0, 0, 0, hover), T(1010));
  copter.Tick(T(1020));
  EXPECT_EQ(copter.supervisor_state(), SupervisorState::kFlying);
  EXPECT_NEAR(copter.HeldCommand()(1), 3.0 * kPi / 180.0, 1e-9);
}

TEST(SimulatedCopterWatchdog, NotFlyingNoLock) {
  SimulatedCopter copter{CopterConfig{}};  // on the floor, never given thrust
  copter.Tick(T(0));
  copter.Tick(T(5000));
  EXPECT_EQ(copter.supervisor_state(), SupervisorState::kIdle);
  EXPECT_EQ(copter.counters().watchdog_shutdowns, 0u);
}

TEST(SimulatedCopterLocalization, EmergencyStopLocks) {
  SimulatedCopter copter(AirborneConfig());
  FlyUntil(copter, 40000, 200);
  EXPECT_GT(copter.HeldCommand()(0), 0.0);
  copter.Handle(crtp::EncodeEmergencyStop(), T(210));
  EXPECT_EQ(copter.supervisor_state(), SupervisorState::kLocked);
  EXPECT_EQ(copter.lock_reason(), LockReason::kEmergencyStop);
  EXPECT_EQ(copter.HeldCommand(), Eigen::Vector3d::Zero());
  copter.Handle(crtp::EncodeRpytSetpoint(0, 0, 0, 40000), T(220));
  EXPECT_EQ(copter.HeldCommand(), Eigen::Vector3d::Zero());
  EXPECT_EQ(copter.counters().emergency_stops, 1u);
}

TEST(SimulatedCopterLocalization, EmergencyStopWatchdogExpiresAfter1000Ms) {
  SimulatedCopter copter(AirborneConfig());
  FlyUntil(copter, 40000, 100);
  copter.Handle(crtp::EncodeEmergencyStopWatchdog(), T(100));
  copter.Tick(T(1080));
  EXPECT_NE(copter.supervisor_state(), SupervisorState::kLocked);
  copter.Tick(T(1100));
  EXPECT_EQ(copter.supervisor_state(), SupervisorState::kLocked);
  EXPECT_EQ(copter.lock_reason(), LockReason::kEmergencyStopWatchdog);
}

TEST(SimulatedCopterLocalization, ExternalPositionAndPoseStored) {
  SimulatedCopter copter{CopterConfig{}};
  copter.Handle(crtp::EncodeExternalPosition({1.0f, 2.0f, 3.0f}), T(0));
  ASSERT_TRUE(copter.external_measurement().has_value());
  EXPECT_EQ(copter.external_measurement()->position_m, Eigen::Vector3d(1, 2, 3));
  EXPECT_FALSE(copter.external_measurement()->quaternion_xyzw.has_value());
  copter.Handle(crtp::EncodeExternalPose({0.5f, 0.25f, 1.0f, 0.0f, 0.0f, 0.0f, 1.0f}), T(10));
  EXPECT_EQ(copter.external_measurement()->position_m, Eigen::Vector3d(0.5, 0.25, 1.0));
  EXPECT_EQ(*copter.external_measurement()->quaternion_xyzw, Eigen::Vector4d(0, 0, 0, 1));
  EXPECT_EQ(copter.counters().external_positions, 1u);
  EXPECT_EQ(copter.counters().external_poses, 1u);
}

// ---- Clock modes and physics ----

TEST(SimulatedCopterPerSetpoint, ExactlyOneStepAndOneStatePerSetpoint) {
  SimulatedCopter copter(AirborneConfig(ClockMode::kPerSetpoint));
  const auto toc = DownloadLogToc(copter, T(0));
  const crtp::LogBlockLayout layout = CreateBlock(copter, toc, 1, kEstimate, T(0));
  const crtp::LogBlockLayout truth_layout = CreateBlock(copter, toc, 2, {"sim.x", "sim.z", "sim.vz"}, T(0));
  StartBlock(copter, 1, 1000, T(0));
  StartBlock(copter, 2, 2550, T(0));
  EXPECT_TRUE(copter.Tick(T(5000)).empty());  // Tick never steps in this mode
  EXPECT_EQ(copter.Summary().steps, 0);

  const uint16_t hover = crtp::ThrustModel().CommandFromThrustNewtons(0.032 * 9.81);
  // k = 0: the zero-thrust setpoint that unlocks the thrust (arming) is answered with the state at rest, no step.
  for (int k = 0; k <= 30; ++k) {
    const Packets out = copter.Handle(crtp::EncodeRpytSetpoint(0, 0, 0, k == 0 ? 0 : hover), T(5000));
    EXPECT_EQ(copter.Summary().steps, k);
    const Packets data = LogData(out);
    ASSERT_EQ(data.size(), 2u);  // every started block, whatever its period
    uint32_t timestamp = 0;
    const std::vector<double> v = Values(layout, data[0], 1, &timestamp);
    EXPECT_EQ(static_cast<int>(timestamp), 20 * k);  // the simulated time
    EXPECT_EQ(v[2], static_cast<double>(static_cast<float>(copter.measurement().state(2))));
    const std::vector<double> t = Values(truth_layout, data[1], 2);
    EXPECT_EQ(t[1], static_cast<double>(static_cast<float>(copter.truth().state(2))));
  }
  // Other packets do not step.
  copter.Handle(crtp::EncodeLinkEcho({}), T(5000));
  copter.Handle(crtp::EncodeStopSetpoint(), T(5000));
  EXPECT_EQ(copter.Summary().steps, 30);
}

// Hover in still air: the thrust model's inverse of m g holds the height. One command step changes the thrust by
// 4 (2a pwm + b) ≈ 1.1e-5 N near hover, so rounding leaves an acceleration error under 1.8e-4 m/s²: at most
// ½ · 1.8e-4 · 5² ≈ 2.3 mm over 5 s. (The default field's turbulence alone moves an open-loop drone by
// decimetres.)
TEST(SimulatedCopterPhysics, HoverThrustHoldsTheStartHeight) {
  CopterConfig config = AirborneConfig();
  config.sim.field.calm_turbulence_std_mps2.setZero();
  config.sim.field.wall_turbulence_std_mps2.setZero();
  config.sim.field.ground_effect = false;
  SimulatedCopter copter(config);
  const double hover_n = config.sim.quadrotor.mass_kg * config.sim.quadrotor.gravity_mps2;
  const uint16_t hover = crtp::ThrustModel().CommandFromThrustNewtons(hover_n);
  // The same fit as dynamics' thrust model.
  EXPECT_NEAR(4 * dynamics::CrazyflieMotorThrustN(hover), crtp::ThrustModel().ThrustNewtonsFromCommand(hover), 1e-12);
  copter.Handle(crtp::EncodeRpytSetpoint(0, 0, 0, 0), T(0));  // unlock, then hover from the first step on
  for (int ms = 0; ms <= 5000; ms += 20) copter.Handle(crtp::EncodeRpytSetpoint(0, 0, 0, hover), T(ms));
  copter.Tick(T(5000));
  EXPECT_NEAR(copter.HeldCommand()(0), hover_n, 1.2e-5);
  EXPECT_EQ(copter.Summary().steps, 250);
  EXPECT_NEAR(copter.truth().state(2), 0.5, 0.003);
  EXPECT_LT(std::abs(copter.truth().state(5)), 1e-3);
  EXPECT_NEAR(copter.measurement().state(2), 0.5, 0.01);
  EXPECT_FALSE(copter.Summary().collided);
  EXPECT_NEAR(copter.Summary().time_flown_s, 5.0, 1e-9);
  EXPECT_EQ(copter.supervisor_state(), SupervisorState::kFlying);
}

TEST(SimulatedCopterPhysics, MotorsOffFalls) {
  SimulatedCopter copter(AirborneConfig());
  copter.Tick(T(0));
  copter.Tick(T(200));
  EXPECT_LT(copter.truth().state(2), 0.5 - 0.15);  // ≈ ½ g t² = 0.196 m
  EXPECT_EQ(copter.Summary().time_flown_s, 0.0);
}

// ---- Bad bytes ----

TEST(SimulatedCopterBadBytes, CountedNeverThrown) {
  SimulatedCopter copter(AirborneConfig());
  const std::vector<radio::Packet> malformed = {
      {},                                    // no header
      radio::Packet(32, 0x3C),               // over 30 payload bytes
      {0x3C, 1, 2, 3},                       // RPYT too short
      {0x5C, 0x03, 0x00},                    // log TOC info with a tail
      {0x5C, 0x02, 0x01},                    // log TOC item id cut
      {0x5D},                                // log control without command
      {0x5D, 0x03, 0x01},                    // start without period
      {0x5D, 0x06, 0x01, 0x0F, 0x00, 0x00},  // create with type 15
      {0x2D, 0x00},                          // param read id cut
      {0x2E, 0x00, 0x00},                    // param write without value
      {0x6C, 0, 0, 0},                       // external position too short
      {0x6D},                                // localization generic without type
      {0x7C},                                // generic setpoint without type
      {0x7C, 0x07, 1, 2},                    // position setpoint too short
      {0x7D, 0x00, 1},                       // notify-stop too short
      {0xDD},                                // platform without command
  };
  const std::vector<radio::Packet> unknown = {
      {0x0C, 'h', 'i'},    // console
      {0x4C, 1},           // memory
      {0x3D, 0},           // port 3 channel 1
      {0x5E, 0},           // log data channel from the host
      {0x5C, 0x00},        // log TOC v1 command
      {0x2F, 0},           // param misc channel
      {0x7C, 0x05, 0, 0},  // generic type 5
      {0x7D, 0x07},        // unknown meta command
      {0x6D, 0x02},        // unknown localization type
      {0xDD, 0x05},        // unknown platform command
      {0xDC, 0x00},        // platform channel 0
      {0xEC, 0},           // port 14
  };
  for (const radio::Packet& p : malformed) EXPECT_NO_THROW(copter.Handle(p, T(0)));
  EXPECT_EQ(copter.counters().malformed_packets, malformed.size());
  const uint64_t malformed_count = copter.counters().malformed_packets;
  for (const radio::Packet& p : unknown) EXPECT_NO_THROW(copter.Handle(p, T(0)));
  EXPECT_EQ(copter.counters().malformed_packets, malformed_count);
  EXPECT_EQ(copter.counters().unknown_packets, unknown.size());

  // Random bytes: never a throw, everything counted, the copter still answers.
  std::mt19937 rng(7);
  uint64_t sent = malformed.size() + unknown.size();
  for (int i = 0; i < 5000; ++i) {
    radio::Packet p(1 + rng() % 31);
    for (uint8_t& b : p) b = static_cast<uint8_t>(rng());
    if ((p[0] >> 4) == static_cast<uint8_t>(crtp::Port::kLocalization)) continue;  // an emergency stop is valid
    EXPECT_NO_THROW(copter.Handle(p, T(i)));
    ++sent;
  }
  EXPECT_EQ(copter.counters().packets_handled, sent);
  // Most random bytes address no service or fit no layout.
  EXPECT_GT(copter.counters().malformed_packets + copter.counters().unknown_packets, sent * 8 / 10);
  EXPECT_EQ(copter.Handle(crtp::EncodeLinkEcho({42}), T(6000)).back(), (radio::Packet{0xF0, 42}));
}

// ---- Preconditions ----

TEST(SimulatedCopterConfig, Throws) {
  CopterConfig config;
  config.log_toc.push_back(config.log_toc.front());
  EXPECT_THROW(SimulatedCopter{config}, std::invalid_argument);  // duplicate
  config = CopterConfig{};
  config.log_toc.push_back({"stateEstimate", "late", crtp::LogVariableType::kFloat, LogSource::kEstimateX});
  EXPECT_THROW(SimulatedCopter{config}, std::invalid_argument);  // group split in two runs
  config = CopterConfig{};
  config.log_toc.push_back({"averyveryverylonggroup", "name", crtp::LogVariableType::kFloat, LogSource::kTrueX});
  EXPECT_THROW(SimulatedCopter{config}, std::invalid_argument);  // 22 + 4 + 2 > 26
  config = CopterConfig{};
  config.log_toc.push_back({"z", "half", crtp::LogVariableType::kFp16, LogSource::kTrueX});
  EXPECT_THROW(SimulatedCopter{config}, std::invalid_argument);
  config = CopterConfig{};
  config.param_toc.push_back({"z", "big", crtp::ParamValueType::kUint8, true, false, 300.0});
  EXPECT_THROW(SimulatedCopter{config}, std::invalid_argument);
  config = CopterConfig{};
  config.battery.empty_v = 5.0;
  EXPECT_THROW(SimulatedCopter{config}, std::invalid_argument);
  config = CopterConfig{};
  config.thrust_model.motor_count = 0;
  EXPECT_THROW(SimulatedCopter{config}, std::invalid_argument);
  config = CopterConfig{};
  config.start_position_m = Eigen::Vector3d(0, 0, -1);
  EXPECT_THROW(SimulatedCopter{config}, std::invalid_argument);
  config = CopterConfig{};
  config.sim.control_period_s = 0.0;
  EXPECT_THROW(SimulatedCopter{config}, std::invalid_argument);
}

TEST(SimulatedCopterConfig, TimeBackwardsThrows) {
  SimulatedCopter copter{CopterConfig{}};
  copter.Tick(T(100));
  EXPECT_THROW(copter.Tick(T(99)), std::invalid_argument);
  EXPECT_THROW(copter.Handle(crtp::EncodeNullPacket(), T(50)), std::invalid_argument);
}

}  // namespace
}  // namespace skyshield::crtp_sim
