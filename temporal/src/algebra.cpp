#include "coba/temporal/algebra.hpp"

#include <algorithm>
#include <stdexcept>

#include "coba/temporal/semantics.hpp"

namespace coba::temporal {
namespace {

constexpr std::array<Sort, 2> kSorts{Sort::Interval, Sort::Point};
constexpr int kValues = 6;  // six endpoints take at most six distinct values

// Every assignment of endpoints in [0, kValues) that fits `sort`.
std::vector<Endpoints> all_endpoints(Sort sort) {
  std::vector<Endpoints> out;
  for (int lo = 0; lo < kValues; ++lo) {
    for (int hi = lo; hi < kValues; ++hi) {
      if ((sort == Sort::Point) == (lo == hi)) out.push_back({lo, hi});
    }
  }
  return out;
}

SortTriple triple_of(int index) {
  return {kSorts[static_cast<std::size_t>(index >> 2)],
          kSorts[static_cast<std::size_t>((index >> 1) & 1)],
          kSorts[static_cast<std::size_t>(index & 1)]};
}

SortPair pair_of(int index) {
  return {kSorts[static_cast<std::size_t>(index >> 1)], kSorts[static_cast<std::size_t>(index & 1)]};
}

// One endpoint configuration realising each basic relation of `pair`, as the
// values of (x-, x+, y-, y+).
std::vector<std::array<std::int64_t, 4>> representatives(SortPair pair) {
  std::vector<std::array<std::int64_t, 4>> reps(static_cast<std::size_t>(basic_count(pair)));
  std::vector<bool> seen(reps.size(), false);
  for (const Endpoints x : all_endpoints(pair.x)) {
    for (const Endpoints y : all_endpoints(pair.y)) {
      const int b = basic_between(pair, x, y);
      if (b < 0 || seen[static_cast<std::size_t>(b)]) continue;
      seen[static_cast<std::size_t>(b)] = true;
      reps[static_cast<std::size_t>(b)] = {x.lo, x.hi, y.lo, y.hi};
    }
  }
  if (!std::all_of(seen.begin(), seen.end(), [](bool s) { return s; })) {
    throw std::logic_error("algebra: a basic relation has no realisation");
  }
  return reps;
}

}  // namespace

Algebra::Algebra() {
  derive_compositions();
  derive_converses();
}

void Algebra::derive_compositions() {
  for (int t = 0; t < 8; ++t) {
    const SortTriple s = triple_of(t);
    const SortPair xz{s.x, s.z}, zy{s.z, s.y}, xy{s.x, s.y};
    auto& table = basic_composition_[static_cast<std::size_t>(t)];
    table.assign(13 * 13, Relation{});
    const auto xs = all_endpoints(s.x), zs = all_endpoints(s.z), ys = all_endpoints(s.y);
    for (const Endpoints x : xs) {
      for (const Endpoints z : zs) {
        const int a = basic_between(xz, x, z);
        for (const Endpoints y : ys) {
          const int b = basic_between(zy, z, y);
          table[static_cast<std::size_t>(a * 13 + b)] |= Relation::basic(basic_between(xy, x, y));
        }
      }
    }

    // Split tables: operand bits [0, 7) and [7, n) looked up separately.
    SplitTable& st = split_[static_cast<std::size_t>(t)];
    const int na = basic_count(xz), nb = basic_count(zy);
    st.a_lo_bits = std::min(na, 7);
    st.a_hi_bits = na - st.a_lo_bits;
    st.b_lo_bits = std::min(nb, 7);
    st.b_hi_bits = nb - st.b_lo_bits;
    // Each entry from a smaller one: out[a][b] = out[a minus its lowest bit][b] | row[lowest][b],
    // where row[i][b] = ∪ basic(i, j) over j in b, itself built the same way.
    auto fill = [&](std::vector<std::uint16_t>& out, int a_bits, int a_base, int b_bits, int b_base) {
      const unsigned b_size = 1U << b_bits;
      std::vector<std::uint16_t> row(static_cast<std::size_t>(std::max(a_bits, 1)) * b_size, 0);
      for (int i = 0; i < a_bits; ++i) {
        for (unsigned bm = 1; bm < b_size; ++bm) {
          const int j = std::countr_zero(bm);
          row[static_cast<std::size_t>(i) * b_size + bm] = static_cast<std::uint16_t>(
              row[static_cast<std::size_t>(i) * b_size + (bm & (bm - 1U))] |
              table[static_cast<std::size_t>((a_base + i) * 13 + b_base + j)].bits);
        }
      }
      out.assign(static_cast<std::size_t>(1U << (a_bits + b_bits)), 0);
      for (unsigned am = 1; am < (1U << a_bits); ++am) {
        const int i = std::countr_zero(am);
        for (unsigned bm = 0; bm < b_size; ++bm) {
          out[(am << b_bits) | bm] = static_cast<std::uint16_t>(out[((am & (am - 1U)) << b_bits) | bm] |
                                                               row[static_cast<std::size_t>(i) * b_size + bm]);
        }
      }
    };
    fill(st.ll, st.a_lo_bits, 0, st.b_lo_bits, 0);
    fill(st.lh, st.a_lo_bits, 0, st.b_hi_bits, 7);
    fill(st.hl, st.a_hi_bits, 7, st.b_lo_bits, 0);
    fill(st.hh, st.a_hi_bits, 7, st.b_hi_bits, 7);
  }

  const SplitTable& ii = split_[0];
  std::copy(ii.ll.begin(), ii.ll.end(), allen_ll_.begin());
  std::copy(ii.lh.begin(), ii.lh.end(), allen_lh_.begin());
  std::copy(ii.hl.begin(), ii.hl.end(), allen_hl_.begin());
  std::copy(ii.hh.begin(), ii.hh.end(), allen_hh_.begin());

  universal_absorbs_ = true;
  for (int t = 0; t < 8; ++t) {
    const SortTriple s = triple_of(t);
    const SortPair xz{s.x, s.z}, zy{s.z, s.y}, xy{s.x, s.y};
    for (int b = 0; b < basic_count(zy); ++b) {
      if (compose(Relation::universal(xz), Relation::basic(b), s) != Relation::universal(xy)) {
        universal_absorbs_ = false;
      }
    }
    for (int a = 0; a < basic_count(xz); ++a) {
      if (compose(Relation::basic(a), Relation::universal(zy), s) != Relation::universal(xy)) {
        universal_absorbs_ = false;
      }
    }
  }
}

void Algebra::derive_converses() {
  for (int p = 0; p < 4; ++p) {
    const SortPair pair = pair_of(p);
    const int n = basic_count(pair);
    std::array<int, 13> basic_converse{};
    const auto reps = representatives(pair);
    for (int b = 0; b < n; ++b) {
      const auto& v = reps[static_cast<std::size_t>(b)];
      basic_converse[static_cast<std::size_t>(b)] =
          basic_between(pair.flipped(), {v[2], v[3]}, {v[0], v[1]});
    }
    auto& table = converse_[static_cast<std::size_t>(p)];
    table.assign(static_cast<std::size_t>(1U << n), Relation{});
    for (unsigned bits = 0; bits < (1U << n); ++bits) {
      Relation r{};
      for (int b = 0; b < n; ++b) {
        if (((bits >> b) & 1U) != 0) r |= Relation::basic(basic_converse[static_cast<std::size_t>(b)]);
      }
      table[bits] = r;
    }
  }
}

void Algebra::derive_subclasses() const {
  for (int p = 0; p < 4; ++p) {
    const SortPair pair = pair_of(p);
    const int n = basic_count(pair);
    const unsigned all = (1U << n) - 1U;
    const auto reps = representatives(pair);
    for (int b = 0; b < n; ++b) {
      const auto& v = reps[static_cast<std::size_t>(b)];
      const int distinct_x = (v[0] == v[1]) ? 1 : 2;
      std::array<std::int64_t, 4> sorted = v;
      std::sort(sorted.begin(), sorted.end());
      const int distinct_all =
          static_cast<int>(std::unique(sorted.begin(), sorted.end()) - sorted.begin());
      dimension_[static_cast<std::size_t>(p)][static_cast<std::size_t>(b)] = distinct_all - distinct_x;
    }

    // ORD-Horn clauses over the endpoints e0..e3 = x-, x+, y-, y+: any set of
    // negative literals e_i != e_j plus at most one positive literal e_i <= e_j
    // or e_i = e_j. Each clause is satisfied by a set of basic relations; the
    // ORD-Horn relations are the intersections of such sets.
    constexpr std::array<std::array<int, 2>, 6> kPairs{{{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}}};
    auto satisfied_by = [&](auto&& holds) {
      unsigned mask = 0;
      for (int b = 0; b < n; ++b) {
        if (holds(reps[static_cast<std::size_t>(b)])) mask |= 1U << b;
      }
      return mask;
    };
    std::vector<unsigned> clause_sets;
    for (unsigned neg = 0; neg < 64; ++neg) {
      auto neg_true = [&](const std::array<std::int64_t, 4>& v) {
        for (int q = 0; q < 6; ++q) {
          if (((neg >> q) & 1U) != 0 &&
              v[static_cast<std::size_t>(kPairs[static_cast<std::size_t>(q)][0])] !=
                  v[static_cast<std::size_t>(kPairs[static_cast<std::size_t>(q)][1])]) {
            return true;
          }
        }
        return false;
      };
      clause_sets.push_back(satisfied_by(neg_true));
      for (int i = 0; i < 4; ++i) {
        for (int j = 0; j < 4; ++j) {
          if (i == j) continue;
          clause_sets.push_back(satisfied_by([&](const std::array<std::int64_t, 4>& v) {
            return neg_true(v) || v[static_cast<std::size_t>(i)] <= v[static_cast<std::size_t>(j)];
          }));
          if (i < j) {
            clause_sets.push_back(satisfied_by([&](const std::array<std::int64_t, 4>& v) {
              return neg_true(v) || v[static_cast<std::size_t>(i)] == v[static_cast<std::size_t>(j)];
            }));
          }
        }
      }
    }
    std::sort(clause_sets.begin(), clause_sets.end());
    clause_sets.erase(std::unique(clause_sets.begin(), clause_sets.end()), clause_sets.end());

    auto& horn = ord_horn_[static_cast<std::size_t>(p)];
    horn.assign(static_cast<std::size_t>(all + 1U), 0);
    std::vector<unsigned> members{all};
    horn[all] = 1;
    for (const unsigned clause : clause_sets) {
      const std::size_t existing = members.size();
      for (std::size_t m = 0; m < existing; ++m) {
        const unsigned r = members[m] & clause;
        if (horn[r] == 0) {
          horn[r] = 1;
          members.push_back(r);
        }
      }
    }

    // Weights: compositions with every basic relation of every third sort.
    std::array<int, 13> basic_weight{};
    for (int b = 0; b < n; ++b) {
      for (const Sort third : kSorts) {
        const SortTriple t{pair.x, pair.y, third};
        for (int c = 0; c < basic_count({pair.y, third}); ++c) {
          basic_weight[static_cast<std::size_t>(b)] += compose_basic(b, c, t).size();
        }
      }
    }
    auto& weight = weight_[static_cast<std::size_t>(p)];
    weight.assign(static_cast<std::size_t>(all + 1U), 0);
    for (unsigned r = 1; r <= all; ++r) {
      const int low = std::countr_zero(r);
      weight[r] = weight[r & (r - 1U)] + basic_weight[static_cast<std::size_t>(low)];
    }

    // Projections: the union of the basic relations' (each relation from the
    // one without its lowest basic, as the weights).
    std::array<std::uint16_t, 13> basic_projection{};
    for (int b = 0; b < n; ++b) {
      const auto& v = reps[static_cast<std::size_t>(b)];
      const std::array<std::array<int, 2>, 4> cross{{{0, 2}, {0, 3}, {1, 2}, {1, 3}}};
      unsigned bits = 0;
      for (unsigned q = 0; q < 4; ++q) {
        const auto a = v[static_cast<std::size_t>(cross[q][0])], c = v[static_cast<std::size_t>(cross[q][1])];
        bits |= 1U << (3U * q + static_cast<unsigned>((a > c) - (a < c) + 1));
      }
      basic_projection[static_cast<std::size_t>(b)] = static_cast<std::uint16_t>(bits);
    }
    auto& projection = projection_[static_cast<std::size_t>(p)];
    projection.assign(static_cast<std::size_t>(all + 1U), 0);
    for (unsigned r = 1; r <= all; ++r) {
      projection[r] = static_cast<std::uint16_t>(projection[r & (r - 1U)] |
                                                 basic_projection[static_cast<std::size_t>(std::countr_zero(r))]);
    }

  }
}

bool Algebra::is_pointisable(Relation rel, SortPair pair) const {
  // Equal to the conjunction of its projections onto the comparisons of each
  // endpoint pair: the basic relations whose every comparison occurs in rel.
  constexpr std::array<std::array<int, 2>, 6> kPairs{{{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}}};
  const int n = basic_count(pair);
  const auto reps = representatives(pair);
  const unsigned r = rel.bits;
  unsigned hull = (1U << n) - 1U;
  for (const auto& [i, j] : kPairs) {
    auto sign = [&, i = i, j = j](int b) {  // clang < 16 cannot capture structured bindings
      const auto& v = reps[static_cast<std::size_t>(b)];
      const auto a = v[static_cast<std::size_t>(i)], c = v[static_cast<std::size_t>(j)];
      return (a > c) - (a < c) + 1;
    };
    unsigned signs = 0;  // bit s: sign s occurs in r
    for (int b = 0; b < n; ++b) {
      if (((r >> b) & 1U) != 0) signs |= 1U << sign(b);
    }
    for (int b = 0; b < n; ++b) {
      if (((signs >> sign(b)) & 1U) == 0) hull &= ~(1U << b);
    }
  }
  return hull == r;
}

std::vector<Relation> Algebra::ord_horn_split(Relation rel, SortPair pair) const {
  const auto& horn = search_tables().ord_horn_[static_cast<std::size_t>(pair.index())];
  const unsigned r = rel.bits;
  std::vector<Relation> pieces;
  // Greedy cover: take the ORD-Horn subset of r that covers most of what is
  // still uncovered (the larger on ties), until r is covered.
  unsigned uncovered = r;
  while (uncovered != 0) {
    unsigned best = 0;
    int best_new = -1, best_size = -1;
    for (unsigned sub = r; sub != 0; sub = (sub - 1U) & r) {
      if (horn[sub] == 0) continue;
      const int gained = std::popcount(sub & uncovered);
      const int size = std::popcount(sub);
      if (gained > best_new || (gained == best_new && size > best_size)) {
        best = sub;
        best_new = gained;
        best_size = size;
      }
    }
    pieces.push_back(Relation{static_cast<std::uint16_t>(best)});
    uncovered &= ~best;
  }
  std::stable_sort(pieces.begin(), pieces.end(), [](Relation x, Relation y) { return x.size() > y.size(); });
  return pieces;
}

std::vector<Relation> Algebra::basics_most_generic_first(Relation rel, SortPair pair) const {
  std::vector<Relation> out;
  for (int b = 0; b < basic_count(pair); ++b) {
    if (rel.has(b)) out.push_back(Relation::basic(b));
  }
  std::stable_sort(out.begin(), out.end(), [&](Relation x, Relation y) {
    return dimension(pair, x.first()) > dimension(pair, y.first());
  });
  return out;
}

const Algebra& algebra() {
  static const Algebra instance;
  return instance;
}

}  // namespace coba::temporal
