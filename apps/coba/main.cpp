// coba: the command-line tool's front. It runs the light commands itself and
// execs coba-full (full_main.cpp) for everything else; see dispatch.hpp.
#include <array>

#include "coba/app.hpp"
#include "coba/commands.hpp"
#include "coba/dispatch.hpp"

int main(int argc, char** argv) {
  // Those that need neither the solvers (CBC, Ipopt) nor the simulation (NLopt).
  constexpr std::array<coba::apps::AddCommands, 5> light_commands{
      coba::apps::add_temporal_commands, coba::apps::add_proof_commands, coba::apps::add_check_commands,
      coba::apps::add_gen_commands, coba::apps::add_verify_commands};
  int exit_code = coba::apps::kExitOk;
  const auto app = coba::apps::make_app(light_commands, exit_code);
  if (!coba::apps::handles_in_process(*app, argc, argv)) return coba::apps::exec_full_executable(argv);
  return coba::apps::run_app(*app, argc, argv, exit_code);
}
