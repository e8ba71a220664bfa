// Placeholder until the command lands (registers nothing yet).
#include "coba/commands.hpp"

namespace coba::apps {
void add_repair_commands(CLI::App& /*app*/, int& /*exit_code*/) {}
}  // namespace coba::apps
