// Random networks for the temporal tests (beside Nebel's A(n, d, l) and the
// planted family of generate.hpp): mixed sorts, and labels outside ORD-Horn.
#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "coba/temporal/algebra.hpp"
#include "coba/temporal/io.hpp"
#include "coba/temporal/network.hpp"
#include "coba/temporal/random.hpp"

namespace coba::temporal::testing {

// Writes a failing network to the build folder; returns the one-line rerun
// command for the failure message.
inline std::string rerun_hint(const Network& net, const std::string& tag) {
  const auto path = std::filesystem::path(COBA_BINARY_DIR) / ("failing-network-" + tag + ".gqr");
  std::ofstream out(path);
  write_gqr(out, net);
  return tag + "; network written to " + path.string() + "; rerun: coba temporal solve --restart-unit 1 " +
         path.string();
}

// A random network of intervals and points: `points` of the n variables
// (chosen at random) are time points; each pair is constrained with
// probability `density`, every basic kept with probability `keep`.
inline Network random_mixed(int n, double density, double keep, bool with_points, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<Sort> sorts(static_cast<std::size_t>(n), Sort::Interval);
  if (with_points) {
    for (auto& s : sorts) s = rng.chance(0.3) ? Sort::Point : Sort::Interval;
  }
  Network net = make_network(sorts, "mixed-" + std::to_string(seed));
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      if (!rng.chance(density)) continue;
      Relation r{};
      for (int b = 0; b < basic_count(net.pair(i, j)); ++b) {
        if (rng.chance(keep)) r |= Relation::basic(b);
      }
      if (r.empty()) r = Relation::basic(static_cast<int>(rng.below(static_cast<std::uint64_t>(basic_count(net.pair(i, j))))));
      assign(net, i, j, r);
    }
  }
  return net;
}

// A complete network of intervals whose every label is outside ORD-Horn:
// the family on which path consistency alone is fooled now and then.
inline Network random_hard(int n, double keep, std::uint64_t seed) {
  Rng rng(seed);
  Network net = make_interval_network(n, "hard-" + std::to_string(seed));
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      Relation r{};
      do {
        r = {};
        for (int b = 0; b < allen::kCount; ++b) {
          if (rng.chance(keep)) r |= Relation::basic(b);
        }
      } while (r.empty() || algebra().is_ord_horn(r, kIntervalInterval));
      assign(net, i, j, r);
    }
  }
  return net;
}

}  // namespace coba::temporal::testing
