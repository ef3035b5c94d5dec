// The Crazyflie backend over in-process links to the protocol-level simulated copter (common/crtp_sim): lockstep
// agreement with the direct simulator backend (the radio path is byte-faithful), the connect report and the TOC
// cache, the wall-clock log stream and a lost link, a faulty channel, bad bytes from the copter, the emergency
// stop and disarm, and a low battery. No sockets.
#include "drone_gateway/crazyflie_backend.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>  // mkdtemp
#include <filesystem>
#include <memory>
#include <optional>
#include <random>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "config/scenario_loader.h"
#include "crtp/crtp_packet.h"
#include "crtp/log_packets.h"
#include "crtp_sim/copter_runner.h"
#include "crtp_sim/simulated_copter.h"
#include "drone_gateway/drone_gateway_config.h"
#include "radio/in_process_link.h"
#include "util/math_constants.h"

namespace skyshield::drone_gateway {
namespace {

using namespace std::chrono_literals;

constexpr char kScenarioPath[] = "deploy/scenarios/canyon_small.textproto";

/// The copter `skyshield sim-copter --scenario S --clock C` builds (services/skyshield/sim_copter_command.cc):
/// the scenario's simulation, at rest on the floor at the flight plan's start, the scenario's simulation seed.
crtp_sim::CopterConfig SimCopterConfig(const config::Scenario& scenario, crtp_sim::ClockMode clock_mode) {
  crtp_sim::CopterConfig config;
  config.sim = scenario.sim;
  config.start_position_m = Eigen::Vector3d(scenario.flight_plan.start_xy_m.x(), scenario.flight_plan.start_xy_m.y(),
                                            scenario.sim.world.floor_z_m() + scenario.sim.drone.footprint_half_extents_m.z());
  config.seed = scenario.seeds.simulation;
  if (scenario.crazyflie) {
    config.thrust_model.a = scenario.crazyflie->thrust_a;
    config.thrust_model.b = scenario.crazyflie->thrust_b;
    config.thrust_model.c = scenario.crazyflie->thrust_c;
  }
  config.clock_mode = clock_mode;
  config.Validate();
  return config;
}

/// The gateway's backend configuration for the scenario, without the user's TOC cache directory.
CrazyflieBackendConfig BackendConfig(const config::Scenario& scenario, bool lockstep) {
  CrazyflieBackendConfig config = BuildCrazyflieBackendConfig(scenario, "inprocess:", lockstep);
  config.client.toc_cache_dir.clear();
  return config;
}

/// A simulated copter run on the copter end of an in-process pair; the host end goes to the backend.
struct CopterRig {
  explicit CopterRig(const crtp_sim::CopterConfig& config, const radio::LinkFaults& faults = {}, uint64_t link_seed = 1)
      : pair(radio::InProcessLinkPair(faults, link_seed)), copter(config), runner(std::make_unique<crtp_sim::CopterRunner>(copter, *pair.copter)) {}
  std::unique_ptr<radio::CrtpLink> TakeHost() { return std::move(pair.host); }

  radio::InProcessLink pair;
  crtp_sim::SimulatedCopter copter;
  std::unique_ptr<crtp_sim::CopterRunner> runner;
};

/// A host link that forwards to another until Cut(): then everything is lost both ways, as on a radio out of
/// range (Send still reports success: the sender cannot tell).
class CuttableLink final : public radio::CrtpLink {
 public:
  explicit CuttableLink(std::unique_ptr<radio::CrtpLink> link) : link_(std::move(link)) {}
  void Cut() { cut_ = true; }
  bool Send(const radio::Packet& packet) override { return cut_ ? true : link_->Send(packet); }
  std::optional<radio::Packet> Receive(std::chrono::milliseconds timeout) override {
    std::optional<radio::Packet> packet = link_->Receive(timeout);
    return cut_ ? std::nullopt : packet;
  }
  radio::LinkStatistics statistics() const override { return link_->statistics(); }
  bool connected() const override { return link_->connected(); }
  std::string uri() const override { return link_->uri(); }
  void Close() override { link_->Close(); }

 private:
  std::unique_ptr<radio::CrtpLink> link_;
  std::atomic<bool> cut_{false};
};

/// |a − b| within float32 rounding of b: the copter logs float32.
bool NearFloat(double a, double b) { return std::abs(a - b) <= 1e-6 + 1e-6 * std::abs(b); }

::testing::AssertionResult NearFloat(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  if (a.size() != b.size()) return ::testing::AssertionFailure() << "sizes " << a.size() << " and " << b.size();
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    if (!NearFloat(a(i), b(i))) {
      return ::testing::AssertionFailure() << "component " << i << ": " << a(i) << " vs " << b(i) << " (difference " << a(i) - b(i) << ")";
    }
  }
  return ::testing::AssertionSuccess();
}

/// A counter `name=N` of the backend's health detail (the client's counters are not exposed otherwise).
uint64_t HealthCounter(const std::string& detail, const std::string& name) {
  std::smatch match;
  if (!std::regex_search(detail, match, std::regex("(^| )" + name + "=([0-9]+)"))) {
    ADD_FAILURE() << "no " << name << " in '" << detail << "'";
    return 0;
  }
  return std::stoull(match[2].str());
}

/// An altitude hold at 0.4 m with small roll and pitch swings (inside U): the drone climbs and tilts both ways,
/// so that a wrong sign, a lost step or a corrupted byte shows in the state.
dynamics::Input TestInput(const dynamics::QuadrotorParams& params, const loop::StateSample& m, int step) {
  const double thrust_n = params.HoverThrustN() + 0.3 * (0.4 - m.x(2)) - 0.1 * m.x(5);
  const double phase = 2.0 * util::kPi * step / 50.0;
  const dynamics::Input u(thrust_n, 0.05 * std::sin(phase), 0.04 * std::cos(phase));
  return u.cwiseMax(params.InputLower()).cwiseMin(params.InputUpper());
}

/// Polls `done` for up to `timeout`.
template <typename F>
bool WaitFor(F done, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!done()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(2ms);
  }
  return true;
}

