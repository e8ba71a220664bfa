// Deterministic randomness: one independent generator per stream, each seeded
// from (run seed, stream, index) through SplitMix64, so that drawing more from
// one stream (another message, another waypoint of one robot) never perturbs
// another (site arrivals, other robots' motion). The samplers below are written
// out rather than taken from <random>'s distributions, whose algorithms differ
// between standard libraries: a seed gives the same run everywhere.
#pragma once

#include <cstdint>
#include <random>

namespace coba::sim {

/// What a generator is used for (its value is part of the seed: never renumber).
enum class Stream : std::uint64_t {
  Arrivals = 1,   ///< how many sites arrive in a step (eq. 10)
  SiteShape = 2,  ///< a site's position, leaf locations and durations (index: site id)
  Motion = 3,     ///< a robot's start position and waypoints (index: robot)
  Messages = 4,   ///< whether a message gets through (index: sender)
};

/// SplitMix64's output function: a bijection on 64-bit words that mixes well.
[[nodiscard]] std::uint64_t splitmix64(std::uint64_t x);

/// The generator of (seed, stream, index).
[[nodiscard]] std::mt19937_64 make_stream(std::uint64_t seed, Stream stream, std::uint64_t index = 0);

/// Uniform in [0, 1) with 53 random bits.
[[nodiscard]] double uniform01(std::mt19937_64& rng);
/// Uniform in [lo, hi) (lo when lo == hi).
[[nodiscard]] double uniform(std::mt19937_64& rng, double lo, double hi);
/// True with probability p (p outside [0, 1] is clamped).
[[nodiscard]] bool bernoulli(std::mt19937_64& rng, double p);
/// A Poisson(mean) variate by inversion of the CDF, mean split into chunks of
/// at most 16 (sum of independent Poissons) so that e^-mean never underflows.
/// Requires mean >= 0 and finite.
[[nodiscard]] std::int64_t poisson(std::mt19937_64& rng, double mean);

}  // namespace coba::sim
