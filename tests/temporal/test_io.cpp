// Reading and writing networks: round trips through both formats, every kind
// of malformed input (with its exact location), and valid edge cases.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "coba/temporal/io.hpp"
#include "coba/temporal/network.hpp"
#include "coba/temporal/solve.hpp"

namespace coba::temporal {
namespace {

const std::string kData = COBA_SOURCE_DIR "/tests/data/temporal/";

constexpr Sort kI = Sort::Interval, kP = Sort::Point;

// The relation of `pair` named by space-separated basic names.
Relation rel(SortPair pair, const std::string& names) {
  Relation out{};
  std::istringstream in(names);
  std::string name;
  while (in >> name) {
    const auto b = parse_basic(pair, name);
    EXPECT_TRUE(b.has_value()) << name;
    if (b) out |= Relation::basic(*b);
  }
  return out;
}

Relation rel_at(const Network& net, int i, int j, const std::string& names) { return rel(net.pair(i, j), names); }

void expect_same(const Network& a, const Network& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.sorts, b.sorts);
  ASSERT_EQ(a.size(), b.size());
  for (int i = 0; i < a.size(); ++i) {
    for (int j = 0; j < a.size(); ++j) {
      EXPECT_EQ(a.at(i, j), b.at(i, j)) << a.name << " pair " << i << "," << j << ": "
                                        << format_relation(a.at(i, j), a.pair(i, j)) << " vs "
                                        << format_relation(b.at(i, j), b.pair(i, j));
    }
  }
}

bool same(const Network& a, const Network& b) {
  return a.name == b.name && a.sorts == b.sorts && a.relations == b.relations;
}

// A network touching every sort pair, an empty relation and universal pairs.
Network sample_network() {
  Network net = make_network({kI, kP, kI, kP, kI}, "sample net #1");
  assign(net, 0, 1, rel(net.pair(0, 1), "si fi <"));
  assign(net, 0, 2, rel(net.pair(0, 2), "< m o fi"));
  assign(net, 1, 2, rel(net.pair(1, 2), "d"));
  assign(net, 1, 3, rel(net.pair(1, 3), "< ="));
  assign(net, 2, 3, Relation{});
  assign(net, 3, 4, rel(net.pair(3, 4), "> s"));
  assign(net, 2, 4, Relation{static_cast<std::uint16_t>(0x1FFE)});  // all but =
  return net;
}

std::string gqr_text(const std::vector<Network>& nets) {
  std::ostringstream out;
  for (const Network& net : nets) write_gqr(out, net);
  return out.str();
}

std::string json_text(const std::vector<Network>& nets) {
  std::ostringstream out;
  write_json(out, nets);
  return out.str();
}

ReadResult gqr_from(const std::string& text) {
  std::istringstream in(text);
  return read_gqr(in, "<memory>");
}

ReadResult json_from(const std::string& text) {
  std::istringstream in(text);
  return read_json(in, "<memory>");
}

// ---------------------------------------------------------------- round trips

TEST(IoRoundTrip, GqrSeveralNetworks) {
  const Network a = sample_network();
  Network b = make_interval_network(3, "second");
  assign(b, 0, 2, rel(b.pair(0, 2), "m"));
  const Network c = make_network({kP}, "lone point");
  const std::vector<Network> nets{a, b, c};
  const std::string text = gqr_text(nets);
  EXPECT_NE(text.find("points 1 3\n"), std::string::npos) << text;
  const ReadResult r = gqr_from(text);
  ASSERT_TRUE(r.ok()) << r.error.describe() << "\n" << text;
  ASSERT_EQ(r.networks.size(), 3U);
  for (std::size_t k = 0; k < nets.size(); ++k) {
    expect_same(nets[k], r.networks[k]);
    EXPECT_EQ(check_invariants(r.networks[k]), "");
  }
}

TEST(IoRoundTrip, JsonSeveralNetworks) {
  const Network a = sample_network();
  Network b = make_interval_network(3, "second \"quoted\"");
  assign(b, 1, 2, rel(b.pair(1, 2), "oi mi"));
  const std::vector<Network> nets{a, b};
  const std::string text = json_text(nets);
  EXPECT_NE(text.find("\"points\""), std::string::npos) << text;
  const ReadResult r = json_from(text);
  ASSERT_TRUE(r.ok()) << r.error.describe() << "\n" << text;
  ASSERT_EQ(r.networks.size(), 2U);
  for (std::size_t k = 0; k < nets.size(); ++k) {
    expect_same(nets[k], r.networks[k]);
    EXPECT_EQ(check_invariants(r.networks[k]), "");
  }
}

TEST(IoRoundTrip, ThroughFilesChoosesFormatByContent) {
  const std::vector<Network> nets{sample_network(), make_interval_network(2, "two")};
  const std::string dir = ::testing::TempDir();
  for (const bool json : {false, true}) {
    // A misleading extension: the reader must look at the content.
    const std::string path = dir + (json ? "/coba_io_roundtrip.gqr" : "/coba_io_roundtrip.json");
    {
      std::ofstream out(path, std::ios::binary);
      out << (json ? "\n  " + json_text(nets) : gqr_text(nets));
    }
    const ReadResult r = read_network_file(path);
    ASSERT_TRUE(r.ok()) << r.error.describe();
    ASSERT_EQ(r.networks.size(), nets.size());
    for (std::size_t k = 0; k < nets.size(); ++k) expect_same(nets[k], r.networks[k]);
    std::remove(path.c_str());
  }
}

TEST(IoRoundTrip, CompactGqrSpellings) {
  const ReadResult r = gqr_from("3 #c\n0 1 (< m)\n1 2 (o)\n0 2 (di )\n2 3 ( s)\n0 3 (b bi eq)\n1 3 ()\n.\n");
  ASSERT_TRUE(r.ok()) << r.error.describe();
  ASSERT_EQ(r.networks.size(), 1U);
  const Network& net = r.networks[0];
  EXPECT_EQ(net.at(0, 1), rel_at(net, 0, 1, "< m"));
  EXPECT_EQ(net.at(1, 2), rel_at(net, 1, 2, "o"));
  EXPECT_EQ(net.at(0, 2), rel_at(net, 0, 2, "di"));
  EXPECT_EQ(net.at(2, 3), rel_at(net, 2, 3, "s"));
  EXPECT_EQ(net.at(0, 3), rel_at(net, 0, 3, "< > ="));
  EXPECT_TRUE(net.at(1, 3).empty());
  // Written back canonically, read again: the same network.
  const ReadResult again = gqr_from(gqr_text({net}));
  ASSERT_TRUE(again.ok()) << again.error.describe();
  expect_same(net, again.networks[0]);
}

// Random networks: sorts, names and every relation (empty and universal too).
rc::Gen<Network> gen_network() {
  return rc::gen::exec([] {
    const int n = *rc::gen::inRange(1, 7);
    std::vector<Sort> sorts;
    for (int v = 0; v < n; ++v) sorts.push_back(*rc::gen::element(kI, kP));
    std::string name = *rc::gen::container<std::string>(
        rc::gen::element('a', 'Z', '0', '_', ' ', '#', '-', '%', '.', '('));
    while (!name.empty() && name.back() == ' ') name.pop_back();
    Network net = make_network(std::move(sorts), std::move(name));
    for (int i = 0; i < n; ++i) {
      for (int j = i + 1; j < n; ++j) {
        const SortPair pair = net.pair(i, j);
        const auto kind = *rc::gen::inRange(0, 4);
        if (kind == 0) continue;  // universal
        const unsigned bits = *rc::gen::inRange(0U, 1U << basic_count(pair));
        assign(net, i, j, Relation{static_cast<std::uint16_t>(bits)});
      }
    }
    return net;
  });
}

RC_GTEST_PROP(IoRoundTrip, RandomNetworksGqr, ()) {
  const auto nets = *rc::gen::container<std::vector<Network>>(*rc::gen::inRange(1, 4), gen_network());
  const std::string text = gqr_text(nets);
  const ReadResult r = gqr_from(text);
  RC_ASSERT(r.ok());
  RC_ASSERT(r.networks.size() == nets.size());
  for (std::size_t k = 0; k < nets.size(); ++k) {
    RC_ASSERT(same(nets[k], r.networks[k]));
    RC_ASSERT(check_invariants(r.networks[k]).empty());
  }
}

RC_GTEST_PROP(IoRoundTrip, RandomNetworksJson, ()) {
  const auto nets = *rc::gen::container<std::vector<Network>>(*rc::gen::inRange(1, 4), gen_network());
  const ReadResult r = json_from(json_text(nets));
  RC_ASSERT(r.ok());
  RC_ASSERT(r.networks.size() == nets.size());
  for (std::size_t k = 0; k < nets.size(); ++k) {
    RC_ASSERT(same(nets[k], r.networks[k]));
    RC_ASSERT(check_invariants(r.networks[k]).empty());
  }
}

// ------------------------------------------------------------ malformed input

struct Malformed {
  const char* file;
  int line;          // expected line (GQR, and JSON syntax errors)
  const char* path;  // expected JSON pointer ("" for GQR / syntax errors)
  const char* expect;  // distinctive part of the message
};

void PrintTo(const Malformed& m, std::ostream* os) { *os << m.file; }

class MalformedInput : public ::testing::TestWithParam<Malformed> {};

TEST_P(MalformedInput, ReportsFileLocationAndExpectation) {
  const Malformed& m = GetParam();
  const std::string file = kData + "malformed/" + m.file;
  if (std::string(m.file) != "does_not_exist.gqr") {
    std::ifstream probe(file);
    ASSERT_TRUE(probe.good()) << "test data missing: " << file;
  }
  const ReadResult r = read_network_file(file);
  EXPECT_FALSE(r.ok());
  EXPECT_TRUE(r.networks.empty());
  EXPECT_EQ(r.error.source, file);
  EXPECT_EQ(r.error.line, m.line) << r.error.describe();
  EXPECT_EQ(r.error.path, m.path) << r.error.describe();
  EXPECT_NE(r.error.message.find(m.expect), std::string::npos)
      << "message: " << r.error.message << "\nexpected to contain: " << m.expect;
  const std::string described = r.error.describe();
  EXPECT_EQ(described.rfind(file, 0), 0U) << described;
  if (m.line > 0) {
    EXPECT_NE(described.find(file + ":" + std::to_string(m.line) + ": "), std::string::npos) << described;
  }
  if (*m.path != '\0') {
    EXPECT_NE(described.find(std::string("at ") + m.path + ": "), std::string::npos) << described;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Files, MalformedInput,
    ::testing::Values(
        Malformed{"does_not_exist.gqr", 0, "", "cannot open: No such file or directory"},
        Malformed{"empty.gqr", 0, "", "no network found: expected a header"},
        Malformed{"header_without_hash.gqr", 2, "", "expected '#<name>' after the max index"},
        Malformed{"header_not_a_number.gqr", 1, "", "expected a header '<max index> #<name>', found \"abc\""},
        Malformed{"negative_max_index.gqr", 3, "", "must be >= 0, found -1"},
        Malformed{"too_many_variables.gqr", 1, "", "declares 20001 variables; at most 20000 are supported"},
        Malformed{"index_out_of_range.gqr", 6, "",
                  "the second variable 3 is out of range: the header declares indices 0..2"},
        Malformed{"non_integer_index.gqr", 3, "", "expected the second variable (an integer index), found \"x\""},
        Malformed{"missing_second_index.gqr", 2, "", "expected '<i> <j> ( <relations> )'"},
        Malformed{"missing_open_paren.gqr", 2, "", "expected '(' to open the relation after \"0 1\""},
        Malformed{"missing_close_paren.gqr", 3, "", "expected ')' to close the relation"},
        Malformed{"garbage_after_paren.gqr", 2, "", "unexpected \"junk\" after ')'"},
        Malformed{"unknown_relation.gqr", 3, "",
                  "unknown relation \"zz\" between two intervals; expected one of: = < > d di o oi m mi s si f fi"},
        Malformed{"relation_invalid_for_points.gqr", 4, "",
                  "unknown relation \"d\" between two points; expected one of: < = >"},
        Malformed{"same_variable.gqr", 3, "", "must relate two distinct variables, found 2 and 2"},
        Malformed{"not_terminated.gqr", 6, "",
                  "network \"second\" (header on line 4) is not terminated: expected a line with '.'"},
        Malformed{"text_after_dot.gqr", 3, "", "unexpected \"extra\" after '.'"},
        Malformed{"points_after_constraint.gqr", 3, "", "a 'points' line must come before the network's constraints"},
        Malformed{"points_index_out_of_range.gqr", 2, "", "a point index 5 is out of range"},
        Malformed{"syntax_error.json", 4, "", "malformed JSON"},
        Malformed{"missing_variables.json", 0, "/networks/0", "missing member \"variables\""},
        Malformed{"zero_variables.json", 0, "/networks/0/variables",
                  "expected the number of variables, an integer in 1..20000"},
        Malformed{"unknown_relation.json", 0, "/networks/0/constraints/1/relation/0", "unknown relation \"zz\""},
        Malformed{"relation_invalid_for_points.json", 0, "/networks/0/constraints/0/relation/0",
                  "unknown relation \"d\""},
        Malformed{"relation_not_array.json", 0, "/networks/0/constraints/0/relation",
                  "expected an array of relation names"},
        Malformed{"index_out_of_range.json", 0, "/networks/1/constraints/0/j",
                  "variable index 3 is out of range 0..2"},
        Malformed{"points_index_out_of_range.json", 0, "/points/1", "a point index 3 is out of range 0..2"},
        Malformed{"same_variable.json", 0, "/networks/0/constraints/0", "must relate two distinct variables"}),
    [](const ::testing::TestParamInfo<Malformed>& param_info) {
      std::string name = param_info.param.file;
      for (char& c : name) {
        if (c == '.') c = '_';
      }
      return name;
    });

TEST(MalformedInputExtra, JsonSyntaxErrorSaysWhatWasExpected) {
  const ReadResult r = read_network_file(kData + "malformed/syntax_error.json");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error.message.find("unexpected ']'"), std::string::npos) << r.error.message;
  EXPECT_NE(r.error.message.find("expected"), std::string::npos) << r.error.message;
}

TEST(MalformedInputExtra, ErrorInLaterNetworkDiscardsEarlierOnes) {
  const ReadResult r = gqr_from("0 #a\n.\n1 #b\n0 1 ( < )\n0 1 ( < ) )\n.\n");
  EXPECT_FALSE(r.ok());
  EXPECT_TRUE(r.networks.empty());
  EXPECT_EQ(r.error.line, 5);
  EXPECT_NE(r.error.message.find("unexpected \")\" after ')'"), std::string::npos) << r.error.message;
}

TEST(MalformedInputExtra, InMemorySourceNameIsReported) {
  std::istringstream in("1 #x\n0 1 ( < \n.\n");
  const ReadResult r = read_gqr(in, "stdin");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error.describe(), "stdin:2: expected ')' to close the relation");
}