class CrazyflieBackendTest : public ::testing::Test {
 protected:
  const config::Scenario scenario_ = config::LoadScenarioFile(kScenarioPath);
};

// The radio path is byte-faithful: in lockstep, the copter behind the link and the simulator called directly
// fly the same steps with the same noise draws, so every state agrees to the float32 of the log stream.
TEST_F(CrazyflieBackendTest, LockstepAgreesWithTheSimBackendEveryStep) {
  CopterRig rig(SimCopterConfig(scenario_, crtp_sim::ClockMode::kPerSetpoint));
  const CrazyflieBackendConfig config = BackendConfig(scenario_, /*lockstep=*/true);
  CrazyflieBackend radio_backend(config, rig.TakeHost());
  const std::unique_ptr<SimBackend> sim_backend = BuildSimBackend(scenario_);  // the copter's seed
  const crtp::ThrustModel& thrust_model = config.thrust_model;

  ASSERT_TRUE(NearFloat(radio_backend.Measure().x, sim_backend->Measure().x)) << "at rest, before the first step";
  for (int step = 0; step < 200; ++step) {
    SCOPED_TRACE("step " + std::to_string(step));
    const dynamics::Input requested = TestInput(scenario_.quadrotor, sim_backend->Measure(), step);
    const dynamics::Input applied = radio_backend.Apply(requested);
    // The simulator flies what went on the wire, so that both fly the same input.
    const dynamics::Input sim_applied = sim_backend->Apply(applied);

    // The applied input is the requested one but for the 16-bit thrust command and float32 degrees.
    const uint16_t command = thrust_model.CommandFromThrustNewtons(requested(0));
    ASSERT_GT(command, 0);
    const double command_step_n = std::max(thrust_model.ThrustNewtonsFromCommand(command + 1) - thrust_model.ThrustNewtonsFromCommand(command),
                                           thrust_model.ThrustNewtonsFromCommand(command) - thrust_model.ThrustNewtonsFromCommand(command - 1));
    EXPECT_LE(std::abs(applied(0) - requested(0)), command_step_n);
    EXPECT_EQ(applied(0), thrust_model.ThrustNewtonsFromCommand(command));
    EXPECT_NEAR(applied(1), requested(1), 1e-7 * std::abs(requested(1)) + 1e-15);
    EXPECT_NEAR(applied(2), requested(2), 1e-7 * std::abs(requested(2)) + 1e-15);
    EXPECT_NEAR(sim_applied(0), applied(0), 1e-12) << "the simulator saturated what the copter flew";

    const loop::StateSample radio_state = radio_backend.Measure();
    const loop::StateSample sim_state = sim_backend->Measure();
    ASSERT_TRUE(NearFloat(radio_state.x, sim_state.x));
    // Roll and the physical pitch (the copter logs the negated pitch; the backend turns it back).
    ASSERT_TRUE(NearFloat(radio_state.attitude_rad, sim_state.attitude_rad));
    ASSERT_TRUE(NearFloat(radio_state.position_std_m, sim_state.position_std_m)) << "from kalman.var*";
    EXPECT_NEAR(radio_state.sim_time_s, sim_state.sim_time_s, 1e-9);
    EXPECT_EQ(radio_state.source, loop::StateSource::kOnboard);

    const std::optional<loop::TruthSample> radio_truth = radio_backend.Truth();
    const std::optional<loop::TruthSample> sim_truth = sim_backend->Truth();
    ASSERT_TRUE(radio_truth.has_value()) << "the simulated copter logs the sim group";
    ASSERT_TRUE(NearFloat(radio_truth->true_position_m, sim_truth->true_position_m));
    ASSERT_TRUE(NearFloat(radio_truth->true_velocity_mps, sim_truth->true_velocity_mps));
    EXPECT_EQ(radio_truth->collided, sim_truth->collided);
    EXPECT_EQ(radio_backend.collided(), sim_backend->collided());
    EXPECT_EQ(radio_backend.Trouble(), "");
  }
  // Not a flight at rest: the drone climbed and swung both ways, so the agreement above means something.
  EXPECT_GT(sim_backend->Truth()->true_position_m.z(), 0.2);
  EXPECT_GT(sim_backend->Truth()->true_position_m.head<2>().norm(), 1e-3);
  EXPECT_EQ(radio_backend.late_samples(), 0u);
  EXPECT_EQ(rig.runner->Summary().steps, 200) << "one step per setpoint, none for the arming";
}

