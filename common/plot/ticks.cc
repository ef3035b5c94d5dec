#include "plot/ticks.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace skyshield::plot {
namespace {

/// A 1-2-5 step m·10^e, m ∈ {1, 2, 5}.
struct NiceStep {
  int mantissa = 1;
  int exponent = 0;

  double value() const { return exponent >= 0 ? mantissa * std::pow(10.0, exponent) : mantissa / Pow10(-exponent); }
  /// k·d as the double nearest the decimal k·m·10^e.
  double Multiple(long long k) const {
    const double km = static_cast<double>(k) * mantissa;
    return exponent >= 0 ? km * std::pow(10.0, exponent) : km / Pow10(-exponent);
  }
  NiceStep Coarser() const {
    if (mantissa == 1) return {2, exponent};
    if (mantissa == 2) return {5, exponent};
    return {1, exponent + 1};
  }
  NiceStep Finer() const {
    if (mantissa == 5) return {2, exponent};
    if (mantissa == 2) return {1, exponent};
    return {5, exponent - 1};
  }
  static double Pow10(int n) { return std::pow(10.0, n); }  // exact for n ≤ 22
};

NiceStep ToStep(double nice) {
  int e = static_cast<int>(std::floor(std::log10(nice)));
  double f = nice / std::pow(10.0, e);
  // Guard log10 rounding (e.g. 1000 → 2.9999…).
  if (f >= 9.5) {
    ++e;
    f /= 10.0;
  } else if (f < 0.95) {
    --e;
    f *= 10.0;
  }
  const int m = f < 1.5 ? 1 : (f < 3.5 ? 2 : (f < 7.5 ? 5 : 10));
  if (m == 10) return {1, e + 1};
  return {m, e};
}

struct TickSpan {
  long long first = 0;
  long long last = -1;
  long long count() const { return last - first + 1; }
};

TickSpan Span(double min, double max, const NiceStep& step) {
  const double d = step.value();
  constexpr double kTol = 1e-9;
  TickSpan s;
  s.first = static_cast<long long>(std::ceil(min / d - kTol));
  s.last = static_cast<long long>(std::floor(max / d + kTol));
  return s;
}

std::string FormatFixed(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

std::string WithTypographicMinus(std::string s) {
  if (!s.empty() && s[0] == '-') s.replace(0, 1, "\u2212");
  return s;
}

}  // namespace

double NiceNumber(double x, bool round) {
  if (!(std::isfinite(x) && x > 0)) {
    throw std::invalid_argument("NiceNumber: x must be finite and > 0, got " + std::to_string(x));
  }
  // Heckbert 1990: x = f·10^e with 1 ≤ f < 10.
  const double e = std::floor(std::log10(x));
  const double f = x / std::pow(10.0, e);
  double nf;
  if (round) {
    nf = f < 1.5 ? 1 : (f < 3 ? 2 : (f < 7 ? 5 : 10));
  } else {
    nf = f <= 1 ? 1 : (f <= 2 ? 2 : (f <= 5 ? 5 : 10));
  }
  return nf * std::pow(10.0, e);
}

std::vector<double> NiceTicks(double min, double max, int max_ticks) {
  if (!(std::isfinite(min) && std::isfinite(max))) {
    throw std::invalid_argument("NiceTicks: range must be finite, got [" + std::to_string(min) + ", " +
                                std::to_string(max) + "]");
  }
  if (!(max > min) || !std::isfinite(max - min)) {
    throw std::invalid_argument("NiceTicks: need max > min with a finite span, got [" + std::to_string(min) + ", " +
                                std::to_string(max) + "]");
  }
  if (max_ticks < 2) {
    throw std::invalid_argument("NiceTicks: max_ticks must be >= 2, got " + std::to_string(max_ticks));
  }
  // Heckbert 1990, loose labeling: range = nicenum(max − min, false); d = nicenum(range / (n − 1), true).
  const double range = NiceNumber(max - min, false);
  NiceStep step = ToStep(NiceNumber(range / (max_ticks - 1), true));
  // Then the finest 1-2-5 step near it with at most max_ticks ticks inside [min, max].
  while (Span(min, max, step).count() > max_ticks) step = step.Coarser();
  while (Span(min, max, step.Finer()).count() <= max_ticks) step = step.Finer();
  const TickSpan span = Span(min, max, step);
  std::vector<double> ticks;
  ticks.reserve(static_cast<std::size_t>(std::max<long long>(span.count(), 0)));
  for (long long k = span.first; k <= span.last; ++k) {
    const double v = step.Multiple(k);
    ticks.push_back(v == 0.0 ? 0.0 : v);  // no negative zero
  }
  return ticks;
}

std::vector<std::string> FormatTickLabels(const std::vector<double>& ticks) {
  std::vector<std::string> labels;
  labels.reserve(ticks.size());
  if (ticks.empty()) return labels;
  double spacing = 0.0;
  double largest = 0.0;
  for (std::size_t i = 0; i < ticks.size(); ++i) {
    largest = std::max(largest, std::fabs(ticks[i]));
    if (i > 0) {
      const double gap = std::fabs(ticks[i] - ticks[i - 1]);
      spacing = spacing == 0.0 ? gap : std::min(spacing, gap);
    }
  }
  if (spacing == 0.0) spacing = largest == 0.0 ? 1.0 : largest;
  const double tol = 1e-9 * spacing;
  bool exponent_form = largest >= 1e7;
  for (double v : ticks) {
    if (v != 0.0 && std::fabs(v) < 1e-4 && spacing < 1e-4) exponent_form = true;
  }
  if (exponent_form) {
    for (double v : ticks) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "%.4g", v == 0.0 ? 0.0 : v);
      labels.push_back(WithTypographicMinus(buf));
    }
    return labels;
  }
  int decimals = 0;
  for (double v : ticks) {
    int d = 0;
    while (d < 12 && std::fabs(std::stod(FormatFixed(v, d)) - v) > tol) ++d;
    decimals = std::max(decimals, d);
  }
  for (double v : ticks) {
    std::string s = FormatFixed(v, decimals);
    // "-0", "-0.00": print as zero.
    if (s[0] == '-' && std::stod(s) == 0.0) s.erase(0, 1);
    labels.push_back(WithTypographicMinus(s));
  }
  return labels;
}

}  // namespace skyshield::plot
