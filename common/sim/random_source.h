#pragma once

#include <cstdint>
#include <random>

// Seeded, platform-independent random numbers for the simulation (DESIGN §6: "seeded").

namespace skyshield::sim {

/// SplitMix64 (Steele, Lea & Flood 2014, "Fast splittable pseudorandom number generators", OOPSLA):
/// the i-th output of the generator started at `seed`. Used to derive independent stream seeds from
/// one scenario seed (stream 0: turbulence, stream 1: motion-capture noise), so that changing one
/// source of randomness does not shift the other.
std::uint64_t SplitMix64(std::uint64_t seed, std::uint64_t index);

/// Standard normal draws from std::mt19937_64 by the Marsaglia polar method (Marsaglia & Bray
/// 1964). Unlike std::normal_distribution, whose algorithm the C++ standard leaves to the library,
/// the sequence is the same on every platform for a given seed (mt19937_64's output is specified).
class GaussianSource {
 public:
  explicit GaussianSource(std::uint64_t seed) : engine_(seed) {}

  /// One N(0, 1) draw.
  double Next();

 private:
  // Uniform in (−1, 1) from the top 53 bits.
  double UniformSigned();

  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace skyshield::sim
