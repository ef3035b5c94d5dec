#pragma once

#include "zonotope/zonotope.h"

namespace skyshield::zonotope {

/// Order reduction by Girard's method (Girard 2005, "Reachability of uncertain linear systems using zonotopes",
/// HSCC, Sec. 3.4; LazySets' GIR05): an over-approximation Z_red ⊇ Z with at most ⌊max_order · n⌋ generators.
///
/// Algorithm: if n_g ≤ max_order · n, Z is returned unchanged. Otherwise the generators are sorted by
/// ‖g‖_1 − ‖g‖_∞ (small = nearly axis-aligned, little lost by boxing), the m = ⌊n (max_order − 1)⌋ largest are
/// kept and the rest are replaced by their interval hull diag(Σ |g_j|) (n columns, zero columns dropped).
/// Z_red = <c, [G_kept, diag(Σ_{j boxed} |g_j|)]> ⊇ <c, G> because each boxed sum Σ ξ_j g_j lies in that box.
///
/// @param z the zonotope, n × n_g generators.
/// @param max_order the largest order n_g / n allowed in the result, ≥ 1 (+∞ allowed: no reduction).
/// @throws std::invalid_argument if max_order < 1 or is NaN.
Zonotope ReduceOrderGirard(const Zonotope& z, double max_order);

}  // namespace skyshield::zonotope
