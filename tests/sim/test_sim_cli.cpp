// `coba sim` as a user runs it: the table, the statistics (--stats) and the
// JSON it prints, the replay command, config errors with their path and exit
// code 2, the trace file, --runs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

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

TEST(SimCli, StatsPrintsEveryStatistic) {
  const CommandRun r = run("--config " + kTable1 + " --steps 3000 --seed 4 --approach cobos --stats");
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* line : {"approach: cobos\n", "seed: 4\n", "steps: 3000\n", "nct: ", "nft: ", "sites_open: ", "sites_issued: ", "auctions: ",
                           "busy_bids: 0\n", "messages_lost: "}) {
    EXPECT_TRUE(contains(r.output, line)) << line << "\n" << r.output;
  }
  EXPECT_EQ(line_value(r.output, "replay"), "coba sim --seed 4 --steps 3000 --approach cobos --config " + kTable1);
  // The same seed prints the same numbers.
  EXPECT_EQ(run("--config " + kTable1 + " --steps 3000 --seed 4 --approach cobos --stats").output, r.output);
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
  const CommandRun r = run("--steps 1500 --runs 3 --jobs 2 --stats");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(contains(r.output, "runs: 3\n")) << r.output;
  EXPECT_TRUE(contains(r.output, "nct_mean: ")) << r.output;
  EXPECT_TRUE(contains(r.output, "nft_stddev: ")) << r.output;
  EXPECT_EQ(run("--steps 10 --runs 2 --trace x.jsonl").code, 2);
}

TEST(SimCli, ManyRunsPrintEachRunAsItEnds) {
  // One line per run, in seed order, before the summary: nothing waits for
  // all runs (a million runs once grew to gigabytes with nothing shown).
  const CommandRun r = run("--steps 1500 --seed 7 --runs 4 --jobs 2 --stats");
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
  const CommandRun second = run("--steps 1500 --seed 8 --stats");
  EXPECT_EQ(line_value(second.output, "nct"), std::to_string(static_cast<int>(nct[1])));
}

TEST(SimCli, SeedsPrintAsIntegers) {
  // Once "seed: 1.2345678901234568e+16", which replays another seed.
  const CommandRun r = run("--steps 10 --seed 12345678901234567 --stats");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(contains(r.output, "seed: 12345678901234567\n")) << r.output;
  const CommandRun table = run("--steps 10 --seed 12345678901234567");
  EXPECT_TRUE(contains(table.output, " 12345678901234567\n")) << table.output;
  EXPECT_TRUE(contains(table.output, "--seed 12345678901234567 ")) << table.output;
  const CommandRun many_table = run("--steps 10 --seed 12345678901234567 --runs 2");
  EXPECT_TRUE(contains(many_table.output, " 12345678901234568 ")) << many_table.output;
  const CommandRun many = run("--steps 10 --seed 12345678901234567 --runs 2 --stats");
  ASSERT_EQ(many.code, 0) << many.err;
  EXPECT_TRUE(contains(many.output, " seed: 12345678901234568 ")) << many.output;
  EXPECT_FALSE(contains(many.output, "seed_mean")) << many.output;
}

