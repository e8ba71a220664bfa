// The coba command line built from a set of commands, shared by the two
// executables: the front `coba` (the light commands, run in-process) and
// `coba-full` (every command; the front execs it for the rest).
#pragma once

#include <memory>
#include <span>

#include <CLI/CLI.hpp>

namespace coba::apps {

/// One of the add_*_commands functions of commands.hpp.
using AddCommands = void (*)(CLI::App& app, int& exit_code);

/// The top-level app (description, --version, one subcommand required) with
/// `commands` registered in order; the chosen command stores its exit code in
/// `exit_code`, which must outlive the app.
std::unique_ptr<CLI::App> make_app(std::span<const AddCommands> commands, int& exit_code);

/// Parses argv and runs the chosen command. Returns the process exit code:
/// the command's, 0 for --help/--version, kExitBadInput on a usage error,
/// kExitInternal when an exception escaped.
int run_app(CLI::App& app, int argc, char** argv, const int& exit_code);

/// True when argv is `--version` alone or argv[1] names one of app's commands.
bool handles_in_process(const CLI::App& app, int argc, char** argv);

}  // namespace coba::apps