// The connect report names what the copter has; a TOC cache makes the second connect skip the download.
TEST_F(CrazyflieBackendTest, ConnectReportDescribesTheSimulatedCopterAndTheTocCacheIsUsed) {
  char dir_template[] = "/tmp/crazyflie_backend_test_XXXXXX";
  ASSERT_NE(mkdtemp(dir_template), nullptr);
  const std::string cache_dir = dir_template;

  CrazyflieBackendConfig config = BackendConfig(scenario_, /*lockstep=*/true);
  config.client.toc_cache_dir = cache_dir;
  const crtp_sim::CopterConfig copter_config = SimCopterConfig(scenario_, crtp_sim::ClockMode::kPerSetpoint);

  CopterRig first_rig(copter_config);
  CrazyflieBackend first(config, first_rig.TakeHost());
  const crazyflie::ConnectReport& r = first.connect_report();
  EXPECT_EQ(r.protocol_version, 12);
  EXPECT_EQ(r.firmware, copter_config.firmware_version);
  EXPECT_EQ(r.log_toc_crc, first_rig.copter.log_toc_crc());
  EXPECT_EQ(r.log_variables, crtp_sim::DefaultLogToc().size());
  EXPECT_FALSE(r.log_toc_from_cache);
  EXPECT_EQ(r.parameters, crtp_sim::DefaultParamToc().size());
  EXPECT_TRUE(r.sim_truth);
  EXPECT_TRUE(r.position_variance);
  ASSERT_EQ(r.params_read.count("stabilizer.estimator"), 1u);
  EXPECT_EQ(r.params_read.at("stabilizer.estimator"), 2.0);
  EXPECT_TRUE(r.params_missing.empty());
  EXPECT_TRUE(std::filesystem::exists(crazyflie::LogToc::CachePath(cache_dir, r.log_toc_crc)));
  const uint64_t first_connect_packets = first_rig.runner->counters().received;

  CopterRig second_rig(copter_config);
  CrazyflieBackend second(config, second_rig.TakeHost());
  const crazyflie::ConnectReport& cached = second.connect_report();
  EXPECT_TRUE(cached.log_toc_from_cache);
  EXPECT_EQ(cached.log_toc_crc, r.log_toc_crc);
  EXPECT_EQ(cached.log_variables, r.log_variables);
  EXPECT_TRUE(cached.sim_truth);
  EXPECT_TRUE(cached.position_variance);
  EXPECT_EQ(cached.params_read, r.params_read);
  // The TOC items were not asked for again.
  EXPECT_LE(second_rig.runner->counters().received + r.log_variables, first_connect_packets);

  // As good: both fly the same steps to the same states.
  for (int step = 0; step < 20; ++step) {
    const dynamics::Input u = TestInput(scenario_.quadrotor, first.Measure(), step);
    EXPECT_EQ(first.Apply(u), second.Apply(u));
    ASSERT_EQ(first.Measure().x, second.Measure().x) << "step " << step;
    ASSERT_EQ(first.Truth()->true_position_m, second.Truth()->true_position_m) << "step " << step;
  }
  std::filesystem::remove_all(cache_dir);
}

// As the firmware: the copter's own 50 Hz clock, the host not in lockstep; a copter that goes silent is trouble.
TEST_F(CrazyflieBackendTest, WallClockCopterStreamsAtTheLogRateAndSilenceIsTrouble) {
  CopterRig rig(SimCopterConfig(scenario_, crtp_sim::ClockMode::kWall));
  CrazyflieBackendConfig config = BackendConfig(scenario_, /*lockstep=*/false);
  config.link_lost_after = 100ms;
  CrazyflieBackend backend(config, rig.TakeHost());
  ASSERT_EQ(config.client.log_period_ms, 20u);

  const loop::StateSample before = backend.Measure();
  const uint64_t samples_before = HealthCounter(backend.HealthDetail(), "samples");
  const auto start = std::chrono::steady_clock::now();
  for (int step = 0; std::chrono::steady_clock::now() - start < 500ms; ++step) {
    backend.Apply(TestInput(scenario_.quadrotor, backend.Measure(), step));
    std::this_thread::sleep_for(20ms);
  }
  const uint64_t samples = HealthCounter(backend.HealthDetail(), "samples") - samples_before;
  EXPECT_GE(samples, 15u) << "about 25 expected in 0.5 s at 50 Hz";
  EXPECT_LE(samples, 40u) << "about 25 expected in 0.5 s at 50 Hz";
  const loop::StateSample after = backend.Measure();
  EXPECT_NE(after.x, before.x);
  EXPECT_GT(after.x(2), before.x(2)) << "the drone took off";
  EXPECT_EQ(backend.Trouble(), "");

  rig.runner->Stop();
  std::this_thread::sleep_for(300ms);
  EXPECT_NE(backend.Trouble().find("no state from the copter"), std::string::npos) << backend.Trouble();
}

