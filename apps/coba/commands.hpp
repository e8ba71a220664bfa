// Each command: an options table (a struct), its registration with CLI11, and
// a run function returning the process exit code.
#pragma once

#include <CLI/CLI.hpp>

namespace coba::apps {

/// Exit codes shared by every command.
inline constexpr int kExitOk = 0;
inline constexpr int kExitNegative = 1;  ///< a check failed (an invalid proof, ...)
inline constexpr int kExitBadInput = 2;  ///< unreadable or malformed input, bad usage

/// Registers `coba temporal ...`; the chosen command stores its exit code.
void add_temporal_commands(CLI::App& app, int& exit_code);
/// Registers `coba proof ...`.
void add_proof_commands(CLI::App& app, int& exit_code);

}  // namespace coba::apps
