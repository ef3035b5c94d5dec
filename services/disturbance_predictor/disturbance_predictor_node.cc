#include "disturbance_predictor_node.h"

#include <cmath>
#include <cstdio>

#include <spdlog/fmt/fmt.h>
#include <spdlog/spdlog.h>

#include "dds/codec.h"
#include "dds/qos_profiles.h"

namespace skyshield::disturbance_predictor {
namespace {

// "0.973" or "n/a" before the first measured step.
std::string Share(double share) {
  if (std::isnan(share)) return "n/a";
  char text[32];
  std::snprintf(text, sizeof text, "%.4f", share);
  return text;
}

}  // namespace

DisturbancePredictorNode::DisturbancePredictorNode(const dds::Participant::Options& participant,
                                                   DisturbancePredictorConfig config)
    : node_(participant, "disturbance_predictor", config.drone_id),
      core_(std::move(config)),
      bounds_writer_(node_.participant(), dds::kBoundsTopic),
      state_reader_(node_, dds::kStateTopic, [this](const loop::StateSample& s) { OnState(s); }) {
  node_.PublishHealthEvery(std::chrono::seconds(1), [this] { return HealthReport(); });
  node_.AnnounceReadinessWhenMatched({dds::Matched(bounds_writer_), dds::Matched(state_reader_)});
}

int DisturbancePredictorNode::Run() {
  const learning::DluConfig& config = core_.dlu().config();
  spdlog::info("disturbance predictor running on domain {}{}", node_.participant().domain_id(),
               config.restrictive ? " (restrictive: worst case only)"
                                  : std::string(" (bound rule ") + learning::BoundRuleName(config.bound_rule) + ")");
  node_.Run();
  const auto& c = core_.counters();
  std::string scales;
  for (int dim : config.learned_dimensions) {
    scales += fmt::format(" {}={:.3f}", learning::kStateNames[dim], core_.dlu().k_sigma(dim));
  }
  spdlog::info("disturbance predictor stopped: {} bounds ({} learned, {} worst case, {} warm-up), coverage {}, k{}, {} rejected samples",
               c.bounds, c.learned, c.worst_case, c.warmup, Share(core_.dlu().coverage().in_force.Share()), scales,
               core_.rejections().total());
  return 0;
}

void DisturbancePredictorNode::OnState(const loop::StateSample& state) {
  if (auto bounds = core_.OnState(state)) {
    bounds->stamp_ns = dds::NowNs();
    if (!bounds_writer_.Write(dds::Encode(*bounds))) spdlog::warn("bounds {} could not be written", bounds->state_seq);
  }
}

loop::HealthReport DisturbancePredictorNode::HealthReport() const {
  loop::HealthReport report;
  const auto& c = core_.counters();
  const auto& coverage = core_.dlu().coverage();
  const uint64_t malformed = state_reader_.malformed();
  // Degraded when a measured disturbance left the a-priori envelope (DESIGN §6: a finding) or a model failed.
  const bool envelope_held = coverage.worst_case.inside_all == coverage.worst_case.steps;
  report.status = envelope_held && core_.dlu().statistics().model_failures == 0 ? loop::HealthStatus::kOk
                                                                                 : loop::HealthStatus::kDegraded;
  report.processed = c.bounds;
  report.rejected_samples = core_.rejections().total() + malformed + state_reader_.refused();
  report.latency_us_p50 = core_.predict_time_us().Percentile(50);
  report.latency_us_p99 = core_.predict_time_us().Percentile(99);
  report.detail = "coverage=" + Share(coverage.in_force.Share()) + " coverage_learned=" + Share(coverage.learned.Share()) +
                  " coverage_worst_case=" + Share(coverage.worst_case.Share()) + " learned=" + std::to_string(c.learned) +
                  " worst_case=" + std::to_string(c.worst_case) + " warmup=" + std::to_string(c.warmup) + " fixed_box=" + std::to_string(c.fixed_box) +
                  " gaps=" + std::to_string(c.gaps) + " restarts=" + std::to_string(c.restarts) +
                  " model_failures=" + std::to_string(core_.dlu().statistics().model_failures) +
                  " foreign_states=" + std::to_string(state_reader_.refused()) + " malformed=" + std::to_string(malformed) +
                  (core_.rejections().total() ? " rejected: " + core_.rejections().Summary() : "");
  return report;
}

}  // namespace skyshield::disturbance_predictor
