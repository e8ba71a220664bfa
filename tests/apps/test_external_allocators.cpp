// The two example allocators of data/examples/allocators/ through
// `coba gap --method NAME=cmd:…` (docs/external-allocators.md): the greedy
// one is valid wherever it allocates; the broken one meets every outcome
// column, and its failures are shrunk to small regression files whose
// scripts reproduce them.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

#include "common/run_command.hpp"

namespace {

using coba::testing::CommandRun;

CommandRun shell(const std::string& command) { return coba::testing::run_command(command); }

std::string quoted(const std::string& s) { return "'" + s + "'"; }

/// The table's rows by method: column name → cell.
std::map<std::string, std::map<std::string, std::string>> table_of(const std::string& output) {
  std::istringstream in(output);
  std::vector<std::string> header;
  std::map<std::string, std::map<std::string, std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    std::istringstream words(line);
    std::vector<std::string> cells;
    for (std::string w; words >> w;) cells.push_back(w);
    if (!cells.empty() && cells[0] == "method") {
      header = cells;
    } else if (!header.empty() && cells.size() == header.size()) {
      for (std::size_t k = 1; k < cells.size(); ++k) rows[cells[0]][header[k]] = cells[k];
    }
  }
  return rows;
}

class ExampleAllocators : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!std::filesystem::exists("/usr/bin/python3")) GTEST_SKIP() << "no /usr/bin/python3";
  }
  const std::string allocators = std::string(COBA_SOURCE_DIR) + "/data/examples/allocators";
  const std::filesystem::path dir = std::filesystem::path(COBA_BINARY_DIR) / "external-allocators-test";
};

TEST_F(ExampleAllocators, EveryOutcomeIsCountedAndEveryFailureShrunk) {
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string regress = (dir / "failures").string();
  // Seeds 1..20 meet every behaviour of the broken allocator (its header):
  // hang 7, crash 2 and 8, memory 9 and 19, malformed 4, 10, 13, 18, invalid 3, 5, 6, 12, 14.
  // The greedy one reads and writes files, the broken one standard input and output.
  const std::string command =
      std::string(COBA_EXE) + " gap --count 20 --seed 1 --methods coba --jobs 2" +
      " --method " + quoted("greedy-py=cmd:/usr/bin/python3 " + allocators + "/greedy_auction.py {instance} {output}") +
      " --method " + quoted("broken=cmd:/usr/bin/python3 " + allocators + "/broken_allocator.py") +
      " --method-time-limit 2 --method-memory 512M --shrink-runs 150 --regress-dir " + regress + " --csv " +
      (dir / "study.csv").string();
  const CommandRun r = shell(command);
  ASSERT_EQ(r.code, 1) << "the broken allocator misbehaves: exit 1\n" << r.output;
  auto table = table_of(r.output);
  ASSERT_TRUE(table.count("greedy-py") && table.count("broken") && table.count("exact")) << r.output;

  // The greedy is correct: valid wherever it allocates, never below the optimum.
  for (const char* column : {"invalid", "below", "malformed", "crash", "timeout", "oom"}) {
    EXPECT_EQ(table["greedy-py"][column], "0") << column << "\n" << r.output;
  }
  EXPECT_NE(table["greedy-py"]["alloc"], "0.0%") << r.output;

  // The broken one meets each outcome (below needs a wrong reference: tests/study/ Judge).
  for (const char* column : {"invalid", "malformed", "crash", "timeout", "oom"}) {
    EXPECT_NE(table["broken"][column], "0") << column << "\n" << r.output;
  }
  EXPECT_NE(table["broken"]["alloc"], "0.0%") << "some answers are valid\n" << r.output;
  EXPECT_NE(table["broken"]["fail_ca/rc/t/lim/other"], "0/0/0/0/0") << "some are refusals\n" << r.output;
  EXPECT_NE(r.output.find("broken on seed 2: killed by SIGSEGV"), std::string::npos) << r.output;

  // Each invalid, malformed or crashing run is shrunk to a small instance,
  // beside a script that reproduces it.
  for (const int seed : {2, 3, 4, 5, 6, 8, 10, 12, 13, 14, 18}) {
    const std::filesystem::path json = std::filesystem::path(regress) / ("broken-seed" + std::to_string(seed) + ".json");
    ASSERT_TRUE(std::filesystem::exists(json)) << json << "\n" << r.output;
    ASSERT_TRUE(std::filesystem::exists(std::filesystem::path(regress) / ("broken-seed" + std::to_string(seed) + ".sh")));
    const CommandRun check = shell(std::string(COBA_EXE) + " check " + json.string());
    EXPECT_EQ(check.code, 0) << "a shrunk instance is a valid instance\n" << check.output;
  }
  for (const int seed : {7, 9, 16, 19, 20}) {
    EXPECT_FALSE(std::filesystem::exists(std::filesystem::path(regress) / ("broken-seed" + std::to_string(seed) + ".json")))
        << "timeouts, out-of-memory runs and valid answers are not bugs to shrink: " << seed;
  }
  EXPECT_TRUE(std::filesystem::is_empty(regress) == false);
  EXPECT_EQ(std::filesystem::exists(std::filesystem::path(regress) / "greedy-py-seed1.json"), false);

  // The scripts reproduce: invalid → verify exits 1; malformed → verify cannot read it (2); a crash → non-zero.
  const auto rerun = [&](int seed) {
    return shell("COBA=" + std::string(COBA_EXE) + " sh " + regress + "/broken-seed" + std::to_string(seed) + ".sh");
  };
  const CommandRun invalid = rerun(3);
  EXPECT_EQ(invalid.code, 1) << invalid.output;
  EXPECT_NE(invalid.output.find("INVALID"), std::string::npos) << invalid.output;
  EXPECT_EQ(rerun(4).code, 2);
  EXPECT_NE(rerun(2).code, 0);

  // The CSV names every outcome.
  std::ifstream csv(dir / "study.csv");
  const std::string text{std::istreambuf_iterator<char>(csv), {}};
  for (const char* outcome : {",broken,valid,", ",broken,invalid,", ",broken,malformed,", ",broken,crash,", ",broken,timeout,",
                              ",broken,oom,", ",broken,no-allocation,"}) {
    EXPECT_NE(text.find(outcome), std::string::npos) << outcome;
  }
}

}  // namespace