TEST(MalformedInputExtra, OneVariableOverTheLimitIsRejected) {
  // Max index kMaxVariables declares kMaxVariables + 1 variables.
  const ReadResult r = gqr_from(std::to_string(kMaxVariables) + " #over\n.\n");
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.error.line, 1);
  const ReadResult json = json_from("{\"variables\": " + std::to_string(kMaxVariables + 1) + "}");
  EXPECT_FALSE(json.ok());
  EXPECT_EQ(json.error.path, "/variables");
}

// --------------------------------------------------------- valid edge cases

ReadResult read_valid(const char* file) {
  ReadResult r = read_network_file(kData + "valid/" + file);
  EXPECT_TRUE(r.ok()) << r.error.describe();
  return r;
}

TEST(IoValid, CommentsAndBlankLines) {
  const ReadResult r = read_valid("comments.gqr");
  ASSERT_EQ(r.networks.size(), 1U);
  const Network& net = r.networks[0];
  EXPECT_EQ(net.name, "commented");
  EXPECT_EQ(net.size(), 3);
  EXPECT_EQ(net.at(0, 1), rel_at(net, 0, 1, "<"));
  EXPECT_EQ(net.at(1, 2), rel_at(net, 1, 2, "m o"));
  EXPECT_EQ(net.at(0, 2), allen::kUniversal);
  EXPECT_EQ(constrained_pairs(net), 2U);
}

