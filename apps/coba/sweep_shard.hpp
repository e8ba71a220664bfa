// The pieces `coba sweep` and `coba merge` share: the figures of a sweep's
// options, its shard files ("coba-sweep-shard" version 1,
// docs/distributed.md) and writing the figures' files (CSV, gnuplot script,
// PNG) into an output folder.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "coba/sim/config.hpp"
#include "coba/sim/sweep.hpp"
#include "coba/sim/sweep_report.hpp"
#include "coba/study/shard.hpp"

namespace coba::apps {

/// Everything that decides a sweep's results, identical across its shards.
/// Invariants: figures name figures of sim::make_figure ("5", ..., "9",
/// "ablation"); runs in [1,
/// sim::kMaxSweepRuns]; base validates, base.steps == steps.
struct SweepSpec {
  std::vector<std::string> figures;
  int runs = 1;
  std::int64_t steps = 0;
  std::uint64_t seed = 0;
  sim::SimConfig base;
};

/// The figures of `spec`, or nullopt after printing why on stderr as
/// "<command>: ..." (`config_name` names the base config in messages).
[[nodiscard]] std::optional<std::vector<sim::Figure>> make_figures(const SweepSpec& spec, const std::string& config_name,
                                                                   const char* command);

/// Shard index/of of a sweep: the results of plan_sweep()'s runs
/// [range.first, range.last), in that order, with their fingerprints.
/// Invariant: results.size() == fingerprints.size() == range size.
struct SweepShard {
  int index = 1, of = 1;
  study::ShardRange range;
  SweepSpec spec;
  std::vector<sim::SweepRunResult> results;
  std::vector<std::string> fingerprints;
};

/// A run's numbers as JSON (the members of a result file and of a shard's result).
[[nodiscard]] nlohmann::json run_result_to_json(const sim::SweepRunResult& r);
[[nodiscard]] nlohmann::json sweep_shard_to_json(const SweepShard& shard);
/// The spec as JSON (shards of one sweep have equal ones).
[[nodiscard]] nlohmann::json sweep_spec_to_json(const SweepSpec& spec);

/// Invariant: exactly one of `shard` and `error` (naming the source and the JSON pointer) is set.
struct SweepShardRead {
  std::optional<SweepShard> shard;
  std::string error;
};
/// Reads a shard strictly (format, version, every field, its types; a
/// result count other than its range's is an error).
[[nodiscard]] SweepShardRead parse_sweep_shard(const nlohmann::json& doc, const std::string& source);

/// Writes figN.csv, figN.gp and (unless no_plot, and if gnuplot is found)
/// figN.png of every figure into `out` (the ablation's ablation.csv, .gp,
/// .png and its table ablation.md), printing "csv: ..." and "png: ..."
/// lines as `coba sweep` does. Returns the exit code (0; 1 when gnuplot
/// failed; 2 when a file could not be written).
int write_sweep_figures(const std::filesystem::path& out, const std::vector<sim::Figure>& figures,
                        const std::vector<sim::PlannedRun>& plan, const std::vector<sim::SweepRunResult>& results, bool no_plot,
                        const char* command);

}  // namespace coba::apps
