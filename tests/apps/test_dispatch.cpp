// The front `coba` runs the light commands itself and execs coba-full for the
// rest: both give the same answers, the front loads none of the solvers'
// libraries, and without coba-full it says so and exits 4.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "common/run_command.hpp"

namespace {

using coba::testing::CommandRun;
using coba::testing::run_command;
using coba::testing::Stderr;

const std::string kFront = COBA_EXE;
const std::string kFull = COBA_FULL_EXE;

CommandRun run(const std::string& exe, const std::string& args, Stderr mode = Stderr::Merged) {
  return run_command("'" + exe + "' " + args, mode);
}

std::string source(const std::string& relative) { return std::string(COBA_SOURCE_DIR) + "/" + relative; }

/// A fresh folder per test (CTest runs them in parallel).
std::filesystem::path scratch(const std::string& test) {
  const auto dir = std::filesystem::path(COBA_BINARY_DIR) / "dispatch-test" / test;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

/// A copy of an executable at `to` (folders created); copies keep their permissions.
std::string copy_executable(const std::string& from, const std::filesystem::path& to) {
  std::filesystem::create_directories(to.parent_path());
  std::filesystem::copy_file(from, to, std::filesystem::copy_options::overwrite_existing);
  return to.string();
}

std::string write(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path) << text;
  return path.string();
}

std::string replace_all(std::string text, const std::string& from, const std::string& to) {
  for (auto at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size())) {
    text.replace(at, from.size(), to);
  }
  return text;
}

TEST(Dispatch, LightCommandsRunWithoutTheFullExecutable) {
  // The front alone in a folder of its own, with no coba-full to exec.
  const std::string front = copy_executable(kFront, scratch("light") / "coba");
  const std::string gqr = write(scratch("light-input") / "two.gqr", "2 #cyc\n0 1 ( < )\n1 2 ( < )\n2 0 ( < )\n.\n1 #ok\n0 1 ( m )\n.\n");
  const CommandRun pc = run(front, "temporal pc " + gqr);
  EXPECT_EQ(pc.code, 0) << pc.output;
  EXPECT_EQ(pc.output, "#cyc: 0\n#ok: 1\n");
  const CommandRun version = run(front, "--version");
  EXPECT_EQ(version.code, 0) << version.output;
  EXPECT_EQ(version.output, run(kFull, "--version").output);
  const std::string instance = source("data/examples/fig3/instance.json");
  const CommandRun verify = run(front, "verify " + instance + " " + source("data/examples/fig3/valid.json"));
  EXPECT_EQ(verify.code, 0) << verify.output;
  EXPECT_EQ(verify.output, run(kFull, "verify " + instance + " " + source("data/examples/fig3/valid.json")).output);
  // Help and usage errors of the light commands read as the full executable's, the front's name in them.
  for (const std::string args : {"check --help", "gen --help", "gantt --help", "proof check --help",
                                 "temporal solve --help", "temporal nope", "gen --no-such-option"}) {
    const CommandRun in_process = run(front, args);
    const CommandRun full = run(kFull, args);
    EXPECT_EQ(in_process.code, full.code) << args;
    EXPECT_EQ(in_process.output, replace_all(full.output, kFull, front)) << args;
  }
  EXPECT_NE(run(front, "gen --help").output.find("Usage: " + front + " gen"), std::string::npos);
}

TEST(Dispatch, HeavyCommandThroughTheFrontMatchesTheFullExecutable) {
  const std::string instance = source("data/examples/fig3/instance.json");
  // None of these print a time, so both runs print the same.
  const std::vector<std::string> command_lines{"solve " + instance,
                                              "repair " + instance + " " + source("data/examples/fig3/invalid-schedule.json"),
                                              "allocate " + instance + " --method greedy",
                                              "solve /nonexistent/instance.json", "solve --no-such-option " + instance};
  for (const auto& args : command_lines) {
    const CommandRun through_front = run(kFront, args, Stderr::Separate);
    const CommandRun direct = run(kFull, args, Stderr::Separate);
    EXPECT_EQ(through_front.code, direct.code) << args;
    EXPECT_EQ(through_front.output, direct.output) << args;
    EXPECT_EQ(through_front.err, replace_all(direct.err, kFull, kFront)) << args;
  }
  EXPECT_EQ(run(kFront, "solve " + instance).code, 0);
  EXPECT_NE(run(kFront, "solve " + instance).output.find("optimal, cost 240"), std::string::npos);
}

TEST(Dispatch, HelpListsEveryCommand) {
  const CommandRun help = run(kFront, "--help");
  EXPECT_EQ(help.code, 0) << help.output;
  for (const std::string command :
       {"temporal", "proof", "check", "gen", "solve", "verify", "gantt", "repair", "sim", "sweep", "tune", "allocate", "gap"}) {
    EXPECT_NE(help.output.find("\n  " + command + " "), std::string::npos) << command << " missing:\n" << help.output;
  }
  // The full executable's help, word for word, with the front's name in the usage line.
  EXPECT_NE(help.output.find("Usage: " + kFront + " "), std::string::npos) << help.output;
  EXPECT_EQ(help.output, replace_all(run(kFull, "--help").output, kFull, kFront));
  EXPECT_EQ(run(kFront, "-h").output, help.output);
}

