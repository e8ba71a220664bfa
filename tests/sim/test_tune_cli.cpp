// `coba tune` as a user runs it: what it prints, the tuned config it writes
// (read back with the config loader), the CSV of evaluations, determinism,
// and bad input with its message and exit code 2.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "coba/sim/config.hpp"
#include "common/run_command.hpp"

namespace {

using coba::testing::CommandRun;

CommandRun run(const std::string& args) {
  return coba::testing::run_command(std::string(COBA_EXE) + " tune " + args, coba::testing::Stderr::Separate);
}

std::filesystem::path scratch() {
  auto dir = std::filesystem::path(COBA_BINARY_DIR) / "tune-cli-test";
  std::filesystem::create_directories(dir);
  return dir;
}

bool contains(const std::string& text, const std::string& needle) { return text.find(needle) != std::string::npos; }

/// The value of the line "name: value" of `text`, or "" if there is none.
std::string line_value(const std::string& text, const std::string& name) {
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(name + ": ", 0) == 0) return line.substr(name.size() + 2);
  }
  return "";
}

/// The scenario of test_tune.cpp: poor communication, a short but loaded run.
std::string scenario_file() {
  const auto path = scratch() / "poor-communication.json";
  std::ofstream(path) << R"({"format": "coba-sim-config 1", "communication": {"mu2": 60}, "arrivals": {"lambda": 40},
                            "site": {"deadline": 1500}, "run": {"steps": 3000, "seed": 11}})";
  return path.string();
}

std::string text_of(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(TuneCli, PrintsStartBestAndStatsAndWritesTheTunedConfig) {
  const auto out = scratch() / "tuned.json";
  const auto csv = scratch() / "evaluations.csv";
  std::filesystem::remove(out);
  std::filesystem::remove(csv);
  const std::string args = "--config " + scenario_file() + " --runs 3 --evaluations 8 --jobs 2";
  const CommandRun r = run(args + " --out " + out.string() + " --csv " + csv.string());
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* name : {"status", "start", "start_objective", "start_standard_error", "best", "best_objective", "best_standard_error", "gain",
                           "gain_standard_error", "evaluations", "memo_hits", "simulated_runs", "seconds", "nlopt_result"}) {
    EXPECT_NE(line_value(r.output, name), "") << name << "\n" << r.output;
  }
  EXPECT_EQ(line_value(r.output, "start"), "mu1 300 sigma1 20 tau 0.2");
  EXPECT_GE(std::stod(line_value(r.output, "best_objective")), std::stod(line_value(r.output, "start_objective")));
  EXPECT_LE(std::stoi(line_value(r.output, "evaluations")), 8);
  EXPECT_TRUE(contains(r.err, "coba tune: evaluation 0: mu1 300 sigma1 20 tau 0.2: objective ")) << r.err;

  // The tuned config loads and carries the best parameters; the rest is the scenario's.
  const coba::sim::ConfigRead tuned = coba::sim::read_config_file(out.string());
  ASSERT_TRUE(tuned.ok()) << tuned.describe();
  const coba::sim::AcquaintanceConfig& a = tuned.config.acquaintance;
  // "mu1 X sigma1 Y tau Z" for people: within half the report's resolution (1e-6); --json has every digit.
  std::istringstream best(line_value(r.output, "best"));
  std::string mu1, sigma1, tau;
  double mu1_value = 0.0, sigma1_value = 0.0, tau_value = 0.0;
  best >> mu1 >> mu1_value >> sigma1 >> sigma1_value >> tau >> tau_value;
  EXPECT_EQ(mu1 + sigma1 + tau, "mu1sigma1tau");
  EXPECT_NEAR(a.mu1, mu1_value, 5e-7);
  EXPECT_NEAR(a.sigma1, sigma1_value, 5e-7);
  EXPECT_NEAR(a.tau, tau_value, 5e-7);
  EXPECT_EQ(tuned.config.comm.mu2, 60.0);
  EXPECT_EQ(tuned.config.steps, 3000);
  EXPECT_EQ(coba::testing::run_command(std::string(COBA_EXE) + " sim --steps 50 --config " + out.string(), coba::testing::Stderr::Discarded).code, 0);

  // One CSV row per distinct point, the best among them.
  const std::string table = text_of(csv);
  std::istringstream rows(table);
  std::string header;
  std::getline(rows, header);
  EXPECT_EQ(header, "evaluation,mu1,sigma1,tau,nct_mean,nft_mean,objective,standard_error,open_mean");
  int count = 0;
  for (std::string row; std::getline(rows, row);) ++count;
  EXPECT_EQ(count * 3, std::stoi(line_value(r.output, "simulated_runs")));

  // The same command prints the same numbers (all but the wall time).
  const CommandRun again = run(args);
  ASSERT_EQ(again.code, 0) << again.err;
  for (const char* name : {"best", "best_objective", "start_objective", "gain_standard_error", "evaluations", "nlopt_result"}) {
    EXPECT_EQ(line_value(again.output, name), line_value(r.output, name)) << name;
  }
}

