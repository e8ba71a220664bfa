#include "coba/dispatch.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>
#include <system_error>
#include <unistd.h>
#include <vector>

#include "coba/commands.hpp"

namespace coba::apps {
namespace {

/// Invariant: error is empty exactly when path is this process's executable.
struct OwnExecutable {
  std::filesystem::path path;
  std::string error;
};

OwnExecutable own_executable() {
  std::error_code ec;
  OwnExecutable own{std::filesystem::read_symlink("/proc/self/exe", ec), {}};
  if (ec) own.error = ec.message();
  return own;
}

std::string needed_by(char** argv) {
  return argv[0] != nullptr && argv[1] != nullptr ? std::string("coba ") + argv[1] : std::string("coba");
}

}  // namespace

int exec_full_executable(char** argv) {
  const OwnExecutable own = own_executable();
  if (!own.error.empty()) {
    std::cerr << "coba: cannot find its own executable (/proc/self/exe): " << own.error << '\n'
              << "coba: `" << needed_by(argv) << "` needs " << COBA_FULL_EXE_NAME << '\n';
    return kExitInternal;
  }
  const std::filesystem::path dir = own.path.parent_path();
  // The build tree puts both executables in one folder; the install layout
  // puts the full one under libexec, found relative to bin so that an
  // installed tree can move.
  const std::vector<std::filesystem::path> candidates{
      dir / COBA_FULL_EXE_NAME, (dir / COBA_LIBEXEC_FROM_BINDIR / COBA_FULL_EXE_NAME).lexically_normal()};
  std::filesystem::path tried;
  int failure = 0;
  for (const auto& candidate : candidates) {
    tried = candidate;
    execv(candidate.c_str(), argv);
    failure = errno;
    if (failure != ENOENT) break;  // present but not runnable: that is the one to report
  }
  std::cerr << "coba: cannot run " << tried.string() << ": " << std::strerror(failure) << '\n'
            << "coba: `" << needed_by(argv) << "` needs " << COBA_FULL_EXE_NAME << " (looked in " << dir.string()
            << " and " << candidates.back().parent_path().string() << ")\n";
  return kExitInternal;
}

}  // namespace coba::apps