TEST(IoValid, CrlfLineEndings) {
  const ReadResult r = read_valid("crlf.gqr");
  ASSERT_EQ(r.networks.size(), 1U);
  const Network& net = r.networks[0];
  EXPECT_EQ(net.name, "crlf net");
  EXPECT_EQ(net.sorts, (std::vector<Sort>{kI, kI, kP}));
  EXPECT_EQ(net.at(0, 1), rel_at(net, 0, 1, "< m"));
  EXPECT_EQ(net.at(2, 0), rel_at(net, 2, 0, "d"));
  EXPECT_EQ(net.at(0, 2), rel_at(net, 0, 2, "di"));
  // The same bytes from memory (independent of how the checkout stores them).
  const ReadResult mem = gqr_from("%c\r\n2 #crlf net\r\npoints 2\r\n0 1 ( < m )\r\n\r\n2 0 ( d )\r\n.\r\n");
  ASSERT_TRUE(mem.ok()) << mem.error.describe();
  expect_same(net, mem.networks[0]);
}

TEST(IoValid, EmptyRelationIsValidButInconsistent) {
  const ReadResult r = read_valid("empty_relation.gqr");
  ASSERT_EQ(r.networks.size(), 1U);
  const Network& net = r.networks[0];
  EXPECT_TRUE(net.at(0, 1).empty());
  EXPECT_TRUE(net.at(1, 0).empty());
  EXPECT_EQ(net.at(1, 2), rel_at(net, 1, 2, "<"));
  EXPECT_EQ(solve(net).status, SolveStatus::Inconsistent);
  // Survives a round trip through both formats.
  expect_same(net, gqr_from(gqr_text({net})).networks.at(0));
  expect_same(net, json_from(json_text({net})).networks.at(0));
}