TEST(TuneCli, EvaluationsIsTheExactNumberOfPointsSimulated) {
  // `--evaluations 3` once simulated four points (the start was not counted).
  const CommandRun r = run("--config " + scenario_file() + " --runs 2 --steps 1500 --evaluations 3 --jobs 2");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(contains(r.err, "coba tune: evaluation 2: ")) << r.err;
  EXPECT_FALSE(contains(r.err, "coba tune: evaluation 3: ")) << r.err;
  EXPECT_EQ(line_value(r.output, "evaluations"), "3");
  EXPECT_EQ(line_value(r.output, "simulated_runs"), "6");
  EXPECT_EQ(line_value(r.output, "status"), "max-evaluations");
}

TEST(TuneCli, JsonGivesTheFittedParametersAndObjectiveAtFullPrecision) {
  const std::string args = "--config " + scenario_file() + " --runs 2 --steps 1500 --evaluations 4 --jobs 2 --seed 12345678901234567";
  const CommandRun text = run(args);
  const CommandRun r = run(args + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json doc = nlohmann::json::parse(r.output);
  EXPECT_EQ(doc.at("seed").get<std::uint64_t>(), 12345678901234567ULL);  // an integer, as in the text
  EXPECT_EQ(line_value(text.output, "seed"), "12345678901234567");
  EXPECT_EQ(doc.at("status"), line_value(text.output, "status"));
  EXPECT_EQ(doc.at("runs_per_evaluation"), 2);
  EXPECT_EQ(doc.at("start").at("mu1"), 300.0);
  // The best point and objectives are the text's, which rounds them for
  // reading (io::human_number: six significant digits); JSON has every digit.
  const nlohmann::json& best = doc.at("best");
  std::istringstream printed(line_value(text.output, "best"));  // "mu1 X sigma1 Y tau Z"
  std::string word;
  double mu1 = 0.0, sigma1 = 0.0, tau = 0.0;
  printed >> word >> mu1 >> word >> sigma1 >> word >> tau;
  const auto rounded_alike = [](double full, double shown) { return std::abs(full - shown) <= 5e-6 * std::max(1.0, std::abs(full)); };
  EXPECT_TRUE(rounded_alike(best.at("mu1").get<double>(), mu1)) << best;
  EXPECT_TRUE(rounded_alike(best.at("sigma1").get<double>(), sigma1)) << best;
  EXPECT_TRUE(rounded_alike(best.at("tau").get<double>(), tau)) << best;
  for (const char* name : {"best_objective", "start_objective", "gain", "gain_standard_error", "best_standard_error"}) {
    EXPECT_TRUE(rounded_alike(doc.at(name).get<double>(), std::stod(line_value(text.output, name)))) << name;
  }
  EXPECT_EQ(doc.at("stats").at("evaluations"), 4);
  EXPECT_EQ(doc.at("stats").at("simulated_runs"), 8);
  EXPECT_TRUE(doc.at("stats").contains("nlopt_result"));
}

TEST(TuneCli, BadInputNamesTheProblem) {
  const std::string scenario = scenario_file();
  const auto expect_error = [](const CommandRun& r, const std::string& needle) {
    EXPECT_EQ(r.code, 2) << needle;
    EXPECT_TRUE(contains(r.err, needle)) << needle << " not in: " << r.err;
    EXPECT_EQ(r.output, "");
  };
  expect_error(run("--config " + (scratch() / "none.json").string()), "none.json: cannot open: No such file or directory");
  const auto bad = scratch() / "bad.json";
  std::ofstream(bad) << R"({"format": "coba-sim-config 1", "acquaintance": {"tau": 1.5}})";
  expect_error(run("--config " + bad.string()), bad.string() + ": at /acquaintance/tau: must lie in (0, 1)");
  const auto broken = scratch() / "broken.json";
  std::ofstream(broken) << R"({"format": "coba-sim-config 1", )";
  expect_error(run("--config " + broken.string()), "broken.json");
  expect_error(run("--config " + scenario + " --mu1-bounds 500,100"), "mu1 bounds [500, 100]: expected finite lower < upper");
  expect_error(run("--config " + scenario + " --mu1-bounds 400,900"),
               "coba tune: " + scenario + ": at /acquaintance/mu1: the start point 300 lies outside the bounds [400, 900]\n");
  expect_error(run("--config " + scenario + " --tau-bounds 0.1,1"), "tau bounds [0.1, 1]: must lie within (0, 1)");
  expect_error(run("--config " + scenario + " --algorithm simplex"), "--algorithm: expected bobyqa, cobyla or neldermead");
  expect_error(run("--config " + scenario + " --runs 0"), "--runs: expected a number from 1 to 10000, got 0");
  expect_error(run("--config " + scenario + " --evaluations 0"), "--evaluations: expected a number from 1 to 1000, got 0");
  expect_error(run("--config " + scenario + " --sigma1-bounds 5"), "--sigma1-bounds");
  expect_error(run("--runs 2"), "--config is required");
}

}  // namespace
