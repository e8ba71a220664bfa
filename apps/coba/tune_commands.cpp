// coba tune: fits the acquaintance parameters (μ₁, σ₁, τ) of a scenario that
// maximise CoBA's NCT − NFT (docs/sim.md; the paper's future work, §5.1).
#include <fmt/format.h>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "coba/atomic_file.hpp"
#include "coba/commands.hpp"
#include "coba/io/number.hpp"
#include "coba/options.hpp"
#include "coba/sim/tune.hpp"
#include "coba/sim_config_input.hpp"

namespace coba::apps {
namespace {

struct TuneCommandOptions {
  std::string config;
  int runs = sim::TuneOptions{}.runs;
  std::optional<std::int64_t> steps;   ///< default: the config's run.steps
  std::optional<std::uint64_t> seed;   ///< default: the config's run.seed
  int evaluations = sim::TuneOptions{}.max_evaluations;
  std::string algorithm = sim::to_string(sim::TuneOptions{}.algorithm);
  unsigned jobs = 0;
  std::string out;  ///< the config with the tuned parameters
  std::string csv;  ///< every evaluation
  std::vector<double> mu1_bounds, sigma1_bounds, tau_bounds;  ///< empty or {lower, upper}
  bool json = false;
};

nlohmann::json params_json(const sim::AcquaintanceConfig& p) { return {{"mu1", p.mu1}, {"sigma1", p.sigma1}, {"tau", p.tau}}; }

/// The result as one JSON object; nlohmann writes every double with the
/// digits that read back to it.
nlohmann::json result_json(const sim::TuneResult& result, const sim::TuneOptions& options, const sim::SimConfig& config) {
  return {{"status", sim::to_string(result.status)},
          {"algorithm", sim::to_string(options.algorithm)},
          {"runs_per_evaluation", options.runs},
          {"seed", options.seed},
          {"steps", options.steps},
          {"start", params_json(config.acquaintance)},
          {"start_objective", result.start_objective},
          {"start_standard_error", result.start_standard_error},
          {"best", params_json(result.best)},
          {"best_objective", result.best_objective},
          {"best_standard_error", result.best_standard_error},
          {"gain", result.best_objective - result.start_objective},
          {"gain_standard_error", result.gain_standard_error},
          {"stats",
           {{"evaluations", result.stats.evaluations},
            {"memo_hits", result.stats.memo_hits},
            {"simulated_runs", result.stats.simulated_runs},
            {"seconds", result.stats.seconds},
            {"nlopt_result", result.stats.nlopt_result}}}};
}

/// Shortest round-trip digits: the printed best is exactly what --out writes.
std::string params_text(const sim::AcquaintanceConfig& p) {
  return fmt::format("mu1 {} sigma1 {} tau {}", io::human_number(p.mu1), io::human_number(p.sigma1), io::human_number(p.tau));
}

std::string evaluations_csv(const std::vector<sim::TuneEvaluation>& evaluations) {
  // open_mean last: columns are only added at the end.
  std::string csv = "evaluation,mu1,sigma1,tau,nct_mean,nft_mean,objective,standard_error,open_mean\n";
  for (std::size_t k = 0; k < evaluations.size(); ++k) {
    const sim::TuneEvaluation& e = evaluations[k];
    csv += fmt::format("{},{},{},{},{},{},{},{},{}\n", k, e.params.mu1, e.params.sigma1, e.params.tau, e.nct_mean, e.nft_mean, e.objective,
                       e.standard_error, e.open_mean);
  }
  return csv;
}

int run_tune(const TuneCommandOptions& opt) {
  // Opened now: an unwritable --out or --csv fails before the optimisation, not after it.
  OpenedOutputs outputs = open_outputs({opt.config}, {opt.out, opt.csv});
  if (!outputs.ok()) {
    std::cerr << "coba tune: " << outputs.error << '\n';
    return kExitBadInput;
  }
  std::optional<sim::SimConfig> loaded = load_sim_config(opt.config, "coba tune");
  if (!loaded) return kExitBadInput;
  const sim::SimConfig& config = *loaded;

  sim::TuneOptions options;
  options.runs = opt.runs;
  options.steps = opt.steps.value_or(config.steps);
  options.seed = opt.seed.value_or(config.seed);
  options.jobs = opt.jobs;
  options.max_evaluations = opt.evaluations;
  if (!sim::parse_tune_algorithm(opt.algorithm, options.algorithm)) {
    std::cerr << "coba tune: --algorithm: expected bobyqa, cobyla or neldermead, not \"" << opt.algorithm << "\"\n";
    return kExitBadInput;
  }
  for (const auto& [given, bounds] : {std::pair{&opt.mu1_bounds, &options.mu1}, std::pair{&opt.sigma1_bounds, &options.sigma1},
                                      std::pair{&opt.tau_bounds, &options.tau}}) {
    if (!given->empty()) *bounds = {(*given)[0], (*given)[1]};  // CLI11 insists on two values
  }
  if (const std::vector<std::string> problems = sim::check_tune_options(config, options, opt.config); !problems.empty()) {
    for (const std::string& p : problems) std::cerr << "coba tune: " << p << '\n';
    return kExitBadInput;
  }
  if (config.approach != sim::Approach::Coba) {
    std::cerr << "coba tune: the config's approach is " << sim::to_string(config.approach)
              << "; tuning CoBA's (the acquaintance network is CoBA's alone), the approach kept in --out\n";
  }

  int index = 0;
  const sim::TuneResult result = sim::tune_acquaintance(config, options, [&](const sim::TuneEvaluation& e) {
    std::cerr << fmt::format("coba tune: evaluation {}: {}: objective {:.3f} ± {:.3f} (nct {:.3f}, nft {:.3f}, open {:.3f})\n", index++,
                             params_text(e.params), e.objective, e.standard_error, e.nct_mean, e.nft_mean, e.open_mean);
  });
  if (!result.ok()) {
    std::cerr << "coba tune: " << result.message << '\n';
    return kExitInternal;  // the options were checked: what remains is ours
  }

  if (opt.json) {
    std::cout << result_json(result, options, config).dump() << '\n';
  } else {
    std::cout << "status: " << sim::to_string(result.status) << '\n'
              << "algorithm: " << sim::to_string(options.algorithm) << '\n'
              << "runs_per_evaluation: " << options.runs << '\n'
              << "seed: " << options.seed << '\n'
              << "steps: " << options.steps << '\n'
              << "start: " << params_text(config.acquaintance) << '\n'
              << "start_objective: " << io::human_number(result.start_objective) << '\n'
              << "start_standard_error: " << io::human_number(result.start_standard_error) << '\n'
              << "best: " << params_text(result.best) << '\n'
              << "best_objective: " << io::human_number(result.best_objective) << '\n'
              << "best_standard_error: " << io::human_number(result.best_standard_error) << '\n'
              << "gain: " << io::human_number(result.best_objective - result.start_objective) << '\n'
              << "gain_standard_error: " << io::human_number(result.gain_standard_error) << '\n';
    for (const auto& [name, value] : sim::stat_items(result.stats)) std::cout << name << ": " << value << '\n';
  }

  if (outputs.files[0] != nullptr) {
    sim::SimConfig tuned = config;
    tuned.acquaintance = result.best;
    if (!finish_output(*outputs.files[0], [&](std::ostream& o) { o << sim::write_config(tuned); })) return kExitBadInput;
  }
  if (outputs.files[1] != nullptr &&
      !finish_output(*outputs.files[1], [&](std::ostream& o) { o << evaluations_csv(result.evaluations); })) {
    return kExitBadInput;
  }
  return kExitOk;
}

}  // namespace

void add_tune_commands(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<TuneCommandOptions>();
  CLI::App* cmd = app.add_subcommand(
      "tune", "Fit the acquaintance parameters (mu1, sigma1, tau) that maximise CoBA's NCT - NFT for a scenario (NLopt; docs/sim.md)");
  cmd->add_option("--config", opt->config, "The scenario (JSON, docs/sim.md); its acquaintance parameters are the start point")->required();
  cmd->add_option("--runs", opt->runs,
                  fmt::format("K: runs per evaluation, at most {}, the same seeds seed, ..., seed+K-1 at every point", sim::kMaxTuneRuns))
      ->check(between(1, sim::kMaxTuneRuns))
      ->capture_default_str();
  cmd->add_option("--steps", opt->steps, fmt::format("Steps per run, at most {} (default: the config's run.steps)", sim::kMaxSteps))
      ->check(between(0, static_cast<double>(sim::kMaxSteps)));
  cmd->add_option("--seed", opt->seed, "Base seed (default: the config's run.seed)");
  cmd->add_option("--evaluations", opt->evaluations,
                  fmt::format("Parameter points simulated at most, the start point included (at most {})", sim::kMaxTuneEvaluations))
      ->check(between(1, sim::kMaxTuneEvaluations))
      ->capture_default_str();
  cmd->add_option("--algorithm", opt->algorithm, "bobyqa, cobyla or neldermead (NLopt's LN_*)")->capture_default_str();
  const sim::TuneOptions defaults;
  for (const auto& [name, target, bounds] :
       {std::tuple{"--mu1-bounds", &opt->mu1_bounds, defaults.mu1}, std::tuple{"--sigma1-bounds", &opt->sigma1_bounds, defaults.sigma1},
        std::tuple{"--tau-bounds", &opt->tau_bounds, defaults.tau}}) {
    cmd->add_option(name, *target, fmt::format("LOWER,UPPER of the search (default {:g},{:g})", bounds.lower, bounds.upper))
        ->expected(2)
        ->delimiter(',');
  }
  cmd->add_option("--jobs", opt->jobs, "Threads for the runs of an evaluation (0: one per core)")->capture_default_str();
  cmd->add_option("--out", opt->out, "Write the scenario with the best parameters here (a `coba sim --config` input)");
  cmd->add_option("--csv", opt->csv, "Write every evaluation here (CSV)");
  cmd->add_flag("--json", opt->json, "Print the result as one JSON object (full precision) instead of name: value lines");
  cmd->callback([opt, &exit_code] { exit_code = run_tune(*opt); });
}

}  // namespace coba::apps
