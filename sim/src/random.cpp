#include "coba/sim/random.hpp"

#include <algorithm>
#include <cmath>

namespace coba::sim {

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30U)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27U)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31U);
}

std::mt19937_64 make_stream(std::uint64_t seed, Stream stream, std::uint64_t index) {
  const std::uint64_t s = splitmix64(splitmix64(splitmix64(seed) ^ static_cast<std::uint64_t>(stream)) ^ index);
  // Seed the whole state, not just one word, so nearby seeds share nothing visible.
  std::seed_seq seq{static_cast<std::uint32_t>(s), static_cast<std::uint32_t>(s >> 32U),
                    static_cast<std::uint32_t>(index), static_cast<std::uint32_t>(stream)};
  return std::mt19937_64(seq);
}

double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11U) * 0x1.0p-53; }

double uniform(std::mt19937_64& rng, double lo, double hi) { return lo + (hi - lo) * uniform01(rng); }

bool bernoulli(std::mt19937_64& rng, double p) { return uniform01(rng) < std::clamp(p, 0.0, 1.0); }

std::int64_t poisson(std::mt19937_64& rng, double mean) {
  constexpr double kChunk = 16.0;
  std::int64_t total = 0;
  while (mean > 0.0) {
    const double m = std::min(mean, kChunk);
    mean -= m;
    // Inversion: the smallest k with CDF(k) > u.
    const double u = uniform01(rng);
    double p = std::exp(-m);
    double cdf = p;
    std::int64_t k = 0;
    while (u >= cdf && k < 1000) {
      ++k;
      p *= m / static_cast<double>(k);
      cdf += p;
      if (p == 0.0) break;  // the rounding tail: u lies beyond every representable term
    }
    total += k;
  }
  return total;
}

}  // namespace coba::sim
