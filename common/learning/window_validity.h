#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "learning/learning_types.h"

// Whether the proof of a verdict held (DESIGN §3 "Whether the proof held"): the shield's proof of a safe
// verdict at step t (paper eqs. (12)–(14)) assumes every one of the next N per-step disturbances
// w_t … w_{t+N−1} lies in the box W_t that verdict used. This file checks exactly that, online, window by
// window; metrics/verdict_validity.h applies it to the safe verdicts of a flight, and the DLU's calibrated
// bound rule (validity_conformal_calibrator.h) to its own published boxes.

namespace skyshield::learning {

/// How one N-step window ended: box W_t = [lower, upper] ⊂ R⁶ against w_t … w_{t+N−1}.
struct WindowOutcome {
  /// The caller's label of the window (e.g. the step t of the verdict).
  std::uint64_t tag = 0;
  /// missed[i]: some w_{t+j,i}, j < N, lay outside [lower_i, upper_i] (closed interval: a value on the
  /// boundary is inside, as in CoverageCounts).
  std::array<bool, kStateSize> missed{};
  /// Values outside their interval, of the 6 N checked.
  int values_outside = 0;

  /// No value outside: the proof's assumption held over the whole window.
  bool valid() const { return values_outside == 0; }
};

/// Online check of N-step windows. Use, once per step t:
///
///     tracker.Open(t, W_t.lower, W_t.upper);      // optional: a window starting at step t
///     for (const WindowOutcome& o : tracker.Observe(w_t)) ...   // windows that have now seen N values
///     // or, when w_t is not available (a missing state, ground contact):
///     tracker.Abandon();                          // every open window is undecidable
///
/// A window opened at step t closes in the Observe call of step t + N − 1. At most one window opens per
/// step, so at most N are open at once: the tracker's storage is fixed at construction (no allocation per
/// step).
class WindowValidityTracker {
 public:
  /// @param horizon N >= 1 (the shield's horizon, paper §IV-D).
  /// @throws std::invalid_argument if horizon < 1.
  explicit WindowValidityTracker(int horizon);

  /// Opens a window at the current step: it is checked against the next N values passed to Observe.
  /// @throws std::invalid_argument if lower or upper has a non-finite entry or lower_i > upper_i, or if N
  ///         windows are open already (more than one Open per Observe).
  void Open(std::uint64_t tag, const State& lower, const State& upper);

  /// The disturbance w of the current step, checked against every open window. Returns the windows that
  /// have now seen N values, oldest first (valid until the next call).
  /// @throws std::invalid_argument if w has a non-finite entry (nothing is changed).
  const std::vector<WindowOutcome>& Observe(const State& w);

  /// The current step has no usable w: every open window is closed as undecidable. Returns their tags,
  /// oldest first (valid until the next call).
  const std::vector<std::uint64_t>& Abandon();

  /// The open windows' tags, oldest first: at the end of a flight, the undecidable ones.
  std::vector<std::uint64_t> OpenTags() const;

  int horizon() const { return horizon_; }
  int open_windows() const { return static_cast<int>(open_count_); }

 private:
  struct OpenWindow {
    State lower = State::Zero();
    State upper = State::Zero();
    WindowOutcome outcome;
    int seen = 0;  // values checked so far
  };

  int horizon_;
  std::vector<OpenWindow> windows_;  // ring of capacity N, oldest at first_
  std::size_t first_ = 0;
  std::size_t open_count_ = 0;
  std::vector<WindowOutcome> closed_;
  std::vector<std::uint64_t> abandoned_;
};

/// Why a window could not be decided.
enum class UndecidableReason { kEndOfFlight, kMissingState, kGroundContact, kUnknownBox };

/// Verdict validity counts (DESIGN §3): safe verdicts, and how their windows ended. A window is decided when
/// all its N values were observed; it is undecidable when the flight ended inside it, a state was missing,
/// the drone touched the ground inside it, or the box the verdict used is not known.
struct ValidityCounts {
  std::int64_t verdicts = 0;       ///< safe verdicts counted (valid + invalid + undecidable)
  std::int64_t valid = 0;          ///< all N w inside the box
  std::int64_t invalid = 0;        ///< some w outside the box
  std::int64_t undecidable_end = 0;          ///< the flight ended inside the window
  std::int64_t undecidable_missing = 0;      ///< a state (so a w) inside the window is missing
  std::int64_t undecidable_ground = 0;       ///< the drone was on or near the floor inside the window
  std::int64_t undecidable_unknown_box = 0;  ///< the recording does not show which box the verdict used
  /// Invalid windows in which component i missed (a window can miss in several).
  std::array<std::int64_t, kStateSize> missed{};
  std::int64_t values_checked = 0;  ///< 6 N per decided window
  std::int64_t values_outside = 0;

  std::int64_t decided() const { return valid + invalid; }
  std::int64_t undecidable() const {
    return undecidable_end + undecidable_missing + undecidable_ground + undecidable_unknown_box;
  }
  /// Verdict validity: valid / decided; NaN if no window was decided.
  double Validity() const;
  /// undecidable / verdicts; NaN without verdicts.
  double UndecidableShare() const;
  /// values_outside / values_checked over the decided windows; NaN if none.
  double PerValueMissRate() const;
  /// Counts a decided window of N = horizon steps.
  void Add(const WindowOutcome& outcome, int horizon);
  /// Counts a verdict whose window could not be decided.
  void AddUndecidable(UndecidableReason reason);
  void Merge(const ValidityCounts& other);
};

/// The per-value miss rate p that would give verdict validity V if each of the m values of a window missed
/// independently with probability p: (1 − p)^m = V, p = 1 − V^{1/m}. For m = 6N = 60 and V = 0.99,
/// p = 1.7e-4; by the union bound any p <= (1 − V)/m gives validity >= V whatever the dependence.
/// NaN if V is NaN.
/// @throws std::invalid_argument if V is outside [0, 1] or m < 1.
double ImpliedPerValueMissRate(double validity, int values_per_window);

}  // namespace skyshield::learning
