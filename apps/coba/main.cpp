// coba: the command-line tool.
#include <exception>
#include <iostream>

#include "coba/commands.hpp"
#include "coba/version.hpp"

int main(int argc, char** argv) {
  CLI::App app{"coba: temporal constraint networks and verified multi-robot task allocation"};
  app.set_version_flag("--version", std::string("coba ") + coba::kVersion);
  app.require_subcommand(1);
  int exit_code = coba::apps::kExitOk;
  coba::apps::add_temporal_commands(app, exit_code);
  coba::apps::add_proof_commands(app, exit_code);
  coba::apps::add_check_commands(app, exit_code);
  coba::apps::add_gen_commands(app, exit_code);
  coba::apps::add_solve_commands(app, exit_code);
  coba::apps::add_verify_commands(app, exit_code);
  coba::apps::add_repair_commands(app, exit_code);
  coba::apps::add_sim_commands(app, exit_code);
  coba::apps::add_sweep_commands(app, exit_code);
  coba::apps::add_tune_commands(app, exit_code);
  coba::apps::add_allocate_commands(app, exit_code);
  coba::apps::add_gap_commands(app, exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : coba::apps::kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "coba: internal error: " << e.what() << '\n';
    return coba::apps::kExitInternal;
  }
  return exit_code;
}
