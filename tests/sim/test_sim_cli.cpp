// `coba sim` as a user runs it: the statistics it prints, config errors with
// their path and exit code 2, the trace file, --runs.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <vector>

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

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

/// The value of the line "name: value" of `text`, or "" if there is none.
std::string line_value(const std::string& text, const std::string& name) {
  for (const std::string& line : lines_of(text)) {
    if (line.rfind(name + ": ", 0) == 0) return line.substr(name.size() + 2);
  }
  return "";
}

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

TEST(SimCli, ManyRunsPrintEachRunAsItEnds) {
  // One line per run, in seed order, before the summary: nothing waits for
  // all runs (a million runs once grew to gigabytes with nothing shown).
  const CommandRun r = run("--steps 1500 --seed 7 --runs 4 --jobs 2");
  ASSERT_EQ(r.code, 0) << r.err;
  std::vector<double> nct;
  std::size_t summary_at = 0;
  const std::vector<std::string> lines = lines_of(r.output);
  for (std::size_t k = 0; k < lines.size(); ++k) {
    if (lines[k].rfind("run: ", 0) == 0) {
      EXPECT_EQ(summary_at, 0U) << "a run line after the summary";
      const std::string head = "run: " + std::to_string(nct.size() + 1) + "/4 seed: " + std::to_string(7 + nct.size()) + " nct: ";
      ASSERT_EQ(lines[k].rfind(head, 0), 0U) << lines[k];
      nct.push_back(std::stod(lines[k].substr(head.size())));
    }
    if (lines[k].rfind("nct_mean: ", 0) == 0) summary_at = k;
  }
  ASSERT_EQ(nct.size(), 4U) << r.output;
  EXPECT_GT(summary_at, 0U);
  EXPECT_DOUBLE_EQ(std::stod(line_value(r.output, "nct_mean")), (nct[0] + nct[1] + nct[2] + nct[3]) / 4);
  // Each run is the single run of its seed.
  const CommandRun second = run("--steps 1500 --seed 8");
  EXPECT_EQ(line_value(second.output, "nct"), std::to_string(static_cast<int>(nct[1])));
}

TEST(SimCli, SeedsPrintAsIntegers) {
  // Once "seed: 1.2345678901234568e+16", which replays another seed.
  const CommandRun r = run("--steps 10 --seed 12345678901234567");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(contains(r.output, "seed: 12345678901234567\n")) << r.output;
  const CommandRun many = run("--steps 10 --seed 12345678901234567 --runs 2");
  ASSERT_EQ(many.code, 0) << many.err;
  EXPECT_TRUE(contains(many.output, " seed: 12345678901234568 ")) << many.output;
  EXPECT_FALSE(contains(many.output, "seed_mean")) << many.output;
}

TEST(SimCli, JsonGivesTheRunsFiguresAtFullPrecision) {
  const CommandRun text = run("--config " + kTable1 + " --steps 3000 --seed 12345678901234567");
  const CommandRun r = run("--config " + kTable1 + " --steps 3000 --seed 12345678901234567 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json doc = nlohmann::json::parse(r.output);
  EXPECT_EQ(doc.at("approach"), "coba");
  EXPECT_EQ(doc.at("seed").get<std::uint64_t>(), 12345678901234567ULL);
  const nlohmann::json& stats = doc.at("stats");
  EXPECT_TRUE(stats.at("nct").is_number_integer());
  EXPECT_EQ(stats.at("nct").get<std::int64_t>(), std::stoll(line_value(text.output, "nct")));
  EXPECT_EQ(stats.at("mean_subnetworks").get<double>(), std::stod(line_value(text.output, "mean_subnetworks")));
  for (const char* name : {"steps", "sites_issued", "nft", "auctions", "messages_lost"}) EXPECT_TRUE(stats.contains(name)) << name;

  // With --runs: a line per run, then the means and deviations.
  const CommandRun many = run("--steps 1500 --runs 3 --jobs 2 --json");
  ASSERT_EQ(many.code, 0) << many.err;
  const std::vector<std::string> lines = lines_of(many.output);
  ASSERT_EQ(lines.size(), 4U) << many.output;
  double nct = 0;
  for (std::size_t k = 0; k < 3; ++k) {
    const nlohmann::json one = nlohmann::json::parse(lines[k]);
    EXPECT_EQ(one.at("run").get<std::size_t>(), k);
    EXPECT_EQ(one.at("seed").get<std::uint64_t>(), 1 + k);
    nct += one.at("stats").at("nct").get<double>();
  }
  const nlohmann::json summary = nlohmann::json::parse(lines[3]);
  EXPECT_EQ(summary.at("runs"), 3);
  EXPECT_EQ(summary.at("first_seed"), 1);
  EXPECT_DOUBLE_EQ(summary.at("mean").at("nct").get<double>(), nct / 3);
  EXPECT_TRUE(summary.at("stddev").contains("nft"));
}

TEST(SimCli, SizesAndRatesBeyondTheLimitsAreRefused) {
  const auto write = [](const std::string& name, const std::string& body) {
    const auto path = scratch() / name;
    std::ofstream(path) << R"({"format": "coba-sim-config 1", )" << body << "}";
    return path.string();
  };
  // Once a hang: a Poisson draw of mean 1e304 never ended.
  const std::string rate = write("lambda.json", R"("arrivals": {"lambda": 1e308})");
  const CommandRun r = run("--config " + rate);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err.rfind("coba sim: " + rate + ": at /arrivals/lambda: lambda 1e+308 per 10000 steps is too high: at most 100 sites a step", 0), 0U)
      << r.err;
  const std::string team = write("team.json", R"("robot_types": {"TYPE1": {"count": 600}, "TYPE2": {"count": 600}})");
  const CommandRun robots = run("--config " + team);
  EXPECT_EQ(robots.code, 2);
  EXPECT_TRUE(contains(robots.err, team + ": at /robot_types: 1204 robots are too many: at most 1000")) << robots.err;
  const std::string arena = write("arena.json", R"("arena": {"width": 1e7})");
  EXPECT_TRUE(contains(run("--config " + arena).err, arena + ": at /arena/width: 10000000 is too large: at most 1e+06")) << run("--config " + arena).err;
  const std::string steps = write("steps.json", R"("run": {"steps": 2000000000})");
  EXPECT_TRUE(contains(run("--config " + steps).err, steps + ": at /run/steps: 2000000000 is too large: at most 1000000000"));
  // The expected number of sites depends on --steps too.
  const CommandRun sites = run("--steps 1000000000");
  EXPECT_EQ(sites.code, 2);
  EXPECT_TRUE(contains(sites.err, "at /arrivals/lambda: lambda 8 per 10000 steps over 1000000000 steps is about 800000 sites, too many"))
      << sites.err;
  const CommandRun runs = run("--runs 1000000000 --steps 1");
  EXPECT_EQ(runs.code, 2);
  EXPECT_TRUE(contains(runs.err, "--runs")) << runs.err;
  EXPECT_EQ(run("--steps 1000000001").code, 2);
}

}  // namespace