TEST(IoValid, SamePairTwiceIntersects) {
  const ReadResult r = read_valid("duplicate_pair.gqr");
  ASSERT_EQ(r.networks.size(), 1U);
  const Network& net = r.networks[0];
  EXPECT_EQ(net.at(0, 1), rel_at(net, 0, 1, "o"));
  EXPECT_EQ(net.at(1, 0), rel_at(net, 1, 0, "oi"));
}

TEST(IoValid, PairGivenBackwardsIsStoredAsConverse) {
  const ReadResult r = read_valid("converse_pair.gqr");
  ASSERT_EQ(r.networks.size(), 1U);
  const Network& net = r.networks[0];
  EXPECT_EQ(net.at(0, 1), rel_at(net, 0, 1, "> di"));
  EXPECT_EQ(net.at(1, 0), rel_at(net, 1, 0, "< d"));
  EXPECT_EQ(net.at(0, 2), rel_at(net, 0, 2, "si"));  // interval-point
  EXPECT_EQ(net.at(2, 0), rel_at(net, 2, 0, "s"));   // point-interval
  EXPECT_EQ(check_invariants(net), "");
}

TEST(IoValid, CompactFile) {
  const ReadResult r = read_valid("compact.gqr");
  ASSERT_EQ(r.networks.size(), 1U);
  const Network& net = r.networks[0];
  EXPECT_EQ(net.at(0, 1), rel_at(net, 0, 1, "< m"));
  EXPECT_EQ(net.at(1, 2), rel_at(net, 1, 2, "o"));
  EXPECT_EQ(net.at(2, 3), rel_at(net, 2, 3, "di"));
  EXPECT_EQ(net.at(0, 3), rel_at(net, 0, 3, "< > ="));
}