TEST(Dispatch, UnknownCommandOrNoneIsBadUsage) {
  for (const auto& [args, says] : std::vector<std::pair<std::string, std::string>>{
           {"no-such-command", "coba: unknown command \"no-such-command\" (coba --help lists them)"},
           {"", "Run with --help for more information."},
           {"--no-such-option", "coba: unknown option --no-such-option (coba --help lists them)"}}) {
    const CommandRun through_front = run(kFront, args);
    EXPECT_EQ(through_front.code, 2) << args << '\n' << through_front.output;
    EXPECT_NE(through_front.output.find(says), std::string::npos) << args << '\n' << through_front.output;
    EXPECT_EQ(through_front.output, replace_all(run(kFull, args).output, kFull, kFront)) << args;
  }
  // --version followed by more is the full executable's to judge.
  const CommandRun version_and_more = run(kFront, "--version solve");
  EXPECT_EQ(version_and_more.code, run(kFull, "--version solve").code);
  EXPECT_EQ(version_and_more.output, run(kFull, "--version solve").output);
}

TEST(Dispatch, MissingFullExecutableSaysSoAndExitsFour) {
  const auto dir = scratch("missing");
  const std::string front = copy_executable(kFront, dir / "coba");
  const std::string looked_for = (dir / COBA_LIBEXEC_FROM_BINDIR / COBA_FULL_EXE_NAME).lexically_normal().string();
  for (const std::string args : {"solve x.json", "--help", ""}) {
    const CommandRun r = run(front, args, Stderr::Separate);
    EXPECT_EQ(r.code, 4) << args << '\n' << r.err;
    EXPECT_EQ(r.output, "") << args;
    EXPECT_NE(r.err.find("coba: cannot run " + looked_for + ": No such file or directory\n"), std::string::npos)
        << args << '\n' << r.err;
  }
  EXPECT_NE(run(front, "solve x.json", Stderr::Separate).err.find("`coba solve` needs " COBA_FULL_EXE_NAME),
            std::string::npos);
  // Present but not runnable: that one is named, with its own reason.
  const std::filesystem::path beside = dir / COBA_FULL_EXE_NAME;
  write(beside, "not an executable\n");
  const CommandRun denied = run(front, "sim --help", Stderr::Separate);
  EXPECT_EQ(denied.code, 4) << denied.err;
  EXPECT_NE(denied.err.find("coba: cannot run " + beside.string() + ": Permission denied\n"), std::string::npos)
      << denied.err;
}

TEST(Dispatch, FindsTheFullExecutableInTheInstallLayoutAndThroughSymlinks) {
  const auto prefix = scratch("layout") / "prefix";
  const std::string front = copy_executable(kFront, prefix / "bin" / "coba");
  copy_executable(kFull, prefix / "bin" / COBA_LIBEXEC_FROM_BINDIR / COBA_FULL_EXE_NAME);
  const std::string instance = source("data/examples/fig3/instance.json");
  const std::string expected = run(kFull, "solve " + instance).output;
  const CommandRun installed = run(front, "solve " + instance);
  EXPECT_EQ(installed.code, 0) << installed.output;
  EXPECT_EQ(installed.output, expected);
  // A link to the front (~/bin/coba, say) still finds coba-full beside the real file.
  const auto link = scratch("layout-link") / "coba";
  std::filesystem::create_symlink(kFront, link);
  const CommandRun linked = run(link.string(), "solve " + instance);
  EXPECT_EQ(linked.code, 0) << linked.output;
  EXPECT_EQ(linked.output, expected);
}

/// The shared libraries an executable names (ELF DT_NEEDED), as readelf lists them.
std::vector<std::string> needed_libraries(const std::string& exe) {
  const CommandRun dynamic = run_command("readelf -d '" + exe + "'", Stderr::Discarded);
  std::vector<std::string> needed;
  const std::string marker = "Shared library: [";
  for (auto at = dynamic.output.find(marker); at != std::string::npos; at = dynamic.output.find(marker, at + 1)) {
    const auto begin = at + marker.size();
    needed.push_back(dynamic.output.substr(begin, dynamic.output.find(']', begin) - begin));
  }
  return needed;
}

bool names_any(const std::vector<std::string>& libraries, const std::vector<std::string>& fragments) {
  for (const auto& library : libraries) {
    for (const auto& fragment : fragments) {
      if (library.find(fragment) != std::string::npos) return true;
    }
  }
  return false;
}

TEST(Dispatch, FrontLoadsNoneOfTheSolversLibraries) {
  if (run_command("command -v readelf", Stderr::Discarded).code != 0) GTEST_SKIP() << "readelf (binutils) not installed";
  const std::vector<std::string> solvers{"libCbc", "libClp", "libCgl", "libOsi", "libCoinUtils", "libipopt",
                                         "libnlopt", "libdmumps", "libgfortran", "liblapack", "libblas"};
  const std::vector<std::string> front = needed_libraries(kFront);
  EXPECT_TRUE(names_any(front, {"libc.so"})) << "readelf's output not understood";
  EXPECT_FALSE(names_any(front, solvers)) << ::testing::PrintToString(front);
  // The same names do appear in the full executable's list, so the check above can fail.
  EXPECT_TRUE(names_any(needed_libraries(kFull), {"libCbc"})) << ::testing::PrintToString(needed_libraries(kFull));
  EXPECT_TRUE(names_any(needed_libraries(kFull), {"libnlopt"})) << ::testing::PrintToString(needed_libraries(kFull));
}

}  // namespace