// The backend says when its latest state arrived (the gateway's state age and tick phase), and locks the tick to
// the states only in real time and as the scenario says (crazyflie { tick_phase }, default "after_state").
TEST_F(CrazyflieBackendTest, TheStatesArrivalIsReportedAndTheTickLockFollowsTheScenario) {
  config::Scenario locked = scenario_;
  if (!locked.crazyflie) locked.crazyflie.emplace();  // the defaults: the lock
  config::Scenario free = locked;
  free.crazyflie->tick_after_state = false;
  EXPECT_TRUE(BackendConfig(locked, /*lockstep=*/false).tick_after_state);
  EXPECT_FALSE(BackendConfig(free, /*lockstep=*/false).tick_after_state);

  CopterRig rig(SimCopterConfig(locked, crtp_sim::ClockMode::kWall));
  CrazyflieBackend backend(BackendConfig(locked, /*lockstep=*/false), rig.TakeHost());
  EXPECT_TRUE(backend.LocksTickToState());
  std::optional<std::chrono::steady_clock::time_point> previous;
  int advanced = 0;
  for (int step = 0; step < 10; ++step) {
    backend.Apply(TestInput(scenario_.quadrotor, backend.Measure(), step));
    std::this_thread::sleep_for(20ms);
    const auto received = backend.StateReceivedAt();
    ASSERT_TRUE(received.has_value());
    const auto now = std::chrono::steady_clock::now();
    EXPECT_LE(*received, now);
    EXPECT_LT(now - *received, 100ms) << "a state at 50 Hz is never this old";
    if (previous && *received > *previous) ++advanced;
    previous = received;
  }
  EXPECT_GE(advanced, 5) << "each new sample moves the arrival time";

  CopterRig lockstep_rig(SimCopterConfig(locked, crtp_sim::ClockMode::kPerSetpoint));
  CrazyflieBackend lockstep_backend(BackendConfig(locked, /*lockstep=*/true), lockstep_rig.TakeHost());
  EXPECT_FALSE(lockstep_backend.LocksTickToState()) << "lockstep has no tick to lock";
}

// A lossy, reordering channel costs samples, never the flight.
TEST_F(CrazyflieBackendTest, LockstepFliesThroughLossAndReordering) {
  radio::LinkFaults faults;
  faults.loss = 0.05;
  faults.reorder = 0.05;
  for (const uint64_t link_seed : {1u, 2u}) {
    SCOPED_TRACE("link seed " + std::to_string(link_seed));
    CopterRig rig(SimCopterConfig(scenario_, crtp_sim::ClockMode::kPerSetpoint), faults, link_seed);
    CrazyflieBackendConfig config = BackendConfig(scenario_, /*lockstep=*/true);
    config.lockstep_sample_timeout = 25ms;  // the in-process round trip takes well under 1 ms
    config.client.request_timeout = 25ms;
    std::unique_ptr<CrazyflieBackend> backend;
    ASSERT_NO_THROW(backend = std::make_unique<CrazyflieBackend>(config, rig.TakeHost()));
    const double start_z = backend->Measure().x(2);
    for (int step = 0; step < 200; ++step) {
      ASSERT_NO_THROW(backend->Apply(TestInput(scenario_.quadrotor, backend->Measure(), step))) << "step " << step;
    }
    EXPECT_GT(backend->Measure().x(2), start_z + 0.1) << "states came through: the drone climbed";
    EXPECT_LT(backend->late_samples(), 100u);
    EXPECT_EQ(HealthCounter(backend->HealthDetail(), "late_samples"), backend->late_samples());
  }
}

// Total loss after connecting: three setpoints in a row without a sample are a lost link.
TEST_F(CrazyflieBackendTest, LockstepTotalLossIsTroubleAfterThreeMissingSamples) {
  CopterRig rig(SimCopterConfig(scenario_, crtp_sim::ClockMode::kPerSetpoint));
  auto link = std::make_unique<CuttableLink>(rig.TakeHost());
  CuttableLink* cuttable = link.get();
  CrazyflieBackendConfig config = BackendConfig(scenario_, /*lockstep=*/true);
  config.lockstep_sample_timeout = 50ms;
  CrazyflieBackend backend(config, std::move(link));
  for (int step = 0; step < 5; ++step) backend.Apply(TestInput(scenario_.quadrotor, backend.Measure(), step));
  EXPECT_EQ(backend.Trouble(), "");
  EXPECT_EQ(backend.late_samples(), 0u);

  cuttable->Cut();
  const dynamics::Input hover = scenario_.quadrotor.HoverInput();
  backend.Apply(hover);
  backend.Apply(hover);
  EXPECT_EQ(backend.Trouble(), "") << "two missing samples are not yet a lost link";
  backend.Apply(hover);
  EXPECT_NE(backend.Trouble().find("no state from the copter"), std::string::npos) << backend.Trouble();
  EXPECT_EQ(backend.late_samples(), 3u);
}