TEST(SimCli, JsonGivesTheRunsFiguresAtFullPrecision) {
  const CommandRun text = run("--config " + kTable1 + " --steps 3000 --seed 12345678901234567 --stats");
  const CommandRun r = run("--config " + kTable1 + " --steps 3000 --seed 12345678901234567 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json doc = nlohmann::json::parse(r.output);
  EXPECT_EQ(doc.at("approach"), "coba");
  EXPECT_EQ(doc.at("seed").get<std::uint64_t>(), 12345678901234567ULL);
  const nlohmann::json& stats = doc.at("stats");
  EXPECT_TRUE(stats.at("nct").is_number_integer());
  EXPECT_EQ(stats.at("nct").get<std::int64_t>(), std::stoll(line_value(text.output, "nct")));
  // The text rounds for reading (io::human_number: six significant digits).
  const double full = stats.at("mean_subnetworks").get<double>();
  EXPECT_NEAR(full, std::stod(line_value(text.output, "mean_subnetworks")), 5e-6 * std::max(1.0, full));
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

/// A scenario whose short runs have completed, failed and open sites: many
/// sites, short deadlines.
std::string busy_config() {
  const auto path = scratch() / "busy.json";
  std::ofstream(path) << R"({"format": "coba-sim-config 1", "arrivals": {"lambda": 40, "period": 1000}, "site": {"deadline": 700}})";
  return path.string();
}

/// The figures of a run object or a summary's means that every run object holds.
void expect_run_object(const nlohmann::json& one, const std::string& approach) {
  EXPECT_EQ(one.at("type"), "run");
  EXPECT_EQ(one.at("approach"), approach);
  EXPECT_TRUE(one.at("seed").is_number_unsigned()) << one;
  for (const char* name : {"steps", "sites_issued", "nct", "nft", "open", "auctions", "candidate_absent", "indirect_awards", "busy_bids"}) {
    EXPECT_TRUE(one.at(name).is_number_integer()) << name << " " << one;
  }
  const auto at = [&](const char* name) { return one.at(name).get<std::int64_t>(); };
  // Accounting: every site issued is completed, failed or still open.
  EXPECT_EQ(at("nct") + at("nft") + at("open"), at("sites_issued")) << one;
  if (at("sites_issued") > 0) {
    EXPECT_DOUBLE_EQ(one.at("success_pct").get<double>(), 100.0 * static_cast<double>(at("nct")) / static_cast<double>(at("sites_issued")));
  } else {
    EXPECT_TRUE(one.at("success_pct").is_null()) << one;
  }
  // The headline repeats the statistics under their names.
  const nlohmann::json& stats = one.at("stats");
  EXPECT_EQ(stats.at("sites_open"), one.at("open"));
  EXPECT_EQ(stats.at("auctions_candidate_absent"), one.at("candidate_absent"));
  for (const char* name : {"steps", "sites_issued", "nct", "nft", "mean_subnetworks", "auctions", "indirect_awards", "busy_bids"}) {
    EXPECT_EQ(stats.at(name), one.at(name)) << name;
  }
}

TEST(SimCli, JsonAccountsForEverySite) {
  const std::string config = busy_config();
  std::int64_t open = 0, failed = 0, busy_bids = 0;
  for (const char* approach : {"coba", "traderbots", "cobos"}) {
    const CommandRun r = run("--config " + config + " --steps 4000 --seed 5 --json --approach " + approach);
    ASSERT_EQ(r.code, 0) << r.err;
    ASSERT_EQ(lines_of(r.output).size(), 1U) << r.output;
    const nlohmann::json one = nlohmann::json::parse(r.output);
    expect_run_object(one, approach);
    EXPECT_FALSE(one.contains("run"));
    open += one.at("open").get<std::int64_t>();
    failed += one.at("nft").get<std::int64_t>();
    busy_bids += one.at("busy_bids").get<std::int64_t>();
  }
  EXPECT_GT(open, 0);  // the scenario tests what it means to
  EXPECT_GT(failed, 0);
  EXPECT_GT(busy_bids, 0);  // a crowded scenario: busy robots bid (readings A4–A6)

  // --runs: JSON lines, a run object per line (with its index) and a summary.
  const CommandRun many = run("--config " + config + " --steps 2500 --seed 3 --runs 3 --jobs 2 --json --approach cobos");
  ASSERT_EQ(many.code, 0) << many.err;
  const std::vector<std::string> lines = lines_of(many.output);
  ASSERT_EQ(lines.size(), 4U) << many.output;
  double open_sum = 0, success_sum = 0;
  for (std::size_t k = 0; k < 3; ++k) {
    const nlohmann::json one = nlohmann::json::parse(lines[k]);
    expect_run_object(one, "cobos");
    EXPECT_EQ(one.at("run"), k);
    EXPECT_EQ(one.at("seed"), 3 + k);
    open_sum += one.at("open").get<double>();
    success_sum += one.at("success_pct").get<double>();
    // Each run is the single run of its seed.
    nlohmann::json single = nlohmann::json::parse(run("--config " + config + " --steps 2500 --json --approach cobos --seed " + std::to_string(3 + k)).output);
    single["run"] = k;
    EXPECT_EQ(single, one);
  }
  const nlohmann::json summary = nlohmann::json::parse(lines[3]);
  EXPECT_EQ(summary.at("type"), "summary");
  EXPECT_EQ(summary.at("runs"), 3);
  EXPECT_EQ(summary.at("first_seed"), 3);
  EXPECT_EQ(summary.at("steps"), 2500);
  EXPECT_EQ(summary.at("success_pct_runs"), 3);
  EXPECT_DOUBLE_EQ(summary.at("mean").at("open").get<double>(), open_sum / 3);
  EXPECT_DOUBLE_EQ(summary.at("mean").at("success_pct").get<double>(), success_sum / 3);
  for (const char* part : {"mean", "stddev", "ci95"}) {
    for (const char* name : {"nct", "nft", "open", "mean_subnetworks", "auctions", "candidate_absent", "indirect_awards", "busy_bids"}) {
      EXPECT_TRUE(summary.at(part).at(name).is_number()) << part << " " << name;
    }
  }
  EXPECT_TRUE(summary.at("stats").at("mean").contains("messages_lost"));
  EXPECT_TRUE(summary.at("stats").at("stddev").contains("sites_open"));

  // No site issued: success_pct is null, in a run and in the summary.
  const CommandRun none = run("--steps 5 --runs 2 --json");
  const nlohmann::json first = nlohmann::json::parse(lines_of(none.output).at(0));
  EXPECT_TRUE(first.at("success_pct").is_null());
  const nlohmann::json empty = nlohmann::json::parse(lines_of(none.output).at(2));
  EXPECT_TRUE(empty.at("mean").at("success_pct").is_null());
  EXPECT_EQ(empty.at("success_pct_runs"), 0);
}

TEST(SimCli, TheTableShowsTheHeadlineFiguresAligned) {
  const std::string config = busy_config();
  const std::string args = "--config " + config + " --steps 4000 --seed 5 --approach traderbots";
  const CommandRun r = run(args);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json doc = nlohmann::json::parse(run(args + " --json").output);
  const std::vector<std::string> lines = lines_of(r.output);
  ASSERT_EQ(lines.size(), 14U) << r.output;  // 12 rows, a blank line, the replay command
  const std::size_t column = lines[0].find("traderbots");
  ASSERT_NE(column, std::string::npos) << r.output;
  /// The value of the row `name`, checking that it starts in the table's column.
  const auto row = [&](const std::string& name) -> std::string {
    for (const std::string& line : lines) {
      if (line.rfind(name + " ", 0) == 0) {
        EXPECT_EQ(line.find_first_not_of(' ', name.size()), column) << line;
        return line.substr(column);
      }
    }
    ADD_FAILURE() << "no row " << name << "\n" << r.output;
    return "";
  };
  const auto integer = [&](const char* name) { return std::to_string(doc.at(name).get<std::int64_t>()); };
  EXPECT_EQ(row("approach"), "traderbots");
  EXPECT_EQ(row("seed"), "5");
  EXPECT_EQ(row("steps"), "4000");
  EXPECT_EQ(row("sites issued"), integer("sites_issued"));
  EXPECT_EQ(row("NCT (completed)"), integer("nct"));
  EXPECT_EQ(row("NFT (failed)"), integer("nft"));
  EXPECT_EQ(row("open at the end"), integer("open"));
  EXPECT_NEAR(std::stod(row("success %")), doc.at("success_pct").get<double>(), 0.005);
  EXPECT_NEAR(std::stod(row("mean sub-networks")), doc.at("mean_subnetworks").get<double>(), 0.005);
  EXPECT_EQ(row("auctions"), integer("auctions"));
  EXPECT_EQ(row("candidate-absent"), integer("candidate_absent"));
  EXPECT_EQ(row("indirect awards"), integer("indirect_awards"));
  EXPECT_EQ(lines[12], "");
  EXPECT_EQ(lines[13], "replay: coba sim --seed 5 --steps 4000 --approach traderbots --config " + config);

  // --runs: a header, a row per run, mean, sd and ci95, the replay command.
  const CommandRun many = run("--config " + config + " --steps 2500 --seed 3 --runs 3 --jobs 2");
  ASSERT_EQ(many.code, 0) << many.err;
  const std::vector<std::string> rows = lines_of(many.output);
  ASSERT_EQ(rows.size(), 10U) << many.output;
  EXPECT_EQ(rows[0], "approach coba, 3 runs of 2500 steps, seeds 3 to 5");
  EXPECT_EQ(rows[1].rfind("run   seed", 0), 0U) << rows[1];
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(rows[2 + k].rfind(std::to_string(k + 1) + "/3   " + std::to_string(3 + k) + " ", 0), 0U) << rows[2 + k];
    EXPECT_EQ(rows[2 + k].size(), rows[1].size()) << rows[2 + k];
  }
  EXPECT_EQ(rows[5].rfind("mean ", 0), 0U);
  EXPECT_EQ(rows[6].rfind("sd ", 0), 0U);
  EXPECT_EQ(rows[7].rfind("ci95 ", 0), 0U);
  EXPECT_EQ(rows[9], "replay a run: coba sim --seed SEED --steps 2500 --approach coba --config " + config + " (SEED from its row)");
}

TEST(SimCli, TheReplayLineReproducesTheRun) {
  const std::string config = busy_config();
  const CommandRun r = run("--config " + config + " --steps 3000 --seed 9 --approach cobos");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string replay = line_value(r.output, "replay");
  ASSERT_EQ(replay.rfind("coba sim ", 0), 0U) << r.output;
  // The command as printed, run by this build's coba: the same output.
  EXPECT_EQ(run(replay.substr(std::string("coba sim ").size())).output, r.output);
  // A run of --runs, replayed with its row's seed, gives that row's numbers.
  const std::vector<std::string> many = lines_of(run("--config " + config + " --steps 3000 --seed 8 --runs 2 --approach cobos --json").output);
  ASSERT_EQ(many.size(), 3U);
  nlohmann::json second = nlohmann::json::parse(many[1]);
  second.erase("run");
  EXPECT_EQ(nlohmann::json::parse(run(replay.substr(std::string("coba sim ").size()) + " --json").output), second);
}

TEST(SimCli, ReplayQuotesAConfigPathTheShellWouldSplit) {
  const auto dir = scratch() / "a dir";
  std::filesystem::create_directories(dir);
  const auto path = dir / "it's.json";
  std::filesystem::copy_file(kTable1, path, std::filesystem::copy_options::overwrite_existing);
  const CommandRun r = coba::testing::run_command(std::string(COBA_EXE) + " sim --steps 10 --seed 2 --config '" +
                                                      std::string(dir.string()) + "/it'\\''s.json'",
                                                  coba::testing::Stderr::Separate);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(line_value(r.output, "replay"), "coba sim --seed 2 --steps 10 --approach coba --config '" + dir.string() + "/it'\\''s.json'");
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
