#pragma once
// The proof checker's own qualitative algebra, derived from endpoint semantics.
//
// Nothing here comes from coba::temporal: the basic relations of each sort pair are
// defined directly on endpoint numbers (basic_of), and the converse and composition
// tables are computed by brute-force enumeration of small endpoint values (Algebra).
#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace coba::proofs {

enum class Sort : std::uint8_t { interval = 0, point = 1 };

/// A set of basic relations of one sort pair: bit k is the k-th name of basic_names().
using Mask = std::uint16_t;

/// Endpoints of a variable: an interval has lo < hi, a point has lo == hi.
struct Endpoints {
  std::int64_t lo = 0;
  std::int64_t hi = 0;
};

/// Number of basic relations of the pair (a, b): 13, 5, 5 or 3.
int basic_count(Sort a, Sort b);

/// The relation containing every basic relation of the pair (a, b).
Mask universal(Sort a, Sort b);

/// The names of the basic relations of the pair (a, b), in bit order:
/// interval-interval `= < > d di o oi m mi s si f fi`, interval-point `> si di fi <`,
/// point-interval `< s d f >`, point-point `< = >`.
std::span<const std::string_view> basic_names(Sort a, Sort b);

/// Bit index of `name` among basic_names(a, b), or nullopt if the pair has no such name.
std::optional<int> basic_index(Sort a, Sort b, std::string_view name);

/// True if e is a well-formed value of sort s (lo < hi for an interval, lo == hi for a point).
bool well_formed(Sort s, Endpoints e);

/// The basic relation (bit index) that holds between x (of sort sx) and y (of sort sy),
/// computed from the numbers; -1 if x or y is not well formed.
int basic_of(Sort sx, Endpoints x, Sort sy, Endpoints y);

/// "( < m )"; the empty relation is "( )".
std::string format_relation(Sort a, Sort b, Mask r);

/// Converse and composition tables derived by enumerating endpoint values 0..5.
class Algebra {
 public:
  /// The tables, computed once on first use.
  static const Algebra& instance();

  /// The converse of basic relation b of the pair (x, y): a basic relation of (y, x).
  int converse_basic(Sort x, Sort y, int b) const;
  /// The converse of a set of the pair (x, y): a set of the pair (y, x).
  Mask converse(Sort x, Sort y, Mask r) const;

  /// b1 ∘ b2 for x R z (b1, pair (x, z)) and z R y (b2, pair (z, y)): a set of the pair (x, y).
  Mask compose_basic(Sort x, Sort z, Sort y, int b1, int b2) const;
  /// r1 ∘ r2 = union over the basic relations of r1 and r2 of compose_basic.
  Mask compose(Sort x, Sort z, Sort y, Mask r1, Mask r2) const;

  /// True if the derivation found every basic relation realised and the converse a function.
  bool consistent() const { return consistent_; }

 private:
  Algebra();
  static int pair_index(Sort a, Sort b) { return 2 * static_cast<int>(a) + static_cast<int>(b); }
  static int triple_index(Sort x, Sort z, Sort y) {
    return 4 * static_cast<int>(x) + 2 * static_cast<int>(z) + static_cast<int>(y);
  }

  std::array<std::array<std::int8_t, 13>, 4> converse_{};                 // [pair][basic]
  std::array<std::array<std::array<Mask, 13>, 13>, 8> compose_{};         // [triple][b1][b2]
  bool consistent_ = true;
};

}  // namespace coba::proofs