/// What a MeddlingCopter does to the simulated copter's traffic.
struct Meddling {
  /// After each answer, 0..3 garbage packets: random bytes, log data of blocks the host never created, truncated
  /// log data of its blocks.
  bool garbage = false;
  /// Log data of block b carries the timestamp + (b − 1)·block_phase_ms, as the firmware's blocks do, each on its
  /// own timer started by its own request (log.c logStartBlock).
  uint32_t block_phase_ms = 0;
  /// The copter's first answer to a log block create is lost (the host sends it again and gets EEXIST).
  bool lose_first_create_reply = false;
  /// The log data answering the first setpoint (the arming one) is lost.
  bool lose_first_setpoint_answer = false;
};

/// A copter that answers as the simulated one (in its per-setpoint mode), meddled with, on its own thread.
class MeddlingCopter {
 public:
  MeddlingCopter(const crtp_sim::CopterConfig& config, radio::CopterPort& port, Meddling meddling)
      : copter_(config), port_(port), meddling_(meddling) {
    thread_ = std::thread([this] { Loop(); });
  }
  ~MeddlingCopter() {
    stop_ = true;
    thread_.join();
  }
  uint64_t garbage_sent() const { return garbage_sent_; }

 private:
  void Loop() {
    std::mt19937_64 random(7);
    while (!stop_) {
      const std::optional<radio::Packet> packet = port_.Receive(1ms);
      if (!packet) continue;
      const bool setpoint = IsPort(*packet, crtp::Port::kSetpoint, 0);
      for (radio::Packet reply : copter_.Handle(*packet, crtp_sim::Clock::now())) {
        if (setpoint && meddling_.lose_first_setpoint_answer && !lost_setpoint_answer_) continue;
        if (meddling_.lose_first_create_reply && !lost_create_reply_ && IsPort(reply, crtp::Port::kLog, crtp::kLogControlChannel) &&
            reply.size() > 1 && reply[1] == static_cast<uint8_t>(crtp::LogControlCommand::kCreateBlockV2)) {
          lost_create_reply_ = true;
          continue;
        }
        if (meddling_.block_phase_ms > 0) ShiftLogTimestamp(reply);
        port_.Send(reply);
      }
      if (setpoint) lost_setpoint_answer_ = true;
      const int count = meddling_.garbage ? std::uniform_int_distribution<int>(0, 3)(random) : 0;
      for (int i = 0; i < count; ++i) {
        if (port_.Send(Garbage(random))) ++garbage_sent_;
      }
    }
  }

  static bool IsPort(const radio::Packet& packet, crtp::Port port, uint8_t channel) {
    const auto frame = crtp::DecodeFrame(crtp::AsSpan(packet));
    return frame.ok() && frame.value().port == static_cast<uint8_t>(port) && frame.value().channel == channel;
  }

  void ShiftLogTimestamp(radio::Packet& packet) const {
    const auto data = crtp::DecodeLogData(crtp::AsSpan(packet));
    if (!data.ok()) return;
    const uint32_t t = (data.value().timestamp_ms + (data.value().block_id - 1u) * meddling_.block_phase_ms) & crtp::kMaxLogTimestampMs;
    // [header][block id][u24 timestamp LE][values]
    for (int k = 0; k < 3; ++k) packet[2 + k] = static_cast<uint8_t>(t >> (8 * k));
  }

  static radio::Packet Garbage(std::mt19937_64& random) {
    auto byte = [&random] { return static_cast<uint8_t>(std::uniform_int_distribution<int>(0, 255)(random)); };
    const int kind = std::uniform_int_distribution<int>(0, 2)(random);
    if (kind == 0) {
      // Any bytes, 0..40 of them (the in-process port refuses the empty and the over-long, as a radio would).
      radio::Packet bytes(std::uniform_int_distribution<size_t>(0, 40)(random));
      for (uint8_t& b : bytes) b = byte();
      return bytes;
    }
    crtp::LogData data;
    data.timestamp_ms = std::uniform_int_distribution<uint32_t>(0, crtp::kMaxLogTimestampMs)(random);
    if (kind == 1) {
      data.block_id = static_cast<uint8_t>(std::uniform_int_distribution<int>(6, 255)(random));  // the host made 1..5
      data.values.resize(std::uniform_int_distribution<size_t>(0, 26)(random));
    } else {
      data.block_id = static_cast<uint8_t>(std::uniform_int_distribution<int>(1, 5)(random));
      data.values.resize(std::uniform_int_distribution<size_t>(0, 11)(random));  // every block has >= 12 bytes
    }
    for (uint8_t& b : data.values) b = byte();
    return crtp::EncodeLogData(data);
  }

  crtp_sim::SimulatedCopter copter_;
  radio::CopterPort& port_;
  const Meddling meddling_;
  std::atomic<bool> stop_{false};
  std::atomic<uint64_t> garbage_sent_{0};
  bool lost_create_reply_ = false;
  bool lost_setpoint_answer_ = false;
  std::thread thread_;
};

