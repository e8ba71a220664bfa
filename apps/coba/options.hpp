// Checks shared by every command's options, with messages in the user's
// words (CLI11's own range checks print the largest double as 309 digits and
// let NaN through every comparison).
#pragma once

#include <CLI/CLI.hpp>
#include <string>

namespace coba::apps {

/// A number >= lo ("expected a number >= 0, got -1").
[[nodiscard]] CLI::Validator at_least(double lo);
/// A number > lo.
[[nodiscard]] CLI::Validator above(double lo);
/// A number in [lo, hi].
[[nodiscard]] CLI::Validator between(double lo, double hi);

/// Gives every floating-point option of `app` and its subcommands a check
/// that rejects NaN and infinities, so no option can reach a comparison that
/// NaN passes silently (`--epsilon nan` once made every allocation valid),
/// and every unsigned one a check that rejects a minus sign (CLI11 read
/// `--node-limit -1` as 2^64 - 1).
void require_finite_numbers(CLI::App& app);

/// Before CLI11 parses: an unknown command or option is named, with the
/// nearest valid name ("unknown command \"verfy\"; did you mean \"verify\"?").
/// Empty when argv names only known commands and options; CLI11's own
/// messages blame the wrong argument for these (`solve --bakend bb I` blamed I).
[[nodiscard]] std::string unknown_names(const CLI::App& app, int argc, const char* const* argv);

}  // namespace coba::apps
