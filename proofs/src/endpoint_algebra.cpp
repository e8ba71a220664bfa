#include "coba/proofs/endpoint_algebra.hpp"

#include <vector>

namespace coba::proofs {
namespace {

constexpr std::array<std::string_view, 13> kIntervalInterval = {
    "=", "<", ">", "d", "di", "o", "oi", "m", "mi", "s", "si", "f", "fi"};
constexpr std::array<std::string_view, 5> kIntervalPoint = {">", "si", "di", "fi", "<"};
constexpr std::array<std::string_view, 5> kPointInterval = {"<", "s", "d", "f", ">"};
constexpr std::array<std::string_view, 3> kPointPoint = {"<", "=", ">"};

// Interval x = [a, b] against interval y = [c, d] (a < b, c < d): Allen's 13 relations.
int interval_interval(std::int64_t a, std::int64_t b, std::int64_t c, std::int64_t d) {
  if (a == c && b == d) return 0;            // =   equal
  if (b < c) return 1;                       // <   x before y
  if (d < a) return 2;                       // >   x after y
  if (c < a && b < d) return 3;              // d   x during y
  if (a < c && d < b) return 4;              // di  x contains y
  if (a < c && c < b && b < d) return 5;     // o   x overlaps y
  if (c < a && a < d && d < b) return 6;     // oi  x overlapped by y
  if (b == c) return 7;                      // m   x meets y
  if (d == a) return 8;                      // mi  x met by y
  if (a == c && b < d) return 9;             // s   x starts y
  if (a == c && d < b) return 10;            // si  x started by y
  if (b == d && c < a) return 11;            // f   x finishes y
  if (b == d && a < c) return 12;            // fi  x finished by y
  return -1;                                 // unreachable for well-formed intervals
}

// Interval x = [a, b] against point p.
int interval_point(std::int64_t a, std::int64_t b, std::int64_t p) {
  if (p < a) return 0;   // >   x after p
  if (p == a) return 1;  // si  x started by p
  if (p < b) return 2;   // di  x contains p
  if (p == b) return 3;  // fi  x finished by p
  return 4;              // <   x before p
}

// Point p against interval x = [a, b].
int point_interval(std::int64_t p, std::int64_t a, std::int64_t b) {
  if (p < a) return 0;   // <   p before x
  if (p == a) return 1;  // s   p starts x
  if (p < b) return 2;   // d   p during x
  if (p == b) return 3;  // f   p finishes x
  return 4;              // >   p after x
}

// Point p against point q.
int point_point(std::int64_t p, std::int64_t q) {
  if (p < q) return 0;
  if (p == q) return 1;
  return 2;
}

// Every well-formed value of sort s with endpoints in 0..5.
std::vector<Endpoints> small_values(Sort s) {
  std::vector<Endpoints> out;
  for (std::int64_t lo = 0; lo <= 5; ++lo)
    for (std::int64_t hi = lo; hi <= 5; ++hi)
      if (well_formed(s, {lo, hi})) out.push_back({lo, hi});
  return out;
}

constexpr std::array<Sort, 2> kSorts = {Sort::interval, Sort::point};

}  // namespace

int basic_count(Sort a, Sort b) { return static_cast<int>(basic_names(a, b).size()); }

Mask universal(Sort a, Sort b) { return static_cast<Mask>((1u << basic_count(a, b)) - 1u); }

std::span<const std::string_view> basic_names(Sort a, Sort b) {
  if (a == Sort::interval && b == Sort::interval) return kIntervalInterval;
  if (a == Sort::interval) return kIntervalPoint;
  if (b == Sort::interval) return kPointInterval;
  return kPointPoint;
}

std::optional<int> basic_index(Sort a, Sort b, std::string_view name) {
  const auto names = basic_names(a, b);
  for (std::size_t k = 0; k < names.size(); ++k)
    if (names[k] == name) return static_cast<int>(k);
  return std::nullopt;
}

bool well_formed(Sort s, Endpoints e) {
  return s == Sort::interval ? e.lo < e.hi : e.lo == e.hi;
}

int basic_of(Sort sx, Endpoints x, Sort sy, Endpoints y) {
  if (!well_formed(sx, x) || !well_formed(sy, y)) return -1;
  if (sx == Sort::interval && sy == Sort::interval) return interval_interval(x.lo, x.hi, y.lo, y.hi);
  if (sx == Sort::interval) return interval_point(x.lo, x.hi, y.lo);
  if (sy == Sort::interval) return point_interval(x.lo, y.lo, y.hi);
  return point_point(x.lo, y.lo);
}

std::string format_relation(Sort a, Sort b, Mask r) {
  const auto names = basic_names(a, b);
  std::string out = "(";
  for (std::size_t k = 0; k < names.size(); ++k) {
    if ((r >> k) & 1u) {
      out += ' ';
      out += names[k];
    }
  }
  out += " )";
  return out;
}

const Algebra& Algebra::instance() {
  static const Algebra algebra;
  return algebra;
}

Algebra::Algebra() {
  // Converse: for every pair of values, basic(y, x) is the converse of basic(x, y).
  for (Sort sx : kSorts) {
    for (Sort sy : kSorts) {
      auto& conv = converse_[static_cast<std::size_t>(pair_index(sx, sy))];
      conv.fill(-1);
      for (const Endpoints& x : small_values(sx)) {
        for (const Endpoints& y : small_values(sy)) {
          const int xy = basic_of(sx, x, sy, y);
          const int yx = basic_of(sy, y, sx, x);
          auto& slot = conv[static_cast<std::size_t>(xy)];
          if (slot != -1 && slot != yx) consistent_ = false;
          slot = static_cast<std::int8_t>(yx);
        }
      }
      for (int k = 0; k < basic_count(sx, sy); ++k)
        if (conv[static_cast<std::size_t>(k)] == -1) consistent_ = false;  // never realised
    }
  }
  // Composition: b1 ∘ b2 collects basic(x, y) over all values with basic(x, z) = b1 and
  // basic(z, y) = b2. Three variables have at most 6 distinct endpoints, so values
  // 0..5 realise every configuration.
  for (Sort sx : kSorts) {
    for (Sort sz : kSorts) {
      for (Sort sy : kSorts) {
        auto& table = compose_[static_cast<std::size_t>(triple_index(sx, sz, sy))];
        const auto xs = small_values(sx);
        const auto zs = small_values(sz);
        const auto ys = small_values(sy);
        for (const Endpoints& x : xs) {
          for (const Endpoints& z : zs) {
            const int xz = basic_of(sx, x, sz, z);
            for (const Endpoints& y : ys) {
              const int zy = basic_of(sz, z, sy, y);
              const int xy = basic_of(sx, x, sy, y);
              table[static_cast<std::size_t>(xz)][static_cast<std::size_t>(zy)] |=
                  static_cast<Mask>(1u << xy);
            }
          }
        }
      }
    }
  }
}

int Algebra::converse_basic(Sort x, Sort y, int b) const {
  return converse_[static_cast<std::size_t>(pair_index(x, y))][static_cast<std::size_t>(b)];
}

Mask Algebra::converse(Sort x, Sort y, Mask r) const {
  Mask out = 0;
  for (int k = 0; k < basic_count(x, y); ++k)
    if ((r >> k) & 1u) out = static_cast<Mask>(out | (1u << converse_basic(x, y, k)));
  return out;
}

Mask Algebra::compose_basic(Sort x, Sort z, Sort y, int b1, int b2) const {
  return compose_[static_cast<std::size_t>(triple_index(x, z, y))][static_cast<std::size_t>(b1)]
                 [static_cast<std::size_t>(b2)];
}

Mask Algebra::compose(Sort x, Sort z, Sort y, Mask r1, Mask r2) const {
  const auto& table = compose_[static_cast<std::size_t>(triple_index(x, z, y))];
  const int n1 = basic_count(x, z), n2 = basic_count(z, y);
  const Mask all = universal(x, y);
  Mask out = 0;
  for (int k1 = 0; k1 < n1; ++k1) {
    if (!((r1 >> k1) & 1u)) continue;
    for (int k2 = 0; k2 < n2; ++k2)
      if ((r2 >> k2) & 1u)
        out = static_cast<Mask>(out | table[static_cast<std::size_t>(k1)][static_cast<std::size_t>(k2)]);
    if (out == all) break;  // nothing more to add
  }
  return out;
}

}  // namespace coba::proofs