/// Flies `steps` lockstep steps on `backend` and a SimBackend of the scenario side by side; the states must agree.
void ExpectStatesAgreeWithTheSimBackend(const config::Scenario& scenario, CrazyflieBackend& backend, int steps) {
  const std::unique_ptr<SimBackend> sim_backend = BuildSimBackend(scenario);
  for (int step = 0; step < steps; ++step) {
    const dynamics::Input applied = backend.Apply(TestInput(scenario.quadrotor, sim_backend->Measure(), step));
    sim_backend->Apply(applied);
    ASSERT_TRUE(NearFloat(backend.Measure().x, sim_backend->Measure().x)) << "step " << step;
    ASSERT_TRUE(NearFloat(backend.Truth()->true_position_m, sim_backend->Truth()->true_position_m)) << "step " << step;
  }
  EXPECT_EQ(backend.late_samples(), 0u);
  EXPECT_EQ(backend.Trouble(), "");
}

// Garbage from the copter is counted and ignored: the requests match their replies by port, channel and
// prefix, and log data is decoded against the blocks the host created, so the connect succeeds and the states
// are exactly those of a clean link.
TEST_F(CrazyflieBackendTest, GarbageFromTheCopterIsCountedAndChangesNothing) {
  radio::InProcessLink pair = radio::InProcessLinkPair();
  Meddling meddling;
  meddling.garbage = true;
  MeddlingCopter copter(SimCopterConfig(scenario_, crtp_sim::ClockMode::kPerSetpoint), *pair.copter, meddling);
  std::unique_ptr<CrazyflieBackend> backend;
  ASSERT_NO_THROW(backend = std::make_unique<CrazyflieBackend>(BackendConfig(scenario_, /*lockstep=*/true), std::move(pair.host)));
  ExpectStatesAgreeWithTheSimBackend(scenario_, *backend, 100);
  EXPECT_GT(copter.garbage_sent(), 100u);
  EXPECT_GT(HealthCounter(backend->HealthDetail(), "bad_packets"), 0u);
}

// The blocks of one sample with timestamps a few ms apart (as from the firmware) still make one sample each.
TEST_F(CrazyflieBackendTest, BlocksWithStaggeredTimestampsMakeOneSample) {
  radio::InProcessLink pair = radio::InProcessLinkPair();
  Meddling meddling;
  meddling.block_phase_ms = 2;  // blocks 1..5 at +0, +2, .., +8 ms: under half the 20 ms log period
  MeddlingCopter copter(SimCopterConfig(scenario_, crtp_sim::ClockMode::kPerSetpoint), *pair.copter, meddling);
  CrazyflieBackend backend(BackendConfig(scenario_, /*lockstep=*/true), std::move(pair.host));
  ExpectStatesAgreeWithTheSimBackend(scenario_, backend, 50);
  EXPECT_EQ(HealthCounter(backend.HealthDetail(), "incomplete_samples"), 0u);
}

// A lost reply to a log block create: the create is sent again, refused EEXIST, and that block is the host's.
TEST_F(CrazyflieBackendTest, RepeatedBlockCreateAfterALostReplyConnects) {
  radio::InProcessLink pair = radio::InProcessLinkPair();
  Meddling meddling;
  meddling.lose_first_create_reply = true;
  MeddlingCopter copter(SimCopterConfig(scenario_, crtp_sim::ClockMode::kPerSetpoint), *pair.copter, meddling);
  CrazyflieBackendConfig config = BackendConfig(scenario_, /*lockstep=*/true);
  config.client.request_timeout = 20ms;
  std::unique_ptr<CrazyflieBackend> backend;
  ASSERT_NO_THROW(backend = std::make_unique<CrazyflieBackend>(config, std::move(pair.host)));
  ExpectStatesAgreeWithTheSimBackend(scenario_, *backend, 20);
}

// A lost answer to the arming setpoint: a per-setpoint copter sends nothing more, so the backend arms again.
TEST_F(CrazyflieBackendTest, LostAnswerToTheArmingSetpointIsSentForAgain) {
  radio::InProcessLink pair = radio::InProcessLinkPair();
  Meddling meddling;
  meddling.lose_first_setpoint_answer = true;
  MeddlingCopter copter(SimCopterConfig(scenario_, crtp_sim::ClockMode::kPerSetpoint), *pair.copter, meddling);
  CrazyflieBackendConfig config = BackendConfig(scenario_, /*lockstep=*/true);
  config.lockstep_sample_timeout = 50ms;
  std::unique_ptr<CrazyflieBackend> backend;
  ASSERT_NO_THROW(backend = std::make_unique<CrazyflieBackend>(config, std::move(pair.host)));
  const double start_z = backend->Measure().x(2);
  for (int step = 0; step < 50; ++step) backend->Apply(TestInput(scenario_.quadrotor, backend->Measure(), step));
  EXPECT_GT(backend->Measure().x(2), start_z + 0.05);
  EXPECT_EQ(backend->late_samples(), 0u);
}

// A copter that never answers: the connect names the step and the link.
TEST_F(CrazyflieBackendTest, SilentCopterFailsTheConnectAtTheLinkCheck) {
  radio::InProcessLink pair = radio::InProcessLinkPair();  // nobody reads the copter end
  CrazyflieBackendConfig config = BackendConfig(scenario_, /*lockstep=*/true);
  config.client.request_timeout = 20ms;
  config.client.attempts = 3;
  try {
    CrazyflieBackend backend(config, std::move(pair.host));
    FAIL() << "connected to a silent copter";
  } catch (const crazyflie::ConnectError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("link check (echo)"), std::string::npos) << message;
    EXPECT_NE(message.find("inprocess:"), std::string::npos) << message;
  }
}