TEST(IoValid, SeveralNetworksInOneGqrFile) {
  const ReadResult r = read_valid("multi.gqr");
  ASSERT_EQ(r.networks.size(), 3U);
  EXPECT_EQ(r.networks[0].name, "first");
  EXPECT_EQ(r.networks[0].at(0, 1), rel_at(r.networks[0], 0, 1, "<"));
  const Network& b = r.networks[1];
  EXPECT_EQ(b.name, "second");
  EXPECT_EQ(b.sorts, (std::vector<Sort>{kI, kP, kI, kP}));
  EXPECT_EQ(b.at(1, 0), rel_at(b, 1, 0, "< s d"));
  EXPECT_EQ(b.at(0, 1), rel_at(b, 0, 1, "> si di"));
  EXPECT_EQ(b.at(1, 3), rel_at(b, 1, 3, "< ="));
  EXPECT_EQ(b.at(0, 2), rel_at(b, 0, 2, "fi"));
  EXPECT_EQ(r.networks[2].name, "single");
  EXPECT_EQ(r.networks[2].size(), 1);
  // And through JSON.
  const ReadResult j = json_from(json_text(r.networks));
  ASSERT_TRUE(j.ok()) << j.error.describe();
  ASSERT_EQ(j.networks.size(), 3U);
  for (std::size_t k = 0; k < 3; ++k) expect_same(r.networks[k], j.networks[k]);
}

