// `coba sim` as a user runs it: the statistics it prints, config errors with
// their path and exit code 2, the trace file, --runs.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/run_command.hpp"

namespace {

using coba::testing::CommandRun;

CommandRun run(const std::string& args) {
  return coba::testing::run_command(std::string(COBA_EXE) + " sim " + args, coba::testing::Stderr::Separate);
}

std::filesystem::path scratch() {
  auto dir = std::filesystem::path(COBA_BINARY_DIR) / "sim-cli-test";
  std::filesystem::create_directories(dir);
  return dir;
}

bool contains(const std::string& text, const std::string& needle) { return text.find(needle) != std::string::npos; }

const std::string kTable1 = std::string(COBA_SOURCE_DIR) + "/data/paper/table1.json";

TEST(SimCli, PrintsNctNftAndStatistics) {
  const CommandRun r = run("--config " + kTable1 + " --steps 3000 --seed 4 --approach cobos");
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* line : {"approach: cobos\n", "seed: 4\n", "steps: 3000\n", "nct: ", "nft: ", "sites_issued: ", "auctions: "}) {
    EXPECT_TRUE(contains(r.output, line)) << line << "\n" << r.output;
  }
  // The same seed prints the same numbers.
  EXPECT_EQ(run("--config " + kTable1 + " --steps 3000 --seed 4 --approach cobos").output, r.output);
}

TEST(SimCli, ConfigErrorsNameTheFileAndPath) {
  const auto bad = scratch() / "bad.json";
  std::ofstream(bad) << R"({"format": "coba-sim-config 1", "communication": {"mu2": -3}})";
  const CommandRun r = run("--config " + bad.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "coba sim: " + bad.string() + ": at /communication/mu2: must be > 0\n");
  const CommandRun missing = run("--config " + (scratch() / "none.json").string());
  EXPECT_EQ(missing.code, 2);
  EXPECT_TRUE(contains(missing.err, "none.json: cannot open: No such file or directory")) << missing.err;
  EXPECT_EQ(run("--approach auction --steps 1").code, 2);
}

TEST(SimCli, WritesTheTraceWithItsHeader) {
  const auto path = scratch() / "trace.jsonl";
  std::filesystem::remove(path);
  const CommandRun r = run("--steps 2000 --seed 2 --trace " + path.string());
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream in(path);
  std::string header;
  ASSERT_TRUE(std::getline(in, header));
  EXPECT_TRUE(contains(header, R"("format":"coba-sim-trace 1","seed":2)")) << header;
  std::string line;
  int lines = 0;
  while (std::getline(in, line)) ++lines;
  EXPECT_GT(lines, 0);
}

TEST(SimCli, ManyRunsPrintMeanAndDeviation) {
  const CommandRun r = run("--steps 1500 --runs 3 --jobs 2");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(contains(r.output, "runs: 3\n")) << r.output;
  EXPECT_TRUE(contains(r.output, "nct_mean: ")) << r.output;
  EXPECT_TRUE(contains(r.output, "nft_stddev: ")) << r.output;
  EXPECT_EQ(run("--steps 10 --runs 2 --trace x.jsonl").code, 2);
}

}  // namespace