// The emergency stop locks the copter's supervisor, and no stop setpoint follows it.
TEST_F(CrazyflieBackendTest, EmergencyStopLocksTheCopter) {
  CopterRig rig(SimCopterConfig(scenario_, crtp_sim::ClockMode::kPerSetpoint));
  CrazyflieBackend backend(BackendConfig(scenario_, /*lockstep=*/true), rig.TakeHost());
  for (int step = 0; step < 10; ++step) backend.Apply(TestInput(scenario_.quadrotor, backend.Measure(), step));
  EXPECT_EQ(rig.runner->Summary().supervisor_state, crtp_sim::SupervisorState::kFlying);

  backend.EmergencyStop();
  backend.Disarm();  // a no-op now: the emergency stop holds the motors off
  ASSERT_TRUE(WaitFor([&] { return rig.runner->Summary().supervisor_state == crtp_sim::SupervisorState::kLocked; }, 2000ms));
  EXPECT_EQ(rig.runner->Summary().lock_reason, crtp_sim::LockReason::kEmergencyStop);
  ASSERT_TRUE(WaitFor([&] { return rig.runner->CopterCountersNow().emergency_stops == 3; }, 2000ms)) << "sent three times";
  std::this_thread::sleep_for(50ms);
  EXPECT_EQ(rig.runner->CopterCountersNow().stop_setpoints, 0u);
}

// Disarm after a normal flight sends the stop setpoint and hands the commander back.
TEST_F(CrazyflieBackendTest, DisarmSendsTheStopSetpoint) {
  CopterRig rig(SimCopterConfig(scenario_, crtp_sim::ClockMode::kPerSetpoint));
  CrazyflieBackend backend(BackendConfig(scenario_, /*lockstep=*/true), rig.TakeHost());
  for (int step = 0; step < 10; ++step) backend.Apply(TestInput(scenario_.quadrotor, backend.Measure(), step));
  EXPECT_EQ(rig.runner->CopterCountersNow().stop_setpoints, 0u);
  backend.Disarm();
  ASSERT_TRUE(WaitFor([&] { return rig.runner->CopterCountersNow().stop_setpoints > 0; }, 2000ms));
  EXPECT_TRUE(WaitFor([&] { return rig.runner->CopterCountersNow().notify_setpoints_stop > 0; }, 2000ms));
  EXPECT_EQ(rig.runner->Summary().lock_reason, crtp_sim::LockReason::kNone);
}

// A battery below low_battery_v for low_battery_samples samples in a row is trouble, not one sample earlier.
TEST_F(CrazyflieBackendTest, LowBatteryIsTroubleAfterLowBatterySamples) {
  crtp_sim::CopterConfig copter_config = SimCopterConfig(scenario_, crtp_sim::ClockMode::kPerSetpoint);
  copter_config.battery.full_v = 2.9;
  copter_config.battery.empty_v = 2.8;
  CopterRig rig(copter_config);
  const CrazyflieBackendConfig config = BackendConfig(scenario_, /*lockstep=*/true);
  ASSERT_GT(config.low_battery_samples, 1);
  ASSERT_GT(config.low_battery_v, copter_config.battery.full_v);
  CrazyflieBackend backend(config, rig.TakeHost());
  for (int step = 0; step + 1 < config.low_battery_samples; ++step) {
    backend.Apply(TestInput(scenario_.quadrotor, backend.Measure(), step));
    ASSERT_EQ(backend.Trouble(), "") << "step " << step;
  }
  backend.Apply(scenario_.quadrotor.HoverInput());
  EXPECT_NE(backend.Trouble().find("low battery"), std::string::npos) << backend.Trouble();
  EXPECT_NE(backend.HealthDetail().find("vbat=2.9"), std::string::npos) << backend.HealthDetail();
}

/// A motion-capture pose of drone cf1 (as the gateway hands it to the backend after validation).
loop::MocapPoseSample MocapPose(uint64_t seq, const Eigen::Vector3d& position_m, const Eigen::Vector4d& quaternion_xyzw) {
  loop::MocapPoseSample m;
  m.drone_id = "cf1";
  m.seq = seq;
  m.position_m = position_m;
  m.quaternion_xyzw = quaternion_xyzw;
  return m;
}

