#include "coba/temporal/relation.hpp"

#include <array>

namespace coba::temporal {
namespace {

using Names = std::array<std::string_view, 13>;
// Names in bit order for each sort pair (II, IP, PI, PP); see relation.hpp.
constexpr std::array<Names, 4> kNames{{
    {"=", "<", ">", "d", "di", "o", "oi", "m", "mi", "s", "si", "f", "fi"},
    {">", "si", "di", "fi", "<"},
    {"<", "s", "d", "f", ">"},
    {"<", "=", ">"},
}};

}  // namespace

std::string_view basic_name(SortPair pair, int basic) {
  return kNames[static_cast<std::size_t>(pair.index())][static_cast<std::size_t>(basic)];
}

std::optional<int> parse_basic(SortPair pair, std::string_view name) {
  if (name == "b") name = "<";
  else if (name == "bi") name = ">";
  else if (name == "eq") name = "=";
  const auto& names = kNames[static_cast<std::size_t>(pair.index())];
  for (int k = 0; k < basic_count(pair); ++k) {
    if (names[static_cast<std::size_t>(k)] == name) return k;
  }
  return std::nullopt;
}

std::string relation_names(Relation rel, SortPair pair) {
  std::string out;
  for (int k = 0; k < basic_count(pair); ++k) {
    if (!rel.has(k)) continue;
    if (!out.empty()) out += ' ';
    out += basic_name(pair, k);
  }
  return out;
}

std::string format_relation(Relation rel, SortPair pair) {
  const std::string names = relation_names(rel, pair);
  return names.empty() ? std::string("( )") : "( " + names + " )";
}

}  // namespace coba::temporal
