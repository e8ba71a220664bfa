// A sweep's figures from its runs' results (docs/reproduction.md): the list
// of every run of the requested figures with its fingerprint, each figure's
// CSV and gnuplot script (and the ablation's Markdown table), and the paired
// differences CoBA − baseline they show. Shared by `coba sweep`, `coba merge` (the
// shards of a sweep) and other front ends, so that they write the same files.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "coba/sim/sweep.hpp"

namespace coba::sim {

/// One run of a sweep of several figures. Invariant: fingerprint ==
/// run_fingerprint(figures[figure], run, steps, seed) of its sweep.
struct PlannedRun {
  std::size_t figure = 0;  ///< index into the sweep's figures
  SweepRun run;
  std::string fingerprint;
};

/// Every run of `figures`, figure by figure, each in sweep_runs() order:
/// the order a sweep's results are kept in (and split into shards by).
[[nodiscard]] std::vector<PlannedRun> plan_sweep(std::span<const Figure> figures, int runs, std::int64_t steps, std::uint64_t seed);

/// The paired difference CoBA − baseline at one point of a figure: run k of
/// CoBA against run k of the baseline (the same seed, so the same sites).
/// success_pct is 100 · NCT / sites_issued per run; a pair of which either
/// run issued no site is left out of it (so success_pct.n <= nct.n).
struct PairedDifference {
  Summary nct, nft, success_pct;
};

/// coba[k] and baseline[k] are the results of the same run index.
/// Requires coba.size() == baseline.size().
[[nodiscard]] PairedDifference paired_difference(std::span<const SweepRunResult> coba, std::span<const SweepRunResult> baseline);

/// A figure's files as text.
struct FigureFiles {
  std::string csv;     ///< one row per point and approach (mean, sd, 95 % CI of NCT and NFT, means of the rest, paired differences)
  std::string script;  ///< gnuplot: reads `csv_path`, draws the panels of docs/reproduction.md into `png_path`
  std::string markdown;  ///< the ablation's table (figure "ablation"); empty for the paper's figures
};

/// The files of figure `figure` (an index into the plan's figures) from the
/// results of the plan's runs (results[k] is plan[k]'s; runs of other
/// figures are skipped).
[[nodiscard]] FigureFiles figure_files(const Figure& f, std::size_t figure, std::span<const PlannedRun> plan,
                                       std::span<const SweepRunResult> results, const std::string& csv_path, const std::string& png_path);

/// `text` as a gnuplot string literal ('...', a quote doubled).
[[nodiscard]] std::string gnuplot_quote(const std::string& text);

}  // namespace coba::sim
