// A load generator for README "Security and faults": floods every topic the services read with well-formed
// samples for drone cf1 (for steps far behind or ahead, so that every service must decode, validate and refuse
// them) at a target total rate, and prints the rate it reached. Not a test: the flood's effect is read from the
// gateway's tick figures and the services' memory (tests/integration/flood_measure.sh).
//   flood_publisher --domain D [--rate-hz R] [--duration-s S] [--qos FILE]
#include <chrono>
#include <cstdio>
#include <iostream>
#include <thread>

#include <CLI/CLI.hpp>

#include "dds/codec.h"
#include "dds/msg/skyshieldPubSubTypes.h"
#include "dds/participant.h"
#include "dds/qos_profiles.h"
#include "dds/typed_endpoints.h"

namespace skyshield {
namespace {

int Main(int argc, char** argv) {
  CLI::App app{"Flood every topic of a Skyshield domain with samples the services must refuse"};
  int domain = 0;
  double rate_hz = 100000.0, duration_s = 10.0;
  std::string qos = dds::QosFilePath(dds::QosFile::kDefault);
  app.add_option("--domain", domain)->required()->check(CLI::Range(0, 232));
  app.add_option("--rate-hz", rate_hz, "target samples per second, all topics together")->check(CLI::Range(1.0, 1e7));
  app.add_option("--duration-s", duration_s)->check(CLI::Range(0.1, 3600.0));
  app.add_option("--qos", qos);
  bool forged = false;
  app.add_flag("--forged", forged, "a plausible forged state stream instead of far-off steps");
  CLI11_PARSE(app, argc, argv);

  dds::Participant participant(dds::Participant::Options{domain, qos, "flood", {}, {}});
  dds::TypedWriter<msg::StatePubSubType> state(participant, dds::kStateTopic);
  dds::TypedWriter<msg::GoalPubSubType> goal(participant, dds::kGoalTopic);
  dds::TypedWriter<msg::ActionProposalPubSubType> proposal(participant, dds::kProposalTopic);
  dds::TypedWriter<msg::DisturbanceBoundsPubSubType> bounds(participant, dds::kBoundsTopic);
  dds::TypedWriter<msg::CommandPubSubType> command(participant, dds::kCommandTopic);
  std::this_thread::sleep_for(std::chrono::seconds(1));  // discovery

  loop::StateSample s;
  s.drone_id = "cf1";
  s.x << 0.0, 0.0, 0.5, 0.0, 0.0, 0.0;
  loop::GoalSample g;
  g.drone_id = "cf1";
  g.goal = s.x;
  loop::ProposalSample p;
  p.drone_id = "cf1";
  p.u << 0.33, 0.0, 0.0;
  loop::BoundsSample b;
  b.drone_id = "cf1";
  loop::CommandSample c;
  c.drone_id = "cf1";
  c.u = p.u;
  c.source = loop::CommandSource::kPolicy;
  const msg::State m_state = dds::Encode(s);
  msg::Goal m_goal = dds::Encode(g);
  msg::ActionProposal m_proposal = dds::Encode(p);
  msg::DisturbanceBounds m_bounds = dds::Encode(b);
  msg::Command m_command = dds::Encode(c);
  msg::State m_state_far = m_state;

  const auto started = std::chrono::steady_clock::now();
  const auto end = started + std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(duration_s));
  const auto period = std::chrono::duration<double>(5.0 / rate_hz);  // five samples per round
  uint64_t written = 0;
  uint64_t round = 0;
  auto next = started;
  while (std::chrono::steady_clock::now() < end) {
    // Steps 10⁹ and more ahead, two apart: refused by every sequence gate (a jump, never a stream of +1), so the
    // flood measures the cost of refusing, not a takeover. (--forged: a plausible stream from step 0, two apart
    // with consistent times, which the gates take for the gateway's once it passes the real step.)
    const uint64_t seq = (forged ? 0ull : 1000000000ull) + 2 * round;
    m_state_far.seq(seq);
    m_state_far.sim_time_s(static_cast<double>(seq) * 0.02);
    m_goal.seq(seq);
    m_proposal.state_seq(seq);
    m_bounds.state_seq(seq);
    m_command.state_seq(seq);
    written += state.Write(m_state_far) + goal.Write(m_goal) + proposal.Write(m_proposal) + bounds.Write(m_bounds) +
               command.Write(m_command);
    ++round;
    next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(period);
    if (next > std::chrono::steady_clock::now()) std::this_thread::sleep_until(next);
  }
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  std::printf("flood: %llu samples written in %.1f s: %.0f samples/s (target %.0f)\n", static_cast<unsigned long long>(written),
              elapsed, static_cast<double>(written) / elapsed, rate_hz);
  return 0;
}

}  // namespace
}  // namespace skyshield

int main(int argc, char** argv) { return skyshield::Main(argc, argv); }
