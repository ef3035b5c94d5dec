#pragma once

#include <string>
#include <vector>

namespace skyshield::plot {

/// Heckbert's "nice number" (P. S. Heckbert, "Nice numbers for graph labels", Graphics Gems, 1990):
/// a number m·10^e with m ∈ {1, 2, 5, 10} close to x. With round = true the nearest such number
/// (f < 1.5 → 1, f < 3 → 2, f < 7 → 5, else 10, where x = f·10^e, 1 ≤ f < 10); with round = false the
/// smallest such number ≥ x.
/// @throws std::invalid_argument if x is not finite and > 0.
double NiceNumber(double x, bool round);

/// Tick positions for an axis spanning [min, max]: every multiple k·d of a 1-2-5 step d that lies in
/// [min, max] (up to a relative 1e-9 of d), in increasing order.
///
/// Algorithm: Heckbert 1990 ("loose labeling"): d = NiceNumber(NiceNumber(max − min, false) /
/// (max_ticks − 1), true) is the first guess; the ticks are then kept inside the range (the "tight"
/// variant: the axis range is not widened to the ticks) and d is moved up the 1-2-5 ladder while more than
/// max_ticks ticks fall inside, then down while the finer step still gives at most max_ticks: the result is
/// the finest such step. Values are computed as (k·m) / 10^−e, so that 0.3 is the double nearest 0.3
/// (no 0.30000000000000004). Examples: [0, 1], 6 → 0, 0.2, …, 1; [0, 1], 5 → 0, 0.5, 1.
/// @return 1..max_ticks values; at least 2 whenever max_ticks ≥ 5 (a range holding fewer than 2 multiples of
///         the step d holds at most 5 of the next finer one, which is ≥ d / 2.5).
/// @throws std::invalid_argument if min or max is not finite, or max ≤ min, or max − min overflows.
/// @throws std::invalid_argument if max_ticks < 2.
std::vector<double> NiceTicks(double min, double max, int max_ticks);

/// Compact labels for ticks: every label with the same, smallest number of decimals (0..12) that shows
/// each value exactly up to 1e-9 of the tick spacing ("0", "0.25", "0.5" → "0.00", "0.25", "0.50";
/// "1000", "1500"). Negative numbers use the typographic minus U+2212. Magnitudes ≥ 1e7 or < 1e-4
/// (non-zero) use exponent form ("1e+08", "2.5e-05"). Negative zero prints as "0".
std::vector<std::string> FormatTickLabels(const std::vector<double>& ticks);

}  // namespace skyshield::plot
