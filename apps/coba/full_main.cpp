// coba-full: every command of coba, linking every module. The front `coba`
// (main.cpp) execs it for the commands it does not run itself, for --help and
// for bad usage, so it is not meant to be run directly (but can be).
#include <array>

#include "coba/app.hpp"
#include "coba/commands.hpp"

int main(int argc, char** argv) {
  // In the order of `coba --help`.
  constexpr std::array<coba::apps::AddCommands, 13> all_commands{
      coba::apps::add_temporal_commands, coba::apps::add_proof_commands,  coba::apps::add_check_commands,
      coba::apps::add_gen_commands,      coba::apps::add_solve_commands,  coba::apps::add_verify_commands,
      coba::apps::add_repair_commands,   coba::apps::add_sim_commands,    coba::apps::add_sweep_commands,
      coba::apps::add_tune_commands,     coba::apps::add_allocate_commands, coba::apps::add_gap_commands,
      coba::apps::add_merge_commands};
  int exit_code = coba::apps::kExitOk;
  const auto app = coba::apps::make_app(all_commands, exit_code);
  return coba::apps::run_app(*app, argc, argv, exit_code);
}
