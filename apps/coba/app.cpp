#include "coba/app.hpp"

#include <exception>
#include <new>
#include <iostream>
#include <string>

#include "coba/commands.hpp"
#include "coba/options.hpp"
#include "coba/version.hpp"

namespace coba::apps {

std::unique_ptr<CLI::App> make_app(std::span<const AddCommands> commands, int& exit_code) {
  auto app = std::make_unique<CLI::App>("coba: temporal constraint networks and verified multi-robot task allocation");
  app->set_version_flag("--version", std::string("coba ") + coba::kVersion);
  app->require_subcommand(1);
  for (const AddCommands add : commands) add(*app, exit_code);
  require_finite_numbers(*app);
  return app;
}

int run_app(CLI::App& app, int argc, char** argv, const int& exit_code) {
  if (const std::string unknown = unknown_names(app, argc, argv); !unknown.empty()) {
    std::cerr << "coba: " << unknown << '\n';
    return kExitBadInput;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitBadInput;
  } catch (const std::bad_alloc&) {
    // What the documented limits let through can still exceed this machine's memory.
    const auto chosen = app.get_subcommands();
    const std::string name = chosen.empty() ? std::string("coba") : "coba " + chosen.front()->get_name();
    std::cerr << name << ": too large: the input needs more memory than this machine has; make it smaller than the limits of `"
              << name << " --help` and its docs\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "coba: internal error: " << e.what() << '\n';
    return kExitInternal;
  }
  return exit_code;
}

bool handles_in_process(const CLI::App& app, int argc, char** argv) {
  if (argc < 2) return false;
  const std::string first = argv[1];
  // --version with anything after it is left to the full executable, whose
  // parse decides what that means, so both executables answer alike.
  if (first == "--version") return argc == 2;
  return !app.get_subcommands([&first](const CLI::App* command) { return command->check_name(first); }).empty();
}

}  // namespace coba::apps
