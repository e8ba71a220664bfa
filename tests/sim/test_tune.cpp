// sim/tune: the option checks, one evaluation against run_simulation by hand
// (common random numbers), determinism, and what a whole tune promises: the
// start point first, every point within the bounds, the best at least the
// start and one of the evaluations.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "coba/sim/simulation.hpp"
#include "coba/sim/tune.hpp"

namespace coba::sim {
namespace {

/// Poor communication (μ₂ = 60; at 80 there are already four sub-networks
/// on average), so that indirect awards through acquaintances happen and μ₁
/// changes the outcome; a short run, with more sites (λ ×5) and a shorter
/// deadline (1500) so that some fail within it.
SimConfig poor_communication() {
  SimConfig c;
  c.comm.mu2 = 60.0;
  c.arrivals.lambda = 40.0;
  c.site.deadline = 1500.0;
  c.steps = 3000;
  c.approach = Approach::TraderBots;  // ignored: the objective is CoBA's
  return c;
}

TuneOptions short_options() {
  TuneOptions o;
  o.runs = 3;
  o.steps = 3000;
  o.seed = 11;
  o.jobs = 2;
  o.max_evaluations = 7;
  return o;
}

bool within(const AcquaintanceConfig& p, const TuneOptions& o) {
  return p.mu1 >= o.mu1.lower && p.mu1 <= o.mu1.upper && p.sigma1 >= o.sigma1.lower && p.sigma1 <= o.sigma1.upper && p.tau >= o.tau.lower &&
         p.tau <= o.tau.upper;
}

bool same_params(const AcquaintanceConfig& a, const AcquaintanceConfig& b) { return a.mu1 == b.mu1 && a.sigma1 == b.sigma1 && a.tau == b.tau; }

TEST(Tune, DefaultBoundsAreValidEverywhere) {
  const TuneOptions o;
  EXPECT_TRUE(check_tune_options(SimConfig{}, o).empty());  // Table 1's start point lies inside
  // validate() accepts an open box: every corner of the default one must pass it.
  for (const double mu1 : {o.mu1.lower, o.mu1.upper}) {
    for (const double sigma1 : {o.sigma1.lower, o.sigma1.upper}) {
      for (const double tau : {o.tau.lower, o.tau.upper}) {
        SimConfig c;
        c.acquaintance = {mu1, sigma1, tau};
        EXPECT_TRUE(validate(c).empty()) << mu1 << " " << sigma1 << " " << tau;
      }
    }
  }
}

TEST(Tune, BadOptionsFailWithAMessageAndRunNothing) {
  const SimConfig c = poor_communication();
  const auto fails_with = [&](TuneOptions o, const SimConfig& scenario, const std::string& needle) {
    const std::vector<std::string> problems = check_tune_options(scenario, o);
    EXPECT_TRUE(std::any_of(problems.begin(), problems.end(), [&](const std::string& p) { return p.find(needle) != std::string::npos; }))
        << needle << " not in " << ::testing::PrintToString(problems);
    const TuneResult r = tune_acquaintance(scenario, o);
    EXPECT_EQ(r.status, TuneStatus::Failed) << needle;
    EXPECT_NE(r.message.find(needle), std::string::npos) << r.message;
    EXPECT_TRUE(r.evaluations.empty());
    EXPECT_EQ(r.stats.simulated_runs, 0);
  };
  TuneOptions o = short_options();
  o.runs = 0;
  fails_with(o, c, "runs must be in [1, 10000], found 0");
  o = short_options();
  o.max_evaluations = 0;
  fails_with(o, c, "max evaluations must be in [1, 1000], found 0");
  o = short_options();
  o.mu1 = {500.0, 100.0};
  fails_with(o, c, "mu1 bounds [500, 100]: expected finite lower < upper");
  o = short_options();
  o.sigma1.upper = std::numeric_limits<double>::quiet_NaN();
  fails_with(o, c, "sigma1 bounds [1, nan]");
  o = short_options();
  o.mu1.lower = 0.0;
  fails_with(o, c, "mu1 bounds: lower must be > 0");
  o = short_options();
  o.tau = {0.1, 1.0};
  fails_with(o, c, "tau bounds [0.1, 1]: must lie within (0, 1)");
  o = short_options();
  o.mu1 = {400.0, 900.0};
  fails_with(o, c, "scenario: at /acquaintance/mu1: the start point 300 lies outside the bounds [400, 900]");
  SimConfig bad = c;
  bad.comm.mu2 = -1.0;
  fails_with(short_options(), bad, "scenario: at /communication/mu2: must be > 0");
}

TEST(Tune, SizesBeyondTheLimitsAreRefusedBeforeRunning) {
  const SimConfig c = poor_communication();
  const auto refused = [&](const TuneOptions& o, const std::string& needle) {
    const TuneResult r = tune_acquaintance(c, o);
    EXPECT_EQ(r.status, TuneStatus::Failed) << needle;
    EXPECT_NE(r.message.find(needle), std::string::npos) << r.message;
    EXPECT_EQ(r.stats.simulated_runs, 0);
  };
  TuneOptions o = short_options();
  o.runs = kMaxTuneRuns + 1;
  refused(o, "runs must be in [1, 10000], found 10001");
  o = short_options();
  o.max_evaluations = kMaxTuneEvaluations + 1;
  refused(o, "max evaluations must be in [1, 1000], found 1001");
  o = short_options();
  o.steps = kMaxSteps + 1;
  refused(o, "steps must be in [0, 1000000000], found 1000000001");
  // The scenario is checked with the steps it will run: λ = 40 per 10,000 steps over 10⁸ steps is 400,000 sites.
  o = short_options();
  o.steps = 100000000;
  refused(o, "scenario: at /arrivals/lambda: ");
}

/// NCT − NFT of CoBA run by hand at `params`, seeds o.seed + k.
std::vector<double> gains_by_hand(const SimConfig& c, const AcquaintanceConfig& params, const TuneOptions& o) {
  SimConfig coba = c;
  coba.acquaintance = params;
  coba.approach = Approach::Coba;
  std::vector<double> gains;
  for (int k = 0; k < o.runs; ++k) {
    const RunResult r = run_simulation(coba, {.seed = o.seed + static_cast<std::uint64_t>(k), .steps = o.steps, .trace = false});
    gains.push_back(static_cast<double>(r.stats.nct - r.stats.nft));
  }
  return gains;
}

TEST(Tune, AnEvaluationIsMeanNctMinusNftOverTheSameSeeds) {
  const SimConfig c = poor_communication();
  const TuneOptions o = short_options();
  const AcquaintanceConfig params{150.0, 35.0, 0.3};
  const TuneEvaluation e = evaluate_acquaintance(c, params, o);
  // By hand: CoBA (whatever the config says), seeds seed + k.
  SimConfig coba = c;
  coba.acquaintance = params;
  coba.approach = Approach::Coba;
  double nct = 0.0, nft = 0.0, open = 0.0;
  std::vector<double> gains;
  for (int k = 0; k < o.runs; ++k) {
    const RunResult r = run_simulation(coba, {.seed = o.seed + static_cast<std::uint64_t>(k), .steps = o.steps, .trace = false});
    nct += static_cast<double>(r.stats.nct);
    nft += static_cast<double>(r.stats.nft);
    open += static_cast<double>(r.sites_open);
    gains.push_back(static_cast<double>(r.stats.nct - r.stats.nft));
  }
  EXPECT_EQ(e.run_objectives, gains);
  EXPECT_DOUBLE_EQ(e.nct_mean, nct / o.runs);
  EXPECT_DOUBLE_EQ(e.nft_mean, nft / o.runs);
  EXPECT_DOUBLE_EQ(e.open_mean, open / o.runs);
  EXPECT_DOUBLE_EQ(e.objective, (nct - nft) / o.runs);
  double sq = 0.0;
  for (const double g : gains) sq += (g - e.objective) * (g - e.objective);
  EXPECT_NEAR(e.standard_error, std::sqrt(sq / (o.runs - 1)) / std::sqrt(static_cast<double>(o.runs)), 1e-12);
  EXPECT_TRUE(same_params(e.params, params));

  // The same point again, and on one thread: the same numbers.
  EXPECT_EQ(evaluate_acquaintance(c, params, o), e);
  TuneOptions serial = o;
  serial.jobs = 1;
  EXPECT_EQ(evaluate_acquaintance(c, params, serial), e);
}

TEST(Tune, TheScenarioIsNotFlatInMu1) {
  // Otherwise the tune tests below would pass on a constant objective.
  const SimConfig c = poor_communication();
  const TuneOptions o = short_options();
  std::set<double> objectives;
  for (const double mu1 : {20.0, 60.0, 100.0, 300.0, 1000.0}) objectives.insert(evaluate_acquaintance(c, {mu1, 20.0, 0.2}, o).objective);
  EXPECT_GT(objectives.size(), 1U);
}

TEST(Tune, TheBestIsAtLeastTheStartAndOneOfTheEvaluations) {
  const SimConfig c = poor_communication();
  for (const TuneAlgorithm a : {TuneAlgorithm::Bobyqa, TuneAlgorithm::Cobyla, TuneAlgorithm::NelderMead}) {
    TuneOptions o = short_options();
    o.algorithm = a;
    std::vector<TuneEvaluation> reported;
    const TuneResult r = tune_acquaintance(c, o, [&](const TuneEvaluation& e) { reported.push_back(e); });
    ASSERT_TRUE(r.ok()) << to_string(a) << ": " << r.message;
    ASSERT_FALSE(r.evaluations.empty());
    EXPECT_EQ(reported, r.evaluations);
    EXPECT_TRUE(same_params(r.evaluations[0].params, c.acquaintance)) << to_string(a);
    EXPECT_EQ(r.start_objective, r.evaluations[0].objective);
    EXPECT_GE(r.best_objective, r.start_objective) << to_string(a);
    const auto best = std::find_if(r.evaluations.begin(), r.evaluations.end(), [&](const TuneEvaluation& e) { return same_params(e.params, r.best); });
    ASSERT_NE(best, r.evaluations.end()) << to_string(a);
    EXPECT_EQ(best->objective, r.best_objective);
    EXPECT_EQ(best->standard_error, r.best_standard_error);
    for (const TuneEvaluation& e : r.evaluations) {
      EXPECT_TRUE(within(e.params, o)) << to_string(a) << ": " << e.params.mu1 << " " << e.params.sigma1 << " " << e.params.tau;
      EXPECT_LE(e.objective, r.best_objective);
    }
    // Memoised: each point once, K runs each; the repeats are memo hits.
    EXPECT_EQ(r.stats.simulated_runs, static_cast<std::int64_t>(r.evaluations.size()) * o.runs);
    EXPECT_EQ(r.stats.evaluations, static_cast<int>(r.evaluations.size())) << to_string(a);
    EXPECT_LE(r.stats.evaluations, o.max_evaluations);
    EXPECT_FALSE(r.stats.nlopt_result.empty());
  }
}

TEST(Tune, TheOptimiserStartsAtTheStartPointWhichIsAMemoHit) {
  // (BOBYQA instead moves a start closer than its initial step to a bound: σ₁ = 20 here.)
  TuneOptions o = short_options();
  o.algorithm = TuneAlgorithm::NelderMead;
  o.max_evaluations = 1;  // the start point alone
  const TuneResult r = tune_acquaintance(poor_communication(), o);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(r.status, TuneStatus::MaxEvaluations);
  EXPECT_EQ(r.stats.nlopt_result, "FORCED_STOP");  // stopped at its first new point
  EXPECT_EQ(r.stats.evaluations, 1);
  EXPECT_EQ(r.stats.memo_hits, 1);  // its first call was the start point again: no new runs
  EXPECT_EQ(r.evaluations.size(), 1U);
  EXPECT_EQ(r.gain_standard_error, 0.0);
}

TEST(Tune, MaxEvaluationsIsTheExactNumberOfPointsSimulated) {
  // The start point is one of them: --evaluations 3 once simulated four
  // points with BOBYQA (the start, then three of the optimiser's).
  for (const TuneAlgorithm a : {TuneAlgorithm::Bobyqa, TuneAlgorithm::Cobyla, TuneAlgorithm::NelderMead}) {
    TuneOptions o = short_options();
    o.algorithm = a;
    o.max_evaluations = 3;
    int reported = 0;
    const TuneResult r = tune_acquaintance(poor_communication(), o, [&](const TuneEvaluation&) { ++reported; });
    ASSERT_TRUE(r.ok()) << to_string(a) << ": " << r.message;
    EXPECT_EQ(r.status, TuneStatus::MaxEvaluations) << to_string(a);
    EXPECT_EQ(reported, 3) << to_string(a);
    EXPECT_EQ(r.evaluations.size(), 3U) << to_string(a);
    EXPECT_EQ(r.stats.evaluations, 3) << to_string(a);
    EXPECT_EQ(r.stats.simulated_runs, 3 * o.runs) << to_string(a);
  }
}

TEST(Tune, AWholeTuneIsDeterministic) {
  const SimConfig c = poor_communication();
  const TuneOptions o = short_options();
  const TuneResult a = tune_acquaintance(c, o);
  const TuneResult b = tune_acquaintance(c, o);
  ASSERT_TRUE(a.ok()) << a.message;
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.evaluations, b.evaluations);
  EXPECT_TRUE(same_params(a.best, b.best));
  EXPECT_EQ(a.best_objective, b.best_objective);
  EXPECT_EQ(a.gain_standard_error, b.gain_standard_error);
  EXPECT_EQ(a.stats.evaluations, b.stats.evaluations);
  EXPECT_EQ(a.stats.memo_hits, b.stats.memo_hits);
  EXPECT_EQ(a.stats.nlopt_result, b.stats.nlopt_result);
  // Common random numbers within the tune: the last point, as the first, ran the same seeds.
  EXPECT_EQ(a.evaluations.back().run_objectives, gains_by_hand(c, a.evaluations.back().params, o));
  EXPECT_EQ(a.evaluations.front().run_objectives, gains_by_hand(c, c.acquaintance, o));
  // The paired standard error of the gain, from the per-seed differences.
  const auto best = std::find_if(a.evaluations.begin(), a.evaluations.end(), [&](const TuneEvaluation& e) { return same_params(e.params, a.best); });
  std::vector<double> d;
  for (int k = 0; k < o.runs; ++k) d.push_back(best->run_objectives[static_cast<std::size_t>(k)] - a.evaluations[0].run_objectives[static_cast<std::size_t>(k)]);
  double mean = 0.0, sq = 0.0;
  for (const double v : d) mean += v / o.runs;
  for (const double v : d) sq += (v - mean) * (v - mean);
  EXPECT_NEAR(a.gain_standard_error, std::sqrt(sq / (o.runs - 1) / o.runs), 1e-12);
}

TEST(Tune, NamesRoundTrip) {
  for (const TuneAlgorithm a : {TuneAlgorithm::Bobyqa, TuneAlgorithm::Cobyla, TuneAlgorithm::NelderMead}) {
    TuneAlgorithm parsed = TuneAlgorithm::Bobyqa;
    EXPECT_TRUE(parse_tune_algorithm(to_string(a), parsed));
    EXPECT_EQ(parsed, a);
  }
  TuneAlgorithm parsed = TuneAlgorithm::Cobyla;
  EXPECT_FALSE(parse_tune_algorithm("simplex", parsed));
  EXPECT_EQ(parsed, TuneAlgorithm::Cobyla);
  const std::vector<std::pair<std::string, std::string>> items = stat_items(TuneStats{3, 1, 6, 0.5, "XTOL_REACHED"});
  ASSERT_EQ(items.size(), 5U);
  EXPECT_EQ(items[0], (std::pair<std::string, std::string>{"evaluations", "3"}));
  EXPECT_EQ(items[4], (std::pair<std::string, std::string>{"nlopt_result", "XTOL_REACHED"}));
}

}  // namespace
}  // namespace coba::sim
