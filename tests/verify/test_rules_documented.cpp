// Every rule coba verify can report is in the rules table of
// docs/allocation-format.md ("What `coba verify` checks"), and the table names
// no rule the checker does not have. The rule names are read from
// verify/check.hpp's `rule` namespace, the only names Checker::add is given
// (a new rule there fails this test until it is documented).
#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "coba/verify/check.hpp"

namespace coba::verify {
namespace {

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

/// The quoted names that follow each `` `x` `` or `"x"` delimiter pair in `text`:
/// every run of a-z and '-' between two `quote` characters. (No <regex>: GCC 12
/// warns inside it under the sanitizers, and warnings are errors.)
std::set<std::string> quoted_names(const std::string& text, char quote) {
  std::set<std::string> out;
  for (std::size_t open = text.find(quote); open != std::string::npos; open = text.find(quote, open + 1)) {
    const std::size_t close = text.find(quote, open + 1);
    if (close == std::string::npos) break;
    const std::string name = text.substr(open + 1, close - open - 1);
    if (!name.empty() && name.find_first_not_of("abcdefghijklmnopqrstuvwxyz-") == std::string::npos) {
      out.insert(name);
      open = close;
    }
  }
  return out;
}

/// The names of `inline constexpr std::string_view kX = "name";` in check.hpp.
std::set<std::string> rules_in_the_code() {
  std::istringstream header(slurp(std::string(COBA_SOURCE_DIR) + "/verify/include/coba/verify/check.hpp"));
  std::set<std::string> out;
  for (std::string line; std::getline(header, line);) {
    if (line.find("inline constexpr std::string_view k") == std::string::npos) continue;
    for (const std::string& name : quoted_names(line.substr(line.find('=')), '"')) out.insert(name);
  }
  return out;
}

/// The `names` in the first column of the rules table (the rows after "| rule | violated when |").
std::set<std::string> rules_in_the_docs() {
  std::istringstream doc(slurp(std::string(COBA_SOURCE_DIR) + "/docs/allocation-format.md"));
  std::set<std::string> out;
  bool table = false;
  for (std::string line; std::getline(doc, line);) {
    if (line.rfind("| rule | violated when |", 0) == 0) {
      table = true;
      continue;
    }
    if (!table) continue;
    if (line.rfind("|", 0) != 0) break;  // the table's end
    const std::string first = line.substr(1, line.find('|', 1) - 1);
    for (const std::string& name : quoted_names(first, '`')) out.insert(name);
  }
  return out;
}

TEST(RulesDocumented, EveryRuleTheCheckerReportsIsInTheDocsTable) {
  const std::set<std::string> code = rules_in_the_code();
  ASSERT_GE(code.size(), 21U);  // the parse found the namespace
  EXPECT_TRUE(code.count(std::string(rule::kUnknownMilestone)) == 1 && code.count(std::string(rule::kMalformedAward)) == 1);
  const std::set<std::string> docs = rules_in_the_docs();
  for (const std::string& r : code) EXPECT_EQ(docs.count(r), 1U) << "rule " << r << " is not in docs/allocation-format.md's table";
  for (const std::string& r : docs) EXPECT_EQ(code.count(r), 1U) << "the docs' table names " << r << ", which check.hpp does not have";
}

}  // namespace
}  // namespace coba::verify
