// Random interval networks for tests and benchmarks.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "coba/temporal/network.hpp"
#include "coba/temporal/semantics.hpp"

namespace coba::temporal {

/// Nebel's A(n, d, l): n intervals, round(n*d/2) distinct constrained pairs
/// drawn uniformly, each label holding every basic relation with probability
/// l/13 (redrawn when empty or universal), so its average size is about l.
struct RandomNetworkParams {
  int n = 10;
  double degree = 9.5;
  double label_size = 6.5;
  std::uint64_t seed = 1;
};

[[nodiscard]] Network random_network(const RandomNetworkParams& params, std::string name);

/// A planted-solution network: intervals with random integer endpoints are
/// drawn first; each of round(n*d/2) pairs gets their true relation plus each
/// other basic relation with probability (l-1)/12. Always consistent; the
/// drawn endpoints are returned in `planted` when it is not null.
[[nodiscard]] Network planted_network(const RandomNetworkParams& params, std::string name,
                                      std::vector<Endpoints>* planted = nullptr);

}  // namespace coba::temporal