TEST(IoValid, JsonTopLevelArray) {
  const ReadResult r = read_valid("array.json");
  ASSERT_EQ(r.networks.size(), 2U);
  const Network& x = r.networks[0];
  EXPECT_EQ(x.name, "x");
  EXPECT_EQ(x.at(0, 1), rel_at(x, 0, 1, "> mi"));
  const Network& y = r.networks[1];
  EXPECT_EQ(y.sorts, (std::vector<Sort>{kI, kI, kP}));
  EXPECT_EQ(y.at(0, 2), rel_at(y, 0, 2, "di fi"));
  EXPECT_TRUE(y.at(0, 1).empty());
  EXPECT_EQ(y.at(1, 2), Relation::universal(kIntervalPoint));
}

TEST(IoValid, JsonSingleObjectIntersectsRepeatedPair) {
  const ReadResult r = read_valid("single.json");
  ASSERT_EQ(r.networks.size(), 1U);
  const Network& net = r.networks[0];
  EXPECT_EQ(net.name, "solo");
  EXPECT_EQ(net.sorts, (std::vector<Sort>{kP, kI, kI}));
  EXPECT_EQ(net.at(0, 1), rel_at(net, 0, 1, "d"));
  EXPECT_EQ(net.at(1, 0), rel_at(net, 1, 0, "di"));
}

// ------------------------------------------------- constraint lists, reuse

TEST(IoLists, MadeDenseTheyEqualTheDenseReadersOnEveryDataFile) {
  int files = 0, malformed = 0;
  for (const char* dir : {"valid/", "malformed/", "../../regress/temporal/"}) {
    std::error_code ec;
    for (const auto& entry : std::filesystem::directory_iterator(kData + dir, ec)) {
      const std::string path = entry.path().string();
      const ListReadResult lists = read_network_file_lists(path);
      const ReadResult dense = read_network_file(path);
      ASSERT_EQ(lists.ok(), dense.ok()) << path;
      if (!lists.ok()) {
        EXPECT_EQ(lists.error.describe(), dense.error.describe());
        ++malformed;
        continue;
      }
      ASSERT_EQ(lists.networks.size(), dense.networks.size()) << path;
      Network reused;  // one matrix for all, as the commands do
      for (std::size_t k = 0; k < lists.networks.size(); ++k) {
        make_dense(lists.networks[k], reused);
        expect_same(dense.networks[k], reused);
        EXPECT_EQ(check_invariants(reused), "") << path;
      }
      ++files;
    }
  }
  EXPECT_GE(files, 5);
  EXPECT_GE(malformed, 15);
}

TEST(IoLists, ReusedMatrixKeepsItsStorageAndNothingStale) {
  // A large all-interval network, then a smaller mixed one into the same
  // matrix: no relation of the first may survive, and no fresh storage.
  Network big = make_interval_network(40, "big");
  for (int i = 0; i + 1 < 40; ++i) assign(big, i, i + 1, rel(big.pair(i, i + 1), "< m"));
  ConstraintList small{"small", {kI, kP, kI, kP}, {}};
  small.constraints.push_back({0, 1, rel(small.pair(0, 1), "si fi")});
  small.constraints.push_back({2, 1, rel(small.pair(2, 1), "fi <")});
  small.constraints.push_back({0, 1, rel(small.pair(0, 1), "fi >")});  // repeated: intersected
  Network out = big;
  const Relation* storage = out.relations.data();
  make_dense(small, out);
  EXPECT_EQ(out.relations.data(), storage);
  expect_same(make_dense(small), out);
  EXPECT_EQ(out.at(0, 1), rel_at(out, 0, 1, "fi"));
  EXPECT_EQ(out.at(0, 3), Relation::universal(out.pair(0, 3)));
  EXPECT_EQ(check_invariants(out), "");
}

TEST(IoLists, GqrErrorsAreTheSameAsTheDenseReaders) {
  std::istringstream a("2 #x\n0 5 ( < )\n.\n"), b("2 #x\n0 5 ( < )\n.\n");
  const ListReadResult lists = read_gqr_lists(a, "<memory>");
  const ReadResult dense = read_gqr(b, "<memory>");
  ASSERT_FALSE(lists.ok());
  EXPECT_EQ(lists.error.describe(), dense.error.describe());
  EXPECT_TRUE(lists.networks.empty());
  EXPECT_EQ(lists.error.line, 2);
}

}  // namespace
}  // namespace coba::temporal
