// `coba verify` and `coba gantt` run as a user would: exit codes 0/1/2, the
// printed violations, --json, and the chart written atomically.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include "common/run_command.hpp"

namespace {

using ::testing::HasSubstr;

using coba::testing::CommandRun;

CommandRun run(const std::string& args, bool with_stderr = true) {
  return coba::testing::run_command(std::string(COBA_EXE) + " " + args,
                                    with_stderr ? coba::testing::Stderr::Merged : coba::testing::Stderr::Discarded);
}

std::string data(const std::string& name) { return std::string(COBA_SOURCE_DIR) + "/tests/data/verify/" + name; }

std::filesystem::path scratch() {
  auto dir = std::filesystem::path(COBA_BINARY_DIR) / "verify-cli-test";
  std::filesystem::create_directories(dir);
  return dir;
}

std::string read(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

const std::string kInstance = data("relay.instance.json");

TEST(VerifyCli, ValidAllocationExitsZero) {
  const CommandRun r = run("verify " + kInstance + " " + data("relay.valid.json"));
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("relay.valid.json: valid (4 awards, total cost 50)"));
}

TEST(VerifyCli, InvalidAllocationPrintsEveryViolationAndExitsOne) {
  const CommandRun r = run("verify " + kInstance + " " + data("relay.invalid.json"));
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_THAT(r.output, HasSubstr("allen: A [0, 10] and B [8, 13]: required {< m}, actual o (hint: "));
  EXPECT_THAT(r.output, HasSubstr("interval-point: C [55, 63] and time 60: required {<}, actual di"));
  EXPECT_THAT(r.output, HasSubstr("milestone: milestone check of T is fixed at 30, the allocation gives 31"));
  EXPECT_THAT(r.output, HasSubstr("reserve-overlap: "));
  EXPECT_THAT(r.output, HasSubstr("cost: total_cost 60 differs from the winners' costs, which sum to 61"));
  EXPECT_THAT(r.output, HasSubstr("INVALID: 9 violations"));
}

TEST(VerifyCli, JsonReportParses) {
  const CommandRun r = run("verify --json " + kInstance + " " + data("relay.invalid.json"), false);
  EXPECT_EQ(r.code, 1);
  // One allocation is one result of the batch document (coba-verify-report 1).
  const nlohmann::json doc = nlohmann::json::parse(r.output);
  EXPECT_EQ(doc["format"], "coba-verify-report 1");
  ASSERT_EQ(doc["results"].size(), 1U);
  const nlohmann::json& result = doc["results"][0];
  EXPECT_EQ(result["status"], "invalid");
  EXPECT_EQ(result["valid"], false);
  EXPECT_EQ(result["violations"].size(), 9U);
  EXPECT_EQ(result["violations"][0]["rule"], "allen");
  EXPECT_EQ(result["computed_total_cost"], 61.0);
  EXPECT_EQ(doc["summary"]["invalid"], 1);
  const CommandRun ok = run("verify --json " + kInstance + " " + data("relay.valid.json"), false);
  EXPECT_EQ(ok.code, 0);
  EXPECT_EQ(nlohmann::json::parse(ok.output)["results"][0]["valid"], true);
}

TEST(VerifyCli, EpsilonOption) {
  // B starts 1e-4 before A's end: a violation at the default tolerance, not at 1e-3.
  const std::string file = (scratch() / "near.json").string();
  std::ofstream(file) << R"({"awards": [{"node": "A", "robot": "r1", "start": 0},
    {"node": "B", "reserve": true, "start": 9.9999},
    {"node": "C", "robot": "r2", "executor": "r7", "start": 20},
    {"node": "D", "robot": "r3", "start": 30}]})";
  EXPECT_EQ(run("verify " + kInstance + " " + file).code, 1);
  EXPECT_EQ(run("verify --epsilon 1e-3 " + kInstance + " " + file).code, 0);
  EXPECT_EQ(run("verify --epsilon -1 " + kInstance + " " + file).code, 2);
}

TEST(VerifyCli, UnreadableInputExitsTwo) {
  CommandRun r = run("verify " + kInstance + " " + data("relay.bad-shape.json"));
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.output, HasSubstr("relay.bad-shape.json: at /awards/0/start: expected a number"));
  r = run("verify " + kInstance + " " + data("no-such-file.json"));
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.output, HasSubstr("no-such-file.json"));
  r = run("verify " + data("no-such-instance.json") + " " + data("relay.valid.json"));
  EXPECT_EQ(r.code, 2);
  r = run("verify " + data("meaningless.instance.json") + " " + data("relay.valid.json"));
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.output, HasSubstr("instance is not meaningful"));
  EXPECT_THAT(r.output, HasSubstr("/tree/nodes/0/children/1: unknown node id \"t9\""));
  EXPECT_EQ(run("verify " + kInstance).code, 2);  // usage
}

TEST(GanttCli, WritesTheChartEvenForAnInvalidAllocation) {
  const auto out = scratch() / "invalid.svg";
  std::filesystem::remove(out);
  const CommandRun r = run("gantt " + kInstance + " " + data("relay.invalid.json") + " -o " + out.string());
  EXPECT_EQ(r.code, 0) << r.output;
  const std::string svg = read(out);
  EXPECT_EQ(svg.rfind("<svg", 0), 0U);
  for (const char* label :
       {">A</text>", ">B</text>", ">C via r2</text>", ">E1</text>", ">E2</text>", ">T (AND)</text>"}) {
    EXPECT_THAT(svg, HasSubstr(label));
  }
  EXPECT_THAT(svg, HasSubstr("INVALID: 9 violations"));
  // Nothing but the chart is left in the folder (the temporary file was renamed).
  for (const auto& e : std::filesystem::directory_iterator(scratch())) {
    EXPECT_EQ(e.path().string().find(".tmp"), std::string::npos) << e.path();
  }
}

TEST(GanttCli, UnreadableInputOrUnwritableOutputExitsTwo) {
  const auto out = scratch() / "never.svg";
  std::filesystem::remove(out);
  EXPECT_EQ(run("gantt " + kInstance + " " + data("relay.bad-shape.json") + " -o " + out.string()).code, 2);
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_EQ(
      run("gantt " + kInstance + " " + data("relay.valid.json") + " -o " + (scratch() / "no" / "dir.svg").string())
          .code,
      2);
  EXPECT_EQ(run("gantt " + kInstance + " " + data("relay.valid.json")).code, 2);  // -o is required
}

}  // namespace
