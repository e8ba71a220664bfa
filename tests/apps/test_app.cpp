// run_app (apps/coba/app.cpp): what escapes a command becomes its exit code
// and one line on stderr.
#include <gtest/gtest.h>

#include <array>
#include <new>
#include <stdexcept>
#include <string>

#include "coba/app.hpp"
#include "coba/commands.hpp"

namespace {

using namespace coba::apps;

void add_big(CLI::App& app, int& /*exit_code*/) {
  app.add_subcommand("big", "allocates too much")->callback([] { throw std::bad_alloc(); });
}

void add_broken(CLI::App& app, int& /*exit_code*/) {
  app.add_subcommand("broken", "a bug")->callback([] { throw std::logic_error("oops"); });
}

int run(const char* command, std::string& err) {
  int exit_code = 0;
  const std::array<AddCommands, 2> commands{add_big, add_broken};
  const auto app = make_app(commands, exit_code);
  std::array<char*, 2> argv{const_cast<char*>("coba"), const_cast<char*>(command)};
  ::testing::internal::CaptureStderr();
  const int code = run_app(*app, 2, argv.data(), exit_code);
  err = ::testing::internal::GetCapturedStderr();
  return code;
}

TEST(RunApp, OutOfMemoryIsATooLargeInputNotAnInternalError) {
  // Once "coba: internal error: std::bad_alloc", exit 4.
  std::string err;
  EXPECT_EQ(run("big", err), kExitBadInput);
  EXPECT_EQ(err.rfind("coba big: too large: ", 0), 0U) << err;
  EXPECT_NE(err.find("`coba big --help`"), std::string::npos) << err;
  EXPECT_EQ(err.find("internal error"), std::string::npos) << err;
}

TEST(RunApp, OtherExceptionsAreInternalErrors) {
  std::string err;
  EXPECT_EQ(run("broken", err), kExitInternal);
  EXPECT_EQ(err, "coba: internal error: oops\n");
}

}  // namespace
