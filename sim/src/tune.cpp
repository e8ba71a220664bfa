#include "coba/sim/tune.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fmt/format.h>
#include <map>
#include <nlopt.hpp>
#include <span>

#include "coba/sim/simulation.hpp"
#include "coba/sim/sweep.hpp"

namespace coba::sim {
namespace {

constexpr unsigned kDimensions = 3;  // μ₁, σ₁, τ, in this order in the optimiser's vector

std::array<ParameterBounds, kDimensions> box(const TuneOptions& o) { return {o.mu1, o.sigma1, o.tau}; }
std::array<double, kDimensions> as_array(const AcquaintanceConfig& p) { return {p.mu1, p.sigma1, p.tau}; }
constexpr std::array<const char*, kDimensions> kNames = {"mu1", "sigma1", "tau"};

/// The optimiser works in [0, 1]³: μ₁ is in the hundreds and τ below one, and
/// the methods' step and tolerances are one number for every coordinate.
AcquaintanceConfig unscale(const std::vector<double>& x, const TuneOptions& o) {
  std::array<double, kDimensions> p{};
  const auto b = box(o);
  for (unsigned i = 0; i < kDimensions; ++i) {
    // The methods stay within their bounds, but roundoff of lower + x·range may not.
    p[i] = std::clamp(b[i].lower + x[i] * (b[i].upper - b[i].lower), b[i].lower, b[i].upper);
  }
  return {p[0], p[1], p[2]};
}

std::vector<double> scale(const AcquaintanceConfig& params, const TuneOptions& o) {
  const auto b = box(o);
  const auto p = as_array(params);
  std::vector<double> x(kDimensions);
  for (unsigned i = 0; i < kDimensions; ++i) x[i] = std::clamp((p[i] - b[i].lower) / (b[i].upper - b[i].lower), 0.0, 1.0);
  return x;
}

nlopt::algorithm nlopt_algorithm(TuneAlgorithm a) {
  switch (a) {
    case TuneAlgorithm::Bobyqa: return nlopt::LN_BOBYQA;
    case TuneAlgorithm::Cobyla: return nlopt::LN_COBYLA;
    case TuneAlgorithm::NelderMead: return nlopt::LN_NELDERMEAD;
  }
  return nlopt::LN_BOBYQA;
}

/// Of the mean of `values`: their sample standard deviation over √n (0 for n < 2).
double standard_error(std::span<const double> values) {
  const Summary s = summarize(values);
  return s.n == 0 ? 0.0 : s.stddev / std::sqrt(static_cast<double>(s.n));
}

const char* result_name(nlopt::result r) { return nlopt_result_to_string(static_cast<nlopt_result>(r)); }

}  // namespace

const char* to_string(TuneAlgorithm algorithm) {
  switch (algorithm) {
    case TuneAlgorithm::Bobyqa: return "bobyqa";
    case TuneAlgorithm::Cobyla: return "cobyla";
    case TuneAlgorithm::NelderMead: return "neldermead";
  }
  return "?";
}

bool parse_tune_algorithm(const std::string& text, TuneAlgorithm& algorithm) {
  for (const TuneAlgorithm a : {TuneAlgorithm::Bobyqa, TuneAlgorithm::Cobyla, TuneAlgorithm::NelderMead}) {
    if (text == to_string(a)) {
      algorithm = a;
      return true;
    }
  }
  return false;
}

const char* to_string(TuneStatus status) {
  switch (status) {
    case TuneStatus::Converged: return "converged";
    case TuneStatus::MaxEvaluations: return "max-evaluations";
    case TuneStatus::Failed: return "failed";
  }
  return "?";
}

std::vector<std::string> check_tune_options(const SimConfig& config, const TuneOptions& options, std::string_view source) {
  std::vector<std::string> out;
  SimConfig scenario = config;  // as it will run: the expected number of sites depends on the steps
  scenario.steps = std::clamp<std::int64_t>(options.steps, 0, kMaxSteps);
  for (const model::Problem& p : validate(scenario)) out.push_back(fmt::format("{}: at {}", source, p.describe()));
  if (options.runs < 1 || options.runs > kMaxTuneRuns) out.push_back(fmt::format("runs must be in [1, {}], found {}", kMaxTuneRuns, options.runs));
  if (options.steps < 0 || options.steps > kMaxSteps) out.push_back(fmt::format("steps must be in [0, {}], found {}", kMaxSteps, options.steps));
  if (options.max_evaluations < 1 || options.max_evaluations > kMaxTuneEvaluations) {
    out.push_back(fmt::format("max evaluations must be in [1, {}], found {}", kMaxTuneEvaluations, options.max_evaluations));
  }
  if (!(options.initial_step > 0.0 && options.initial_step <= 1.0)) {
    out.push_back(fmt::format("initial step must lie in (0, 1], found {}", options.initial_step));
  }
  const auto b = box(options);
  const auto start = as_array(config.acquaintance);
  bool box_ok = true;
  for (unsigned i = 0; i < kDimensions; ++i) {
    if (!(std::isfinite(b[i].lower) && std::isfinite(b[i].upper) && b[i].lower < b[i].upper)) {
      out.push_back(fmt::format("{} bounds [{}, {}]: expected finite lower < upper", kNames[i], b[i].lower, b[i].upper));
      box_ok = false;
    } else if (!(start[i] >= b[i].lower && start[i] <= b[i].upper)) {
      out.push_back(fmt::format("{}: at /acquaintance/{}: the start point {} lies outside the bounds [{}, {}]", source, kNames[i], start[i],
                                b[i].lower, b[i].upper));
    }
  }
  if (box_ok) {
    // validate() accepts an open set, so both corners of every range must pass it.
    if (!(options.mu1.lower > 0.0)) out.push_back(fmt::format("mu1 bounds: lower must be > 0, found {}", options.mu1.lower));
    if (!(options.sigma1.lower > 0.0)) out.push_back(fmt::format("sigma1 bounds: lower must be > 0, found {}", options.sigma1.lower));
    if (!(options.tau.lower > 0.0 && options.tau.upper < 1.0)) {
      out.push_back(fmt::format("tau bounds [{}, {}]: must lie within (0, 1)", options.tau.lower, options.tau.upper));
    }
  }
  return out;
}

TuneEvaluation evaluate_acquaintance(const SimConfig& config, const AcquaintanceConfig& params, const TuneOptions& options) {
  SimConfig scenario = config;
  scenario.acquaintance = params;
  scenario.approach = Approach::Coba;  // the acquaintance network matters only to CoBA
  // Common random numbers: the same K seeds at every point.
  std::vector<std::uint64_t> seeds;
  for (int k = 0; k < options.runs; ++k) seeds.push_back(options.seed + static_cast<std::uint64_t>(k));
  const std::vector<RunResult> runs = run_many(scenario, seeds, options.steps, options.jobs);
  std::vector<double> nct, nft, open, gain;
  for (const RunResult& r : runs) {
    nct.push_back(static_cast<double>(r.stats.nct));
    nft.push_back(static_cast<double>(r.stats.nft));
    open.push_back(static_cast<double>(r.sites_open));
    gain.push_back(static_cast<double>(r.stats.nct - r.stats.nft));
  }
  return {.params = params,
          .nct_mean = summarize(nct).mean,
          .nft_mean = summarize(nft).mean,
          .open_mean = summarize(open).mean,
          .objective = summarize(gain).mean,
          .standard_error = standard_error(gain),
          .run_objectives = gain};
}

TuneResult tune_acquaintance(const SimConfig& config, const TuneOptions& options, const std::function<void(const TuneEvaluation&)>& on_evaluation) {
  TuneResult result;
  if (const std::vector<std::string> problems = check_tune_options(config, options); !problems.empty()) {
    for (const std::string& p : problems) result.message += (result.message.empty() ? "" : "\n") + p;
    return result;
  }
  const auto start_time = std::chrono::steady_clock::now();
  // Keyed by the optimiser's point, which decides the parameters; the start
  // point is evaluated at the config's own values, not at unscale(scale(·)),
  // which may differ in the last bit.
  std::map<std::vector<double>, std::size_t> memo;  // point → index into result.evaluations
  // max_evaluations bounds the points simulated, the start included: a new
  // point past it stops the optimiser (NLopt's own count would include the
  // memo hits and not the start).
  bool budget_spent = false;
  const auto evaluate = [&](const std::vector<double>& x, const AcquaintanceConfig& params) -> const TuneEvaluation& {
    if (const auto known = memo.find(x); known != memo.end()) {
      ++result.stats.memo_hits;
      return result.evaluations[known->second];
    }
    if (static_cast<int>(result.evaluations.size()) >= options.max_evaluations) {
      budget_spent = true;
      throw nlopt::forced_stop();
    }
    memo.emplace(x, result.evaluations.size());
    result.evaluations.push_back(evaluate_acquaintance(config, params, options));
    ++result.stats.evaluations;
    result.stats.simulated_runs += options.runs;
    if (on_evaluation) on_evaluation(result.evaluations.back());
    return result.evaluations.back();
  };
  std::vector<double> x0 = scale(config.acquaintance, options);
  // The start point, outside the optimiser's count. COBYLA and Nelder-Mead
  // call it first again (a memo hit); BOBYQA first moves a start closer than
  // its initial step to a bound away from it.
  evaluate(x0, config.acquaintance);

  nlopt::opt opt(nlopt_algorithm(options.algorithm), kDimensions);
  opt.set_lower_bounds(std::vector<double>(kDimensions, 0.0));
  opt.set_upper_bounds(std::vector<double>(kDimensions, 1.0));
  opt.set_initial_step(options.initial_step);
  // Only a bound on the memo hits: evaluate() counts the points.
  opt.set_maxeval(10 * options.max_evaluations + 10);
  // A thousandth of each range: below it the piecewise constant objective
  // rarely changes, and K runs per point make finer steps expensive.
  opt.set_xtol_abs(1e-3);
  std::string objective_error;
  std::function<double(const std::vector<double>&)> objective = [&](const std::vector<double>& point) {
    try {
      return evaluate(point, unscale(point, options)).objective;
    } catch (const nlopt::forced_stop&) {
      throw;
    } catch (const std::exception& e) {
      objective_error = e.what();  // NLopt would keep only "nlopt failure"
      throw nlopt::forced_stop();
    }
  };
  opt.set_max_objective(
      [](unsigned n, const double* values, double* /*gradient: derivative-free methods ask none*/, void* data) {
        return (*static_cast<std::function<double(const std::vector<double>&)>*>(data))(std::vector<double>(values, values + n));
      },
      &objective);

  double f = 0.0;
  try {
    const nlopt::result r = opt.optimize(x0, f);
    result.status = r == nlopt::MAXEVAL_REACHED ? TuneStatus::MaxEvaluations : TuneStatus::Converged;
  } catch (const nlopt::forced_stop&) {
    result.status = budget_spent ? TuneStatus::MaxEvaluations : TuneStatus::Failed;
    if (!budget_spent) result.message = objective_error.empty() ? std::string("NLopt: forced stop") : objective_error;
  } catch (const nlopt::roundoff_limited&) {
    // The trust region cannot shrink further on a piecewise constant
    // objective: as good as the optimiser gets, so converged.
    result.status = TuneStatus::Converged;
  } catch (const std::exception& e) {
    result.status = TuneStatus::Failed;
    result.message = objective_error.empty() ? std::string("NLopt: ") + e.what() : objective_error;
  }
  result.stats.nlopt_result = result_name(opt.last_optimize_result());
  result.stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();

  // The first evaluation of the highest objective: ties keep the start point.
  std::size_t best = 0;
  for (std::size_t k = 1; k < result.evaluations.size(); ++k) {
    if (result.evaluations[k].objective > result.evaluations[best].objective) best = k;
  }
  result.best = result.evaluations[best].params;
  result.best_objective = result.evaluations[best].objective;
  result.best_standard_error = result.evaluations[best].standard_error;
  result.start_objective = result.evaluations[0].objective;
  result.start_standard_error = result.evaluations[0].standard_error;
  std::vector<double> paired;
  for (int k = 0; k < options.runs; ++k) {
    const auto run = static_cast<std::size_t>(k);
    paired.push_back(result.evaluations[best].run_objectives[run] - result.evaluations[0].run_objectives[run]);
  }
  result.gain_standard_error = standard_error(paired);
  return result;
}

std::vector<std::pair<std::string, std::string>> stat_items(const TuneStats& stats) {
  return {{"evaluations", std::to_string(stats.evaluations)},
          {"memo_hits", std::to_string(stats.memo_hits)},
          {"simulated_runs", std::to_string(stats.simulated_runs)},
          {"seconds", fmt::format("{:.2f}", stats.seconds)},
          {"nlopt_result", stats.nlopt_result.empty() ? "-" : stats.nlopt_result}};
}

}  // namespace coba::sim
