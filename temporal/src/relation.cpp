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

constexpr unsigned name_key(std::string_view name) {
  return static_cast<unsigned>(static_cast<unsigned char>(name[0])) |
         (name.size() > 1 ? static_cast<unsigned>(static_cast<unsigned char>(name[1])) << 8U : 0U);
}

constexpr std::array<std::array<unsigned, 13>, 4> kNameKeys = [] {
  std::array<std::array<unsigned, 13>, 4> keys{};
  for (std::size_t p = 0; p < 4; ++p) {
    for (std::size_t k = 0; k < 13; ++k) keys[p][k] = kNames[p][k].empty() ? 0U : name_key(kNames[p][k]);
  }
  return keys;
}();

}  // namespace

std::string_view basic_name(SortPair pair, int basic) {
  return kNames[static_cast<std::size_t>(pair.index())][static_cast<std::size_t>(basic)];
}

std::optional<int> parse_basic(SortPair pair, std::string_view name) {
  // Every name has one or two characters: compared as one 16-bit key (the
  // reader meets a name per relation of every constraint line).
  if (name.empty() || name.size() > 2) return std::nullopt;
  unsigned wanted = name_key(name);
  if (wanted == name_key("b")) wanted = name_key("<");  // GQR's aliases
  else if (wanted == name_key("bi")) wanted = name_key(">");
  else if (wanted == name_key("eq")) wanted = name_key("=");
  const auto& keys = kNameKeys[static_cast<std::size_t>(pair.index())];
  for (int k = 0; k < basic_count(pair); ++k) {
    if (keys[static_cast<std::size_t>(k)] == wanted) return k;
  }
  return std::nullopt;
}

std::string unknown_relation_message(SortPair pair, std::string_view name) {
  static constexpr const char* kKinds[] = {"two intervals", "an interval and a point", "a point and an interval",
                                           "two points"};
  std::string names;
  for (int b = 0; b < basic_count(pair); ++b) names += std::string(b ? " " : "") + std::string(basic_name(pair, b));
  return "unknown relation \"" + std::string(name) + "\" between " + kKinds[pair.index()] + "; expected one of: " + names;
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
