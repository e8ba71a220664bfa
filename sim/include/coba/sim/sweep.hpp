// The experiments of the paper's §5.1 (Figures 5-9): one parameter varied
// over a figure's axis while Table 1 fixes the rest, every point run R times
// per approach with seeds seed, seed+1, ... (the same seeds at every point and
// for every approach: the sites of a run do not depend on the team, so the
// approaches are compared on the same arrivals). The ablation of issue 19 is
// a figure of the same kind whose points are named variants of the base
// config instead of values of one parameter. docs/reproduction.md.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "coba/sim/config.hpp"

namespace coba::sim {

/// One point of a figure's axis. Invariants: validate(config) empty;
/// config.approach is irrelevant (each approach of the figure runs it).
struct SweepPoint {
  std::string label;  ///< as the axis shows it: "20", "8/8/4", ...
  double x = 0.0;     ///< the varied value (the point's index for compositions)
  double social_entropy = 0.0;  ///< eqs. 11-12 of the point's team
  SimConfig config;
};

/// A figure: what it varies and which approaches it compares.
/// Invariants: points non-empty with distinct labels; approaches non-empty,
/// CoBA first when it is compared; name == std::to_string(number) when
/// number != 0.
struct Figure {
  int number = 0;    ///< the paper's figure number; 0 for the ablation, which is no figure of the paper
  std::string name;  ///< as `--figure` names it: "5", ..., "9", "ablation"
  std::string parameter;  ///< the axis: "n_r", "lambda", "mu2", "composition", "mu1", "variant"
  std::string title;
  std::vector<SweepPoint> points;
  std::vector<Approach> approaches;
};

/// The paper's figures `coba sweep` knows.
inline constexpr std::array<int, 5> kFigureNumbers = {5, 6, 7, 8, 9};
/// The name of the ablation figure (issue 19), the one figure not of the paper.
inline constexpr std::string_view kAblationFigure = "ablation";

/// Figure 5 (n_r in equal thirds), 6 (λ), 7 (μ₂), 8 (Table 2's compositions),
/// 9 (μ₁, CoBA only), each point `base` with the one parameter changed.
/// nullopt for another number. Requires validate(base) empty.
[[nodiscard]] std::optional<Figure> make_figure(int number, const SimConfig& base);
/// A figure by its name: "5", ..., "9" as make_figure(int), or "ablation"
/// (one point per ablation_variants() entry, all three approaches).
/// nullopt for another name. Requires validate(base) empty.
[[nodiscard]] std::optional<Figure> make_figure(std::string_view name, const SimConfig& base);

/// The stem of a figure's files and of its runs' folder: "fig5", ..., "ablation".
[[nodiscard]] std::string figure_stem(const Figure& figure);

/// A point of the ablation: the base config with some of issue 19's
/// modelling switches set to the model before issue 19 (or, for the
/// sections, to another grid), the rest of the base left as it is, so that
/// a variant stays right when the defaults change.
struct AblationVariant {
  std::string_view label;     ///< the point's label: "urgency off", ...
  std::string_view switches;  ///< what it sets, as the Markdown table shows it
  void (*apply)(SimConfig&);
};

/// The ablation's points, in order ("as read", the base unchanged, first).
[[nodiscard]] std::span<const AblationVariant> ablation_variants();

/// One run of a sweep: a point, a run index (seed = base seed + run) and an approach.
struct SweepRun {
  std::size_t point = 0;
  int run = 0;
  Approach approach = Approach::Coba;
};

/// The numbers a sweep keeps of a run.
struct SweepRunResult {
  std::int64_t nct = 0;
  std::int64_t nft = 0;
  std::int64_t sites_issued = 0;
  std::int64_t sites_discovered = 0;
  std::int64_t auctions_candidate_absent = 0;
  std::int64_t indirect_awards = 0;
  double mean_subnetworks = 0.0;
  friend bool operator==(const SweepRunResult&, const SweepRunResult&) = default;
};

/// The members of a run's result file (`coba sweep`'s DIR/figN/runs/*.json,
/// after "format" and "fingerprint"), of a sweep shard's results and of
/// Python's sweep_run(): the counts by name, then `mean_subnetworks`. The
/// one list of them: every writer and reader goes through it.
inline constexpr const char* kSweepRunFormat = "coba-sweep-run 1";
inline constexpr std::array<std::pair<const char*, std::int64_t SweepRunResult::*>, 6> kSweepRunCounts = {{
    {"nct", &SweepRunResult::nct},
    {"nft", &SweepRunResult::nft},
    {"sites_issued", &SweepRunResult::sites_issued},
    {"sites_discovered", &SweepRunResult::sites_discovered},
    {"auctions_candidate_absent", &SweepRunResult::auctions_candidate_absent},
    {"indirect_awards", &SweepRunResult::indirect_awards},
}};
inline constexpr const char* kSweepRunMean = "mean_subnetworks";  ///< the one double member

/// Runs `run` of `figure` for `steps` steps from base seed `seed`.
[[nodiscard]] SweepRunResult run_sweep_point(const Figure& figure, const SweepRun& run, std::int64_t steps, std::uint64_t seed);

/// The most runs per point and approach of a sweep (docs/sim.md "Limits"):
/// each run is a result file and a job in memory.
inline constexpr int kMaxSweepRuns = 10000;

/// Every run of a figure, point-major, then approach, then run index.
[[nodiscard]] std::vector<SweepRun> sweep_runs(const Figure& figure, int runs);

/// A stable fingerprint (FNV-1a, 64 bits, hex) of everything that decides a
/// run's result: the point's config (write_config), the approach, the steps
/// and the seed. A stored result with another fingerprint is stale.
[[nodiscard]] std::string run_fingerprint(const Figure& figure, const SweepRun& run, std::int64_t steps, std::uint64_t seed);

/// Mean, sample standard deviation and the half-width of the 95 % confidence
/// interval of the mean (Student's t with n − 1 degrees of freedom).
/// Invariants: n >= 0; stddev and ci95 are 0 when n < 2.
struct Summary {
  int n = 0;
  double mean = 0.0;
  double stddev = 0.0;
  double ci95 = 0.0;
};
[[nodiscard]] Summary summarize(std::span<const double> values);

/// summarize() one value at a time, keeping no values (Welford's running
/// mean and sum of squared deviations): for many runs streamed.
class RunningSummary {
 public:
  void add(double value);
  [[nodiscard]] Summary summary() const;

 private:
  int n_ = 0;
  double mean_ = 0.0;
  double squares_ = 0.0;  ///< sum of squared deviations from the mean
};

/// The two-sided 97.5 % quantile of Student's t with `dof` >= 1 degrees of freedom.
[[nodiscard]] double student_t975(int dof);

/// Calls work(k) for k = 0..count-1 on up to `jobs` threads (0: one per
/// core), each k exactly once; the calling thread works too. `work` must be
/// safe to call concurrently for different k. If a call throws, no further k
/// is started and the first exception is rethrown once every thread is done.
void parallel_for(std::size_t count, unsigned jobs, const std::function<void(std::size_t)>& work);

}  // namespace coba::sim
