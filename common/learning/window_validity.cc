#include "learning/window_validity.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "util/number_text.h"

namespace skyshield::learning {

WindowValidityTracker::WindowValidityTracker(int horizon) : horizon_(horizon) {
  if (horizon < 1) {
    throw std::invalid_argument("WindowValidityTracker: horizon must be >= 1, got " + std::to_string(horizon));
  }
  windows_.resize(static_cast<std::size_t>(horizon));
  closed_.reserve(static_cast<std::size_t>(horizon));
  abandoned_.reserve(static_cast<std::size_t>(horizon));
}

void WindowValidityTracker::Open(std::uint64_t tag, const State& lower, const State& upper) {
  if (!lower.allFinite() || !upper.allFinite() || (lower.array() > upper.array()).any()) {
    throw std::invalid_argument("WindowValidityTracker::Open: the box must be finite with lower <= upper");
  }
  if (open_count_ == windows_.size()) {
    throw std::invalid_argument("WindowValidityTracker::Open: " + std::to_string(horizon_) +
                                " windows are open already (at most one opens per step)");
  }
  OpenWindow& w = windows_[(first_ + open_count_) % windows_.size()];
  w.lower = lower;
  w.upper = upper;
  w.outcome = WindowOutcome{};
  w.outcome.tag = tag;
  w.seen = 0;
  ++open_count_;
}

const std::vector<WindowOutcome>& WindowValidityTracker::Observe(const State& w) {
  if (!w.allFinite()) throw std::invalid_argument("WindowValidityTracker::Observe: non-finite disturbance");
  closed_.clear();
  for (std::size_t j = 0; j < open_count_; ++j) {
    OpenWindow& open = windows_[(first_ + j) % windows_.size()];
    for (int i = 0; i < kStateSize; ++i) {
      // w_i ∈ [lower_i, upper_i], boundary included.
      if (!(w(i) >= open.lower(i) && w(i) <= open.upper(i))) {
        open.outcome.missed[i] = true;
        ++open.outcome.values_outside;
      }
    }
    ++open.seen;
  }
  // Windows close in the order they opened: the oldest has seen the most values.
  while (open_count_ > 0 && windows_[first_].seen >= horizon_) {
    closed_.push_back(windows_[first_].outcome);
    first_ = (first_ + 1) % windows_.size();
    --open_count_;
  }
  return closed_;
}

const std::vector<std::uint64_t>& WindowValidityTracker::Abandon() {
  abandoned_.clear();
  for (std::size_t j = 0; j < open_count_; ++j) abandoned_.push_back(windows_[(first_ + j) % windows_.size()].outcome.tag);
  open_count_ = 0;
  first_ = 0;
  return abandoned_;
}

std::vector<std::uint64_t> WindowValidityTracker::OpenTags() const {
  std::vector<std::uint64_t> tags;
  for (std::size_t j = 0; j < open_count_; ++j) tags.push_back(windows_[(first_ + j) % windows_.size()].outcome.tag);
  return tags;
}

double ValidityCounts::Validity() const {
  if (decided() == 0) return std::numeric_limits<double>::quiet_NaN();
  return static_cast<double>(valid) / static_cast<double>(decided());
}

double ValidityCounts::UndecidableShare() const {
  if (verdicts == 0) return std::numeric_limits<double>::quiet_NaN();
  return static_cast<double>(undecidable()) / static_cast<double>(verdicts);
}

double ValidityCounts::PerValueMissRate() const {
  if (values_checked == 0) return std::numeric_limits<double>::quiet_NaN();
  return static_cast<double>(values_outside) / static_cast<double>(values_checked);
}

void ValidityCounts::Add(const WindowOutcome& outcome, int horizon) {
  ++verdicts;
  if (outcome.valid()) {
    ++valid;
  } else {
    ++invalid;
    for (int i = 0; i < kStateSize; ++i) missed[i] += outcome.missed[i] ? 1 : 0;
  }
  values_checked += static_cast<std::int64_t>(kStateSize) * horizon;
  values_outside += outcome.values_outside;
}

void ValidityCounts::AddUndecidable(UndecidableReason reason) {
  ++verdicts;
  switch (reason) {
    case UndecidableReason::kEndOfFlight:
      ++undecidable_end;
      return;
    case UndecidableReason::kMissingState:
      ++undecidable_missing;
      return;
    case UndecidableReason::kGroundContact:
      ++undecidable_ground;
      return;
    case UndecidableReason::kUnknownBox:
      ++undecidable_unknown_box;
      return;
  }
}

void ValidityCounts::Merge(const ValidityCounts& o) {
  verdicts += o.verdicts;
  valid += o.valid;
  invalid += o.invalid;
  undecidable_end += o.undecidable_end;
  undecidable_missing += o.undecidable_missing;
  undecidable_ground += o.undecidable_ground;
  undecidable_unknown_box += o.undecidable_unknown_box;
  for (int i = 0; i < kStateSize; ++i) missed[i] += o.missed[i];
  values_checked += o.values_checked;
  values_outside += o.values_outside;
}

double ImpliedPerValueMissRate(double validity, int values_per_window) {
  if (values_per_window < 1) {
    throw std::invalid_argument("ImpliedPerValueMissRate: values_per_window must be >= 1, got " +
                                std::to_string(values_per_window));
  }
  if (std::isnan(validity)) return std::numeric_limits<double>::quiet_NaN();
  if (!(validity >= 0.0 && validity <= 1.0)) {
    throw std::invalid_argument("ImpliedPerValueMissRate: validity must be in [0, 1], got " +
                                util::ExactNumberText(validity));
  }
  // (1 − p)^m = V  ⇒  p = 1 − V^{1/m}.
  return 1.0 - std::pow(validity, 1.0 / values_per_window);
}

}  // namespace skyshield::learning
