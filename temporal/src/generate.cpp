#include "coba/temporal/generate.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_set>

#include "coba/temporal/random.hpp"

namespace coba::temporal {
namespace {

// round(n*d/2) distinct pairs i < j, in a random order.
std::vector<std::pair<int, int>> random_pairs(int n, double degree, Rng& rng) {
  const auto all = static_cast<std::uint64_t>(n) * static_cast<std::uint64_t>(n - 1) / 2;
  const auto wanted = std::min<std::uint64_t>(all, static_cast<std::uint64_t>(std::llround(n * degree / 2.0)));
  std::vector<std::pair<int, int>> pairs;
  pairs.reserve(wanted);
  std::unordered_set<std::uint64_t> chosen;
  if (wanted * 2 > all) {  // dense: shuffle all pairs
    for (int i = 0; i < n; ++i) {
      for (int j = i + 1; j < n; ++j) pairs.emplace_back(i, j);
    }
    for (std::size_t k = pairs.size(); k > 1; --k) std::swap(pairs[k - 1], pairs[rng.below(k)]);
    pairs.resize(wanted);
    return pairs;
  }
  while (pairs.size() < wanted) {
    int i = static_cast<int>(rng.below(static_cast<std::uint64_t>(n)));
    int j = static_cast<int>(rng.below(static_cast<std::uint64_t>(n)));
    if (i == j) continue;
    if (i > j) std::swap(i, j);
    const auto key = static_cast<std::uint64_t>(i) * static_cast<std::uint64_t>(n) + static_cast<std::uint64_t>(j);
    if (chosen.insert(key).second) pairs.emplace_back(i, j);
  }
  return pairs;
}

}  // namespace

Network random_network(const RandomNetworkParams& params, std::string name) {
  Rng rng(params.seed);
  Network net = make_interval_network(params.n, std::move(name));
  const double p = std::clamp(params.label_size / 13.0, 0.0, 1.0);
  for (const auto& [i, j] : random_pairs(params.n, params.degree, rng)) {
    Relation r{};
    do {
      r = {};
      for (int b = 0; b < allen::kCount; ++b) {
        if (rng.chance(p)) r |= Relation::basic(b);
      }
    } while (r.empty() || r == allen::kUniversal);
    assign(net, i, j, r);
  }
  return net;
}

Network planted_network(const RandomNetworkParams& params, std::string name, std::vector<Endpoints>* planted) {
  Rng rng(params.seed);
  // A horizon about as wide as there are intervals makes coincident endpoints
  // (m, s, f, =) occur as well as the generic relations.
  const auto horizon = static_cast<std::uint64_t>(std::max(4, params.n));
  std::vector<Endpoints> truth(static_cast<std::size_t>(params.n));
  for (Endpoints& e : truth) {
    std::int64_t a = 0, b = 0;
    do {
      a = static_cast<std::int64_t>(rng.below(horizon));
      b = static_cast<std::int64_t>(rng.below(horizon));
    } while (a == b);
    e = {std::min(a, b), std::max(a, b)};
  }
  Network net = make_interval_network(params.n, std::move(name));
  const double p = std::clamp((params.label_size - 1.0) / 12.0, 0.0, 1.0);
  for (const auto& [i, j] : random_pairs(params.n, params.degree, rng)) {
    Relation r = Relation::basic(basic_between(kIntervalInterval, truth[static_cast<std::size_t>(i)],
                                               truth[static_cast<std::size_t>(j)]));
    for (int b = 0; b < allen::kCount; ++b) {
      if (rng.chance(p)) r |= Relation::basic(b);
    }
    assign(net, i, j, r);
  }
  if (planted != nullptr) *planted = std::move(truth);
  return net;
}

}  // namespace coba::temporal
