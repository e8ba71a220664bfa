// coba sim: the disaster-response simulation of the paper's §5 (docs/sim.md).
#include <cmath>
#include <fmt/format.h>
#include <iostream>
#include <memory>
#include <optional>

#include "coba/atomic_file.hpp"
#include "coba/commands.hpp"
#include "coba/options.hpp"
#include "coba/sim_config_input.hpp"
#include "coba/sim/config.hpp"
#include "coba/sim/simulation.hpp"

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
};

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
    for (const model::Problem& p : problems) std::cerr << "coba sim: " << p.describe() << '\n';
    return kExitBadInput;
  }
  if (!opt.trace.empty() && opt.runs > 1) {
    std::cerr << "coba sim: --trace records one run; drop it or use --runs 1\n";
    return kExitBadInput;
  }

  std::cout << "approach: " << sim::to_string(config.approach) << '\n';
  if (opt.runs == 1) {
    const sim::RunResult result =
        sim::run_simulation(config, {.seed = config.seed, .steps = config.steps, .trace = !opt.trace.empty()});
    for (const auto& [name, value] : sim::stat_items(result)) std::cout << name << ": " << fmt::format("{}", value) << '\n';
    if (outputs.files[0] != nullptr &&
        !finish_output(*outputs.files[0], [&](std::ostream& o) { sim::write_trace(o, result.trace, config); })) {
      return kExitBadInput;
    }
    return kExitOk;
  }
  // Runs k = 0..runs-1 use seeds seed + k; mean and sample standard deviation per statistic.
  std::vector<std::uint64_t> seeds;
  for (int k = 0; k < opt.runs; ++k) seeds.push_back(config.seed + static_cast<std::uint64_t>(k));
  const std::vector<sim::RunResult> results = sim::run_many(config, seeds, config.steps, opt.jobs);
  std::cout << "runs: " << opt.runs << '\n';
  const auto names = sim::stat_items(results[0]);
  for (std::size_t s = 0; s < names.size(); ++s) {
    if (names[s].first == "seed") continue;
    double mean = 0.0, sq = 0.0;
    for (const auto& r : results) mean += sim::stat_items(r)[s].second;
    mean /= opt.runs;
    for (const auto& r : results) sq += std::pow(sim::stat_items(r)[s].second - mean, 2);
    std::cout << names[s].first << "_mean: " << fmt::format("{}", mean) << '\n';
    std::cout << names[s].first << "_stddev: " << fmt::format("{}", std::sqrt(sq / (opt.runs - 1))) << '\n';
  }
  return kExitOk;
}

}  // namespace

void add_sim_commands(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<SimCommandOptions>();
  CLI::App* cmd = app.add_subcommand("sim", "Run the disaster-response simulation (paper §5; docs/sim.md); prints NCT, NFT and statistics");
  cmd->add_option("--config", opt->config, "Config file (JSON, docs/sim.md; data/paper/table1.json holds Table 1; -: standard input); default: Table 1");
  cmd->add_option("--seed", opt->seed, "Seed (overrides the config's run.seed)");
  cmd->add_option("--steps", opt->steps, "Time steps (overrides run.steps)")->check(at_least(0));
  cmd->add_option("--approach", opt->approach, "coba, traderbots or cobos (overrides run.approach)");
  cmd->add_option("--trace", opt->trace, "Write the event log (JSON lines) here");
  cmd->add_option("--runs", opt->runs, "Independent runs, seeds seed, seed+1, ...; prints mean and standard deviation")
      ->check(at_least(1))
      ->capture_default_str();
  cmd->add_option("--jobs", opt->jobs, "Threads for --runs (0: one per core)")->capture_default_str();
  cmd->callback([opt, &exit_code] { exit_code = run_sim(*opt); });
}

}  // namespace coba::apps
