// Each command: an options table (a struct), its registration with CLI11, and
// a run function returning the process exit code.
#pragma once

#include <CLI/CLI.hpp>

namespace coba::model {
struct GenerateOptions;
}

namespace coba::apps {

/// Exit codes shared by every command.
inline constexpr int kExitOk = 0;
inline constexpr int kExitNegative = 1;  ///< a check failed (an invalid proof, ...)
inline constexpr int kExitBadInput = 2;  ///< unreadable or malformed input, bad usage
inline constexpr int kExitUnknown = 3;   ///< undecided within the given limits
inline constexpr int kExitInternal = 4;  ///< a bug in coba (an exception escaped)

/// Registers `coba temporal ...`; the chosen command stores its exit code.
void add_temporal_commands(CLI::App& app, int& exit_code);
/// Registers `coba proof ...`.
void add_proof_commands(CLI::App& app, int& exit_code);
/// Registers `coba check` (validate + static check of the task tree).
void add_check_commands(CLI::App& app, int& exit_code);
/// Registers `coba gen` (random instances).
void add_gen_commands(CLI::App& app, int& exit_code);
/// Registers `coba solve` (exact clearing).
void add_solve_commands(CLI::App& app, int& exit_code);
/// Registers `coba verify` and `coba gantt`.
void add_verify_commands(CLI::App& app, int& exit_code);
/// Registers `coba repair`.
void add_repair_commands(CLI::App& app, int& exit_code);
/// Registers `coba sim` (the disaster-response simulation).
void add_sim_commands(CLI::App& app, int& exit_code);
/// Registers `coba sweep` (the experiments of the paper's Figures 5-9).
void add_sweep_commands(CLI::App& app, int& exit_code);
/// Registers `coba tune` (fits the acquaintance parameters of a scenario).
void add_tune_commands(CLI::App& app, int& exit_code);
/// Registers `coba allocate` (a heuristic or the exact solver on one instance).
void add_allocate_commands(CLI::App& app, int& exit_code);
/// Registers `coba gap` (the gap study, docs/gap-study.md).
void add_gap_commands(CLI::App& app, int& exit_code);
/// Registers `coba merge` (the shards of a gap study or a sweep, docs/distributed.md).
void add_merge_commands(CLI::App& app, int& exit_code);
/// The generator's options (--seed, --robots, ...), as `coba gen` and `coba gap` take them.
void add_generate_options(CLI::App& cmd, model::GenerateOptions& g);

}  // namespace coba::apps
