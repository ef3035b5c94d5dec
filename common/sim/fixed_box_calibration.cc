#include "sim/fixed_box_calibration.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace skyshield::sim {
namespace {

void CheckArguments(const std::vector<std::vector<dynamics::State>>& segments, int horizon_steps) {
  if (horizon_steps < 1) {
    throw std::invalid_argument("fixed box: horizon_steps must be >= 1, got " + std::to_string(horizon_steps));
  }
  for (const auto& segment : segments) {
    for (const dynamics::State& w : segment) {
      if (!w.allFinite()) throw std::invalid_argument("fixed box: a calibration sample w_t is not finite");
    }
  }
}

/// Calls f(segment, first) for every window w_first … w_{first+N−1} of every segment.
template <typename F>
void ForEachWindow(const std::vector<std::vector<dynamics::State>>& segments, int horizon_steps, F f) {
  const std::size_t n = static_cast<std::size_t>(horizon_steps);
  for (const auto& segment : segments) {
    for (std::size_t first = 0; first + n <= segment.size(); ++first) f(segment, first);
  }
}

}  // namespace

WindowValidityOfBox MeasureWindowValidityOfBox(const std::vector<std::vector<dynamics::State>>& segments,
                                               int horizon_steps, const dynamics::State& lower,
                                               const dynamics::State& upper) {
  CheckArguments(segments, horizon_steps);
  WindowValidityOfBox result;
  std::int64_t inside = 0;
  const std::size_t n = static_cast<std::size_t>(horizon_steps);
  for (const auto& segment : segments) {
    if (segment.size() < n) continue;
    // in[t]: w_t lies in the box; a window is inside iff its N values all are (a running count of misses).
    std::vector<int> misses_before(segment.size() + 1, 0);
    for (std::size_t t = 0; t < segment.size(); ++t) {
      const bool in = (segment[t].array() >= lower.array()).all() && (segment[t].array() <= upper.array()).all();
      misses_before[t + 1] = misses_before[t] + (in ? 0 : 1);
    }
    for (std::size_t first = 0; first + n <= segment.size(); ++first) {
      ++result.windows;
      inside += misses_before[first + n] == misses_before[first] ? 1 : 0;
    }
  }
  if (result.windows > 0) result.validity = static_cast<double>(inside) / static_cast<double>(result.windows);
  return result;
}

FixedBoxCalibration FitFixedBoxToWindowValidity(const std::vector<std::vector<dynamics::State>>& segments,
                                                int horizon_steps, double target_validity) {
  CheckArguments(segments, horizon_steps);
  if (!(target_validity > 0.0 && target_validity <= 1.0)) {
    throw std::invalid_argument("fixed box: target_validity must be in (0, 1], got " + std::to_string(target_validity));
  }
  FixedBoxCalibration result;
  result.horizon_steps = horizon_steps;
  result.target_validity = target_validity;

  // q_i = max_t |w_t,i|.
  for (const auto& segment : segments) {
    for (const dynamics::State& w : segment) {
      result.scale = result.scale.cwiseMax(w.cwiseAbs());
      ++result.samples;
    }
  }
  // r_t = max_i |w_t,i| / q_i: the smallest s whose box holds w_t.
  const auto required_factor = [&](const dynamics::State& w) {
    double r = 0.0;
    for (int i = 0; i < 6; ++i) {
      if (result.scale(i) > 0.0) r = std::max(r, std::abs(w(i)) / result.scale(i));
    }
    return r;
  };
  // s_j = max over window j of r_t.
  std::vector<double> window_factors;
  ForEachWindow(segments, horizon_steps, [&](const std::vector<dynamics::State>& segment, std::size_t first) {
    double s_j = 0.0;
    for (std::size_t t = first; t < first + static_cast<std::size_t>(horizon_steps); ++t) {
      s_j = std::max(s_j, required_factor(segment[t]));
    }
    window_factors.push_back(s_j);
  });
  if (window_factors.empty()) {
    throw std::invalid_argument("fixed box: no segment of " + std::to_string(horizon_steps) +
                                " consecutive airborne steps to calibrate on");
  }
  result.windows = static_cast<std::int64_t>(window_factors.size());

  // The ⌈target · windows⌉-th smallest s_j (1-based): the least s with V(s) >= target.
  const auto needed = static_cast<std::size_t>(
      std::min<double>(static_cast<double>(window_factors.size()),
                       std::ceil(target_validity * static_cast<double>(window_factors.size()) - 1e-9)));
  const std::size_t rank = std::max<std::size_t>(needed, 1) - 1;
  std::nth_element(window_factors.begin(), window_factors.begin() + static_cast<std::ptrdiff_t>(rank),
                   window_factors.end());
  double s = window_factors[rank];

  // h = s q on the samples themselves: rounding in s · q may drop a boundary value, then s grows by one ulp.
  WindowValidityOfBox achieved;
  for (int guard = 0; guard < 64; ++guard) {
    const dynamics::State h = s * result.scale;
    achieved = MeasureWindowValidityOfBox(segments, horizon_steps, -h, h);
    if (achieved.validity >= target_validity || s >= 1.0) break;
    s = std::nextafter(s, std::numeric_limits<double>::infinity());
  }
  result.scale_factor = s;
  result.box.upper = s * result.scale;
  result.box.lower = -result.box.upper;
  result.window_validity = achieved.validity;

  std::int64_t outside_values = 0;
  for (const auto& segment : segments) {
    for (const dynamics::State& w : segment) {
      outside_values += ((w.cwiseAbs().array() > result.box.upper.array()).count());
    }
  }
  result.value_miss_rate = result.samples > 0 ? static_cast<double>(outside_values) / (6.0 * static_cast<double>(result.samples)) : 0.0;
  return result;
}

FixedBoxCalibration CalibrateFixedBox(const FlightSetup& setup, const std::vector<std::uint64_t>& seeds,
                                      int horizon_steps, double target_validity) {
  if (seeds.empty()) throw std::invalid_argument("CalibrateFixedBox: no seeds");
  FlightSetup calibration_setup = setup;
  calibration_setup.envelope.reset();
  std::vector<std::vector<dynamics::State>> segments;
  int failed_flights = 0;
  for (std::uint64_t seed : seeds) {
    segments.emplace_back();
    std::int64_t last_step = -2;
    const FlightSummary s = FlyWithLqr(calibration_setup, seed, [&](const FlightStepRecord& r) {
      if (r.ground_contact) return;
      if (r.step != last_step + 1 && !segments.back().empty()) segments.emplace_back();
      segments.back().push_back(r.measured_w);
      last_step = r.step;
    });
    if (!s.completed) ++failed_flights;
  }
  FixedBoxCalibration result = FitFixedBoxToWindowValidity(segments, horizon_steps, target_validity);
  result.seeds = seeds;
  result.failed_flights = failed_flights;
  return result;
}

}  // namespace skyshield::sim