// Every pose goes to the copter as an external pose (localization port), the values as float32; the onboard
// state source is not changed by it.
TEST_F(CrazyflieBackendTest, MocapPosesAreForwardedAsExternalPoses) {
  CopterRig rig(SimCopterConfig(scenario_, crtp_sim::ClockMode::kPerSetpoint));
  CrazyflieBackend backend(BackendConfig(scenario_, /*lockstep=*/true), rig.TakeHost());
  ASSERT_EQ(BackendConfig(scenario_, true).state_source, loop::StateSource::kOnboard) << "the default";
  EXPECT_EQ(rig.runner->CopterCountersNow().external_poses, 0u);
  const Eigen::Vector4d quaternion(0.1, -0.2, 0.3, std::sqrt(1.0 - 0.14));
  Eigen::Vector3d last_position;
  for (uint64_t seq = 1; seq <= 5; ++seq) {
    last_position = Eigen::Vector3d(0.123456789 * static_cast<double>(seq), -1.0 / 3.0, 0.5 + 0.01 * static_cast<double>(seq));
    backend.OnMocapPose(MocapPose(seq, last_position, quaternion));
    backend.Apply(TestInput(scenario_.quadrotor, backend.Measure(), static_cast<int>(seq)));
  }
  ASSERT_TRUE(WaitFor([&] { return rig.runner->CopterCountersNow().external_poses == 5; }, 2000ms))
      << rig.runner->CopterCountersNow().external_poses;
  EXPECT_EQ(backend.mocap_poses(), 5u);
  EXPECT_EQ(backend.mocap_send_failures(), 0u);
  EXPECT_EQ(HealthCounter(backend.HealthDetail(), "mocap_poses"), 5u);
  const loop::StateSample measured = backend.Measure();
  EXPECT_EQ(measured.source, loop::StateSource::kOnboard);
  EXPECT_FALSE(NearFloat(measured.x.head<3>(), last_position)) << "onboard: the estimate, not the pose";

  rig.runner->Stop();  // the copter may be read now
  const auto& external = rig.copter.external_measurement();
  ASSERT_TRUE(external.has_value());
  EXPECT_TRUE(NearFloat(external->position_m, last_position));
  ASSERT_TRUE(external->quaternion_xyzw.has_value()) << "a pose, not a position";
  EXPECT_TRUE(NearFloat(*external->quaternion_xyzw, quaternion));
  EXPECT_EQ(rig.copter.counters().external_positions, 0u);
}

// state_source mocap: Measure's position is the latest pose's (source MOCAP), velocity and attitude stay the
// estimator's; no pose yet, or one older than link_lost_after, is trouble, and Measure falls back to the onboard
// estimate (for the landing).
TEST_F(CrazyflieBackendTest, MocapStateSourceMeasuresTheLatestPoseAndAStaleOneIsTrouble) {
  CopterRig rig(SimCopterConfig(scenario_, crtp_sim::ClockMode::kPerSetpoint));
  CrazyflieBackendConfig config = BackendConfig(scenario_, /*lockstep=*/true);
  config.state_source = loop::StateSource::kMocap;
  config.link_lost_after = 150ms;
  CrazyflieBackend backend(config, rig.TakeHost());

  const loop::StateSample before = backend.Measure();
  EXPECT_EQ(before.source, loop::StateSource::kOnboard) << "no pose yet";
  EXPECT_NE(backend.Trouble().find("no motion-capture pose yet"), std::string::npos) << backend.Trouble();

  const Eigen::Vector4d level(0.0, 0.0, 0.0, 1.0);
  const Eigen::Vector3d pose_position(0.31, -0.27, 0.42);
  backend.OnMocapPose(MocapPose(1, pose_position, level));
  const loop::StateSample measured = backend.Measure();
  EXPECT_EQ(measured.source, loop::StateSource::kMocap);
  EXPECT_EQ(measured.x.head<3>(), pose_position) << "the pose as received, not through float32";
  EXPECT_EQ(measured.x.tail<3>(), before.x.tail<3>()) << "velocity from the estimator (no new sample since)";
  EXPECT_EQ(measured.attitude_rad, before.attitude_rad);
  EXPECT_EQ(measured.position_std_m, Eigen::Vector3d::Constant(config.position_std_m));
  EXPECT_EQ(backend.Trouble(), "");

  // Flying on: each step the latest pose is the position.
  for (uint64_t seq = 2; seq <= 10; ++seq) {
    const Eigen::Vector3d p(0.3, -0.27, 0.4 + 0.01 * static_cast<double>(seq));
    backend.OnMocapPose(MocapPose(seq, p, level));
    backend.Apply(TestInput(scenario_.quadrotor, backend.Measure(), static_cast<int>(seq)));
    const loop::StateSample s = backend.Measure();
    ASSERT_EQ(s.source, loop::StateSource::kMocap) << "seq " << seq;
    ASSERT_EQ(s.x.head<3>(), p) << "seq " << seq;
    ASSERT_EQ(backend.Trouble(), "") << "seq " << seq;
  }

  // The bridge falls silent: after link_lost_after the pose is stale.
  std::this_thread::sleep_for(250ms);
  EXPECT_NE(backend.Trouble().find("no motion-capture pose for "), std::string::npos) << backend.Trouble();
  const loop::StateSample stale = backend.Measure();
  EXPECT_EQ(stale.source, loop::StateSource::kOnboard) << "the landing flies on the onboard estimate";
  EXPECT_NE(stale.x.head<3>(), Eigen::Vector3d(0.3, -0.27, 0.5));
  // A new pose clears it.
  backend.OnMocapPose(MocapPose(11, pose_position, level));
  EXPECT_EQ(backend.Trouble(), "");
  EXPECT_EQ(backend.Measure().source, loop::StateSource::kMocap);
  EXPECT_EQ(HealthCounter(backend.HealthDetail(), "mocap_poses"), 11u);
}

}  // namespace
}  // namespace skyshield::drone_gateway
