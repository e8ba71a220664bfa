// `coba repair` as a user runs it: where the allocation and the report go,
// exit codes, proofs, and that `coba verify` accepts what it writes.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <sys/wait.h>

#include "coba/model/json_io.hpp"
#include "common/run_command.hpp"

namespace {

using coba::testing::CommandRun;

std::filesystem::path scratch() {
  auto dir = std::filesystem::path(COBA_BINARY_DIR) / "repair-cli-test";
  std::filesystem::create_directories(dir);
  return dir;
}

std::string slurp(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

CommandRun run(const std::string& args) {
  return coba::testing::run_command(std::string(COBA_EXE) + " " + args, coba::testing::Stderr::Separate);
}

std::string data(const std::string& name) { return std::string(COBA_SOURCE_DIR) + "/tests/data/solver/" + name; }

bool contains(const std::string& text, const std::string& needle) { return text.find(needle) != std::string::npos; }

TEST(RepairCli, WithoutOutputTheAllocationGoesToStdoutAndTheReportToStderr) {
  const CommandRun r = run("repair " + data("two-leaves.json") + " " + data("overlap.json"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(contains(r.err, "A: start 20 -> 18 (shift -2)\n")) << r.err;
  EXPECT_TRUE(contains(r.err, "B: start 26 -> 28 (shift +2)\n")) << r.err;
  EXPECT_TRUE(contains(r.err, "squared shift: 8\n")) << r.err;
  const coba::model::AllocationRead read = coba::model::parse_allocation(r.output, "stdout");
  ASSERT_TRUE(read.ok()) << read.error.describe() << "\n" << r.output;
  ASSERT_EQ(read.allocation.awards.size(), 2U);
  EXPECT_EQ(read.allocation.awards[0].start, 18.0);
  EXPECT_EQ(read.allocation.awards[0].end, 28.0);  // a reported end moves with its start
  EXPECT_EQ(read.allocation.awards[1].start, 28.0);
  EXPECT_EQ(read.allocation.milestones.at("handover"), 28.0);
}

TEST(RepairCli, OutputFileIsWrittenAndVerified) {
  const auto out = scratch() / "repaired.json";
  std::filesystem::remove(out);
  const CommandRun r = run("repair " + data("two-leaves.json") + " " + data("overlap.json") + " -o " + out.string() + " --stats");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(contains(r.output, "A: start 20 -> 18 (shift -2)\n")) << r.output;
  EXPECT_TRUE(contains(r.err, "qps: 1\n")) << r.err;
  const coba::model::AllocationRead read = coba::model::read_allocation_file(out.string());
  ASSERT_TRUE(read.ok()) << read.error.describe();
  EXPECT_EQ(read.allocation.awards[1].start, 28.0);
  const CommandRun verified = run("verify " + data("two-leaves.json") + " " + out.string());
  EXPECT_EQ(verified.code, 0) << verified.output << verified.err;
}

// Repair writes derived numbers afresh (total cost, award costs, ends): its
// output passes `coba verify` whenever repair succeeds, for every bundled
// allocation with its instance (fig3/invalid-schedule.json misreports its
// total, 200 for 240: repair used to keep it).
TEST(RepairCli, EveryBundledAllocationRepairedPassesVerify) {
  namespace fs = std::filesystem;
  int repaired = 0;
  for (const auto& dir : fs::directory_iterator(fs::path(COBA_SOURCE_DIR) / "data" / "examples")) {
    const fs::path instance = dir.path() / "instance.json";
    if (!fs::exists(instance)) continue;
    for (const auto& file : fs::directory_iterator(dir.path())) {
      if (file.path().extension() != ".json" || file.path().filename() == "instance.json") continue;
      const fs::path out = scratch() / (dir.path().filename().string() + "-" + file.path().filename().string());
      fs::remove(out);
      const CommandRun r = run("repair " + instance.string() + " " + file.path().string() + " -o " + out.string());
      if (r.code != 0) continue;
      ++repaired;
      const CommandRun verified = run("verify " + instance.string() + " " + out.string());
      EXPECT_EQ(verified.code, 0) << file.path() << " repaired to " << out << ":\n" << verified.output << verified.err;
    }
  }
  EXPECT_GE(repaired, 3);
  const coba::model::AllocationRead fixed =
      coba::model::read_allocation_file((scratch() / "fig3-invalid-schedule.json").string());
  ASSERT_TRUE(fixed.ok()) << fixed.error.describe();
  ASSERT_TRUE(fixed.allocation.total_cost.has_value());
  EXPECT_EQ(*fixed.allocation.total_cost, 240.0);
}

TEST(RepairCli, FeasibleScheduleIsReportedUnchanged) {
  const CommandRun r = run("repair " + data("two-leaves.json") + " " + data("feasible.json") + " -o - --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json report = nlohmann::json::parse(r.err);
  EXPECT_EQ(report["status"], "repaired");
  EXPECT_EQ(report["squared_shift"], 0.0);
  EXPECT_EQ(report["stats"]["qps"], 0);
  const coba::model::AllocationRead read = coba::model::parse_allocation(r.output, "stdout");
  ASSERT_TRUE(read.ok()) << r.output;
  EXPECT_EQ(read.allocation.milestones.at("handover"), 12.0);  // the given time, which fits
}

TEST(RepairCli, NoScheduleExitsOneWithTheReason) {
  const auto proof = scratch() / "metric-proof.txt";
  std::filesystem::remove(proof);
  const CommandRun r =
      run("repair " + data("deadline.json") + " " + data("deadline-alloc.json") + " --proof " + proof.string());
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(r.output.empty()) << r.output;  // no allocation
  EXPECT_TRUE(contains(r.err, "B must end by 150")) << r.err;
  EXPECT_TRUE(contains(r.err, "B cannot start before 148")) << r.err;
  EXPECT_TRUE(contains(r.err, "no proof written")) << r.err;
  EXPECT_FALSE(std::filesystem::exists(proof));
}

TEST(RepairCli, QualitativeInconsistencyWritesACheckableProof) {
  const auto proof = scratch() / "cycle-proof.txt";
  const auto out = scratch() / "not-written.json";
  std::filesystem::remove(out);
  const CommandRun r = run("repair " + data("cycle.json") + " " + data("cycle-alloc.json") + " --proof " + proof.string() +
                           " -o " + out.string());
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(contains(r.output, "inconsistent")) << r.output;
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_TRUE(contains(slurp(proof), "% var 1 = node A")) << slurp(proof);
  const CommandRun checked = run("proof check " + proof.string());
  EXPECT_EQ(checked.code, 0) << checked.output << checked.err;
  EXPECT_TRUE(contains(checked.output, "unsat proof valid")) << checked.output;
}

TEST(RepairCli, WrongWinnersExitOne) {
  const CommandRun r = run("repair " + data("two-leaves.json") + " " + data("wrong-winner.json"));
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(contains(r.err, "rB has no direct bid on this node")) << r.err;
  EXPECT_TRUE(contains(r.err, "repair only moves start times")) << r.err;
}

TEST(RepairCli, UnreadableInputExitsTwo) {
  EXPECT_EQ(run("repair " + data("no-such.json") + " " + data("overlap.json")).code, 2);
  const CommandRun swapped = run("repair " + data("two-leaves.json") + " " + data("two-leaves.json"));
  EXPECT_EQ(swapped.code, 2);
  EXPECT_TRUE(contains(swapped.err, "unknown member")) << swapped.err;
  const auto meaningless = scratch() / "dangling.json";
  std::ofstream(meaningless) << R"({"types":[{"id":"T"}],"robots":[{"id":"a","type":"T"}],
    "tree":{"root":"x","nodes":[{"id":"x","kind":"AND","children":["t9"]}]},"auction":{"auctioneer":"a"}})";
  const CommandRun problems = run("repair " + meaningless.string() + " " + data("overlap.json"));
  EXPECT_EQ(problems.code, 2);
  EXPECT_TRUE(contains(problems.err, "unknown node id")) << problems.err;
  EXPECT_EQ(run("repair " + data("two-leaves.json") + " " + data("overlap.json") + " --margin 0").code, 2);
  EXPECT_EQ(run("repair " + data("two-leaves.json")).code, 2);
}

TEST(RepairCli, HelpDocumentsWhereTheOutputGoes) {
  const CommandRun r = run("repair --help");
  EXPECT_EQ(r.code, 0);
  EXPECT_TRUE(contains(r.output, "standard output")) << r.output;
  EXPECT_TRUE(contains(r.output, "--qp-limit")) << r.output;
}

}  // namespace
