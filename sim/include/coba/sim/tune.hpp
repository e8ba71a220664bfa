// Fitting the acquaintance parameters (μ₁, σ₁, τ) of a scenario (`coba
// tune`, docs/sim.md): the paper's future work (§5.1, the discussion of
// Fig. 9). A derivative-free NLopt method maximises the mean of NCT − NFT of
// CoBA over K runs; every evaluation uses the same K seeds (common random
// numbers), so two parameter points are compared on the same site arrivals
// and the difference of their objectives is not the noise of different runs.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "coba/sim/config.hpp"

namespace coba::sim {

/// The derivative-free local methods of NLopt offered (NLopt's LN_BOBYQA,
/// LN_COBYLA, LN_NELDERMEAD).
enum class TuneAlgorithm { Bobyqa, Cobyla, NelderMead };
[[nodiscard]] const char* to_string(TuneAlgorithm algorithm);
/// Parses "bobyqa", "cobyla", "neldermead"; false on anything else.
[[nodiscard]] bool parse_tune_algorithm(const std::string& text, TuneAlgorithm& algorithm);

/// A closed interval [lower, upper] of one parameter. Invariant (checked by
/// tune()): both finite, lower < upper.
struct ParameterBounds {
  double lower = 0.0;
  double upper = 1.0;
};

/// The limits of TuneOptions (docs/sim.md "Limits"): every evaluation keeps
/// its K objectives, and K runs are held at once.
inline constexpr int kMaxTuneRuns = 10000;
inline constexpr int kMaxTuneEvaluations = 1000;

/// Invariants (tune() checks them and fails otherwise): 1 <= runs <=
/// kMaxTuneRuns; 0 <= steps <= kMaxSteps; 1 <= max_evaluations <= kMaxTuneEvaluations; 0 < initial_step <= 1; every bounds as
/// ParameterBounds says, and every point of the box passes validate():
/// mu1.lower > 0, sigma1.lower > 0, 0 < tau.lower < tau.upper < 1. The start
/// point is the scenario's own acquaintance parameters, which must lie in the
/// box. The defaults hold Table 1's (300, 20, 0.2) well inside, and reach
/// from acquaintances that expire almost at once to ones that outlive a
/// site's deadline (3000 steps) by far.
struct TuneOptions {
  int runs = 8;                ///< K: runs per evaluation, seeds seed, seed+1, …, seed+K−1
  std::uint64_t seed = 1;      ///< the base seed of the K runs
  std::int64_t steps = 100000;  ///< steps per run
  unsigned jobs = 0;           ///< threads for the K runs (0: one per core)
  int max_evaluations = 40;    ///< parameter points simulated at most, the start point included (memo hits cost none)
  TuneAlgorithm algorithm = TuneAlgorithm::Bobyqa;
  ParameterBounds mu1{20.0, 1000.0};
  ParameterBounds sigma1{1.0, 200.0};
  ParameterBounds tau{0.05, 0.95};
  /// The optimiser's first step, as a fraction of each range. Large, because
  /// the objective is piecewise constant (a discrete simulation): small steps
  /// see no change and would stop at once.
  double initial_step = 0.25;
};

/// One parameter point and what its K runs gave. Invariants: run_objectives
/// has K entries and objective is their mean == nct_mean − nft_mean;
/// standard_error >= 0 (0 when K = 1).
struct TuneEvaluation {
  AcquaintanceConfig params;
  double nct_mean = 0.0;
  double nft_mean = 0.0;
  double open_mean = 0.0;       ///< sites still open at the end (neither NCT nor NFT)
  double objective = 0.0;       ///< mean over the K runs of NCT − NFT
  double standard_error = 0.0;  ///< of that mean: sample stddev of NCT − NFT over √K
  std::vector<double> run_objectives;  ///< NCT − NFT of run k (seed base + k)
  friend bool operator==(const TuneEvaluation& a, const TuneEvaluation& b) {
    // Spelt out: AcquaintanceConfig has no operator==.
    return a.params.mu1 == b.params.mu1 && a.params.sigma1 == b.params.sigma1 && a.params.tau == b.params.tau && a.nct_mean == b.nct_mean &&
           a.nft_mean == b.nft_mean && a.open_mean == b.open_mean && a.objective == b.objective && a.standard_error == b.standard_error && a.run_objectives == b.run_objectives;
  }
};

/// Counters of one tune, printed `name: value` (stat_items).
/// Invariant: simulated_runs == evaluations × K; evaluations <= max_evaluations.
struct TuneStats {
  int evaluations = 0;            ///< distinct points simulated, the start included
  int memo_hits = 0;              ///< optimiser calls at a point already evaluated (no new runs)
  std::int64_t simulated_runs = 0;
  double seconds = 0.0;           ///< wall time
  std::string nlopt_result;       ///< NLopt's return code, e.g. "XTOL_REACHED" ("FORCED_STOP": max_evaluations reached); empty if it never ran
};

/// How a tune ended. MaxEvaluations: stopped by max_evaluations before its
/// own tolerances were met. Failed: bad options or scenario, or an error
/// while optimising (message says which); nothing else is meaningful then.
enum class TuneStatus { Converged, MaxEvaluations, Failed };
[[nodiscard]] const char* to_string(TuneStatus status);

/// Invariants unless Failed: evaluations non-empty, evaluations[0] is the
/// start point, distinct points in the order first evaluated, each within the
/// bounds; best is the first evaluation of the highest objective, so
/// best_objective >= start_objective.
struct TuneResult {
  TuneStatus status = TuneStatus::Failed;
  std::string message;  ///< why it failed; empty otherwise
  AcquaintanceConfig best;
  double best_objective = 0.0;
  double best_standard_error = 0.0;
  double start_objective = 0.0;
  double start_standard_error = 0.0;
  /// Of best_objective − start_objective, from the paired per-seed
  /// differences (common random numbers): far below either point's own
  /// standard error when the seeds, not the parameters, make most of the spread.
  double gain_standard_error = 0.0;
  std::vector<TuneEvaluation> evaluations;
  TuneStats stats;
  [[nodiscard]] bool ok() const { return status != TuneStatus::Failed; }
};

/// Everything wrong with `options` for tuning `config`, one message each
/// (empty: tune_acquaintance() will run). Includes validate(config); those
/// problems and a start point outside the bounds name `source` (the config's
/// file) and the JSON path: "<source>: at /acquaintance/mu1: ...".
[[nodiscard]] std::vector<std::string> check_tune_options(const SimConfig& config, const TuneOptions& options,
                                                          std::string_view source = "scenario");

/// Mean NCT − NFT of CoBA with `params` over seeds options.seed + k, k < K,
/// each run `options.steps` steps of `config` (its approach and acquaintance
/// ignored). Requires check_tune_options(config, options) empty and params valid.
[[nodiscard]] TuneEvaluation evaluate_acquaintance(const SimConfig& config, const AcquaintanceConfig& params, const TuneOptions& options);

/// Maximises evaluate_acquaintance over the bounds from config.acquaintance
/// (each parameter scaled to [0, 1] for the optimiser). Deterministic: the
/// same arguments give the same result but for stats.seconds. Reports
/// `on_evaluation` (if set) for each new point as it is evaluated.
[[nodiscard]] TuneResult tune_acquaintance(const SimConfig& config, const TuneOptions& options,
                                           const std::function<void(const TuneEvaluation&)>& on_evaluation = {});

/// The `name: value` lines of the stats, in a fixed order.
[[nodiscard]] std::vector<std::pair<std::string, std::string>> stat_items(const TuneStats& stats);

}  // namespace coba::sim
