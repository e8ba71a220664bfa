// A user's allocator run as a command: the protocol of
// docs/external-allocators.md. The instance is written to a private
// temporary folder, the command runs under ExternalLimits through
// process.hpp, and what comes back is read as a coba-allocation 1 document.
#pragma once

#include <string>
#include <string_view>

#include "coba/model/instance.hpp"
#include "coba/study/method.hpp"

namespace coba::study {

/// `text` quoted for /bin/sh: 'text', with each ' written '\''.
[[nodiscard]] std::string shell_quote(std::string_view text);

/// The command line with every {instance} and {output} replaced by the
/// shell-quoted paths.
[[nodiscard]] std::string expand_command(std::string_view command, const std::string& instance_path,
                                         const std::string& output_path);

/// Does the command name {instance} / {output}? Without {instance} the
/// instance comes on standard input; without {output} the allocation is read
/// from standard output.
[[nodiscard]] bool names_instance(std::string_view command);
[[nodiscard]] bool names_output(std::string_view command);

/// Runs spec.command (spec.kind == External) on `instance`, once.
[[nodiscard]] MethodRun run_external(const model::Instance& instance, const MethodSpec& spec, const RunOptions& options);

}  // namespace coba::study
