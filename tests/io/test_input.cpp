// io::InputFile / read_input: standard input, directories, devices and pipes,
// the first byte of a JSON document, binary bytes and the size limit.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

#include "coba/io/input.hpp"

namespace {

namespace fs = std::filesystem;
using coba::io::Expect;
using coba::io::read_input;

class InputTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("coba-io-test-" + std::to_string(::getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }
  fs::path dir_;
};

TEST_F(InputTest, ReadsARegularFileWhole) {
  const auto r = read_input(write("a.json", "{\"a\": 1}\n"), Expect::Json);
  ASSERT_TRUE(r.ok()) << r.error.describe();
  EXPECT_EQ(r.text, "{\"a\": 1}\n");
}

TEST_F(InputTest, MissingFileNamesItAndTheReason) {
  const auto r = read_input((dir_ / "none.json").string(), Expect::Json);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error.describe(), (dir_ / "none.json").string() + ": cannot open: No such file or directory");
}

TEST_F(InputTest, DirectorySaysItIsADirectory) {
  const auto r = read_input(dir_.string(), Expect::Json);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error.describe(), dir_.string() + ": is a directory, expected a file");
}

TEST_F(InputTest, DevZeroFailsAtTheFirstByteInsteadOfReadingForever) {
  const auto json = read_input("/dev/zero", Expect::Json);
  ASSERT_FALSE(json.ok());
  EXPECT_EQ(json.error.describe(), "/dev/zero:1: byte 0x00 cannot appear in a JSON document (binary data?)");
  const auto text = read_input("/dev/zero", Expect::Text);
  ASSERT_FALSE(text.ok());
  EXPECT_EQ(text.error.describe(), "/dev/zero:1: byte 0x00 cannot appear in this text format (binary data?)");
}

TEST_F(InputTest, DevUrandomFailsWithinTheFirstChunk) {
  for (const Expect e : {Expect::Json, Expect::Text}) {
    const auto r = read_input("/dev/urandom", e);
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.error.message.find("cannot "), std::string::npos) << r.error.message;
  }
}

TEST_F(InputTest, JsonMustStartWithAByteThatCanStartAValue) {
  const auto r = read_input(write("x.json", "\n\n  x{}"), Expect::Json);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error.line, 3);
  EXPECT_EQ(r.error.message, "'x' cannot start a JSON document (expected '{', '[' or another JSON value)");
  for (const char* good : {"{}", "[]", "\"s\"", "-1", "7", "true", "false", "null", "\xEF\xBB\xBF{}", ""}) {
    EXPECT_TRUE(read_input(write("g.json", good), Expect::Json).ok()) << good;
  }
  // Text formats take any first byte.
  EXPECT_TRUE(read_input(write("t.gqr", "x{}"), Expect::Text).ok());
}

TEST_F(InputTest, ControlByteNamesItsLine) {
  const auto r = read_input(write("c.gqr", "0 #a\n1 2 ( b )\n\x01"), Expect::Text);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error.line, 3);
  EXPECT_EQ(r.error.message, "byte 0x01 cannot appear in this text format (binary data?)");
  EXPECT_TRUE(r.text.empty());
}

TEST_F(InputTest, SizeLimitStopsARegularFileBeforeReadingIt) {
  const auto r = read_input(write("big.json", std::string(2048, ' ') + "{}"), Expect::Json, 1024);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error.message, "larger than the input limit of 1 KiB (set COBA_MAX_INPUT_BYTES to raise it)");
}

TEST_F(InputTest, SizeLimitStopsAStreamThatNeverEnds) {
  // A pipe of endless spaces: valid bytes, so only the limit can end it.
  FILE* pipe = ::popen("yes ' ' 2>/dev/null", "r");
  ASSERT_NE(pipe, nullptr);
  const std::string path = "/dev/fd/" + std::to_string(::fileno(pipe));
  const auto r = read_input(path, Expect::Json, 1U << 20U);
  ::pclose(pipe);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error.message, "larger than the input limit of 1 MiB (set COBA_MAX_INPUT_BYTES to raise it)");
}

TEST_F(InputTest, DashIsStandardInput) {
  const std::string path = write("in.json", "[1, 2]");
  FILE* saved = ::fdopen(::dup(STDIN_FILENO), "r");
  ASSERT_NE(std::freopen(path.c_str(), "r", stdin), nullptr);
  const auto r = read_input("-", Expect::Json);
  ::dup2(::fileno(saved), STDIN_FILENO);
  std::fclose(saved);
  ASSERT_TRUE(r.ok()) << r.error.describe();
  EXPECT_EQ(r.text, "[1, 2]");
  EXPECT_EQ(coba::io::source_name("-"), "<stdin>");
}

TEST_F(InputTest, LimitComesFromTheEnvironment) {
  ::setenv("COBA_MAX_INPUT_BYTES", "3M", 1);
  EXPECT_EQ(coba::io::max_input_bytes(), 3ULL << 20U);
  ::setenv("COBA_MAX_INPUT_BYTES", "4096", 1);
  EXPECT_EQ(coba::io::max_input_bytes(), 4096U);
  ::setenv("COBA_MAX_INPUT_BYTES", "lots", 1);
  EXPECT_EQ(coba::io::max_input_bytes(), 512ULL << 20U);
  ::unsetenv("COBA_MAX_INPUT_BYTES");
  EXPECT_EQ(coba::io::max_input_bytes(), 512ULL << 20U);
}

}  // namespace
