// coba sim: the disaster-response simulation of the paper's §5 (docs/sim.md).
#include <cmath>
#include <fmt/format.h>
#include <iostream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "coba/atomic_file.hpp"
#include "coba/commands.hpp"
#include "coba/io/number.hpp"
#include "coba/options.hpp"
#include "coba/sim_config_input.hpp"
#include "coba/sim/config.hpp"
#include "coba/sim/simulation.hpp"
#include "coba/sim/sweep.hpp"

namespace coba::apps {
namespace {

struct SimCommandOptions {
  std::string config;  ///< empty: Table 1's defaults
  std::optional<std::uint64_t> seed;
  std::optional<std::int64_t> steps;
  std::optional<std::string> approach;
  std::string trace;
  int runs = 1;
  unsigned jobs = 0;
  bool json = false;
};

/// A statistic as JSON: counters as integers, the rest (means) as doubles,
/// which nlohmann writes with every digit needed to read them back.
nlohmann::json stat_json(double value) {
  // The range first: casting a double outside int64's range (or NaN) is undefined.
  if (std::abs(value) < 0x1.0p53 && value == std::trunc(value)) return static_cast<std::int64_t>(value);
  return value;
}

nlohmann::json run_json(const sim::RunResult& result) {
  nlohmann::json stats = nlohmann::json::object();
  for (const auto& [name, value] : sim::stat_items(result)) stats[name] = stat_json(value);
  return stats;
}

int run_sim(const SimCommandOptions& opt) {
  OpenedOutputs outputs = open_outputs({opt.config}, {opt.trace});
  if (!outputs.ok()) {
    std::cerr << "coba sim: " << outputs.error << '\n';
    return kExitBadInput;
  }
  std::optional<sim::SimConfig> loaded = load_sim_config(opt.config, "coba sim");
  if (!loaded) return kExitBadInput;
  sim::SimConfig& config = *loaded;
  if (opt.seed) config.seed = *opt.seed;
  if (opt.steps) config.steps = *opt.steps;
  if (opt.approach && !sim::parse_approach(*opt.approach, config.approach)) {
    std::cerr << "coba sim: --approach: expected coba, traderbots or cobos, not \"" << *opt.approach << "\"\n";
    return kExitBadInput;
  }
  if (const auto problems = sim::validate(config); !problems.empty()) {
    const std::string source = opt.config.empty() ? std::string("the default config") : opt.config;
    for (const model::Problem& p : problems) std::cerr << "coba sim: " << source << ": at " << p.describe() << '\n';
    return kExitBadInput;
  }
  if (!opt.trace.empty() && opt.runs > 1) {
    std::cerr << "coba sim: --trace records one run; drop it or use --runs 1\n";
    return kExitBadInput;
  }
  const char* approach = sim::to_string(config.approach);

  if (opt.runs == 1) {
    const sim::RunResult result =
        sim::run_simulation(config, {.seed = config.seed, .steps = config.steps, .trace = !opt.trace.empty()});
    if (opt.json) {
      std::cout << nlohmann::json{{"approach", approach}, {"seed", result.seed}, {"stats", run_json(result)}}.dump() << '\n';
    } else {
      std::cout << "approach: " << approach << "\nseed: " << result.seed << '\n';
      for (const auto& [name, value] : sim::stat_items(result)) std::cout << name << ": " << io::human_number(value) << '\n';
    }
    if (outputs.files[0] != nullptr &&
        !finish_output(*outputs.files[0], [&](std::ostream& o) { sim::write_trace(o, result.trace, config); })) {
      return kExitBadInput;
    }
    return kExitOk;
  }

  // Runs k = 0..runs-1 use seeds seed + k, each printed as it ends (in
  // order); then mean and sample standard deviation per statistic, kept
  // running so that nothing grows with the number of runs.
  const auto runs = static_cast<std::size_t>(opt.runs);
  if (!opt.json) std::cout << "approach: " << approach << "\nruns: " << opt.runs << '\n' << std::flush;
  std::vector<std::string> names;
  std::vector<sim::RunningSummary> summaries;
  sim::run_each(
      config, runs, [&](std::size_t k) { return config.seed + static_cast<std::uint64_t>(k); }, config.steps, opt.jobs,
      [&](std::size_t k, const sim::RunResult& r) {
        const auto items = sim::stat_items(r);
        if (names.empty()) {
          for (const auto& item : items) names.push_back(item.first);
          summaries.resize(items.size());
        }
        for (std::size_t s = 0; s < items.size(); ++s) summaries[s].add(items[s].second);
        if (opt.json) {
          std::cout << nlohmann::json{{"run", k}, {"seed", r.seed}, {"approach", approach}, {"stats", run_json(r)}}.dump() << '\n';
        } else {
          std::cout << fmt::format("run: {}/{} seed: {} nct: {} nft: {} sites_issued: {}\n", k + 1, runs, r.seed, io::human_number(r.stats.nct), io::human_number(r.stats.nft),
                                   r.stats.sites_issued);
        }
        std::cout << std::flush;
      });
  nlohmann::json mean = nlohmann::json::object(), stddev = nlohmann::json::object();
  for (std::size_t s = 0; s < names.size(); ++s) {
    const sim::Summary summary = summaries[s].summary();
    if (opt.json) {
      mean[names[s]] = summary.mean;
      stddev[names[s]] = summary.stddev;
    } else {
      std::cout << names[s] << "_mean: " << io::human_number(summary.mean) << '\n';
      std::cout << names[s] << "_stddev: " << io::human_number(summary.stddev) << '\n';
    }
  }
  if (opt.json) {
    std::cout << nlohmann::json{{"approach", approach}, {"runs", runs}, {"first_seed", config.seed}, {"mean", mean}, {"stddev", stddev}}.dump()
              << '\n';
  }
  return kExitOk;
}

}  // namespace

void add_sim_commands(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<SimCommandOptions>();
  CLI::App* cmd = app.add_subcommand("sim", "Run the disaster-response simulation (paper §5; docs/sim.md); prints NCT, NFT and statistics");
  cmd->add_option("--config", opt->config, "Config file (JSON, docs/sim.md; data/paper/table1.json holds Table 1; -: standard input); default: Table 1");
  cmd->add_option("--seed", opt->seed, "Seed (overrides the config's run.seed)");
  cmd->add_option("--steps", opt->steps, fmt::format("Time steps, at most {} (overrides run.steps)", sim::kMaxSteps))
      ->check(between(0, static_cast<double>(sim::kMaxSteps)));
  cmd->add_option("--approach", opt->approach, "coba, traderbots or cobos (overrides run.approach)");
  cmd->add_option("--trace", opt->trace, "Write the event log (JSON lines) here");
  cmd->add_option("--runs", opt->runs,
                  fmt::format("Independent runs, at most {}, seeds seed, seed+1, ...; prints each run as it ends, then mean and standard "
                              "deviation",
                              sim::kMaxRuns))
      ->check(between(1, sim::kMaxRuns))
      ->capture_default_str();
  cmd->add_option("--jobs", opt->jobs, "Threads for --runs (0: one per core)")->capture_default_str();
  cmd->add_flag("--json", opt->json,
                "Print JSON instead: one object for one run; with --runs one line per run, then one with the means and deviations");
  cmd->callback([opt, &exit_code] { exit_code = run_sim(*opt); });
}

}  // namespace coba::apps
