#pragma once

#include <optional>

#include "zonotope/box.h"
#include "zonotope/zonotope.h"

namespace skyshield::zonotope {

/// The Minkowski (Pontryagin) difference B ⊖ Z = {x : x ⊕ Z ⊆ B} of a box and a zonotope, exactly.
///
/// With r = Σ_i |g_i| the interval-hull radius of Z = <c, G>: x + c + G ξ ∈ B for every ‖ξ‖_∞ ≤ 1 iff
/// lower + r ≤ x + c and x + c ≤ upper − r, so B ⊖ Z = [lower − c + r, upper − c − r] (the box shrunk by r and
/// shifted by −c), empty iff 2 r_i > upper_i − lower_i for some i. Used for T ⊖ D_k of the recoverable sets
/// (DESIGN.md, backward set; the sound version of the paper's eq. 2).
///
/// @return the box, or std::nullopt if it is empty.
/// @throws std::invalid_argument if the dimensions differ.
std::optional<Box> BoxMinusZonotope(const Box& box, const Zonotope& z);

}  // namespace skyshield::zonotope
