// The coba command line, run as a user would: output lines, exit codes, and
// error messages that name the file and the line.
#include <gtest/gtest.h>

#include <array>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <sys/wait.h>
#include "common/run_command.hpp"

namespace {

using coba::testing::CommandRun;

CommandRun run(const std::string& args) { return coba::testing::run_command(std::string(COBA_EXE) + " " + args); }

std::filesystem::path scratch() {
  auto dir = std::filesystem::path(COBA_BINARY_DIR) / "cli-test";
  std::filesystem::create_directories(dir);
  return dir;
}

std::string write(const std::string& name, const std::string& text) {
  const auto path = scratch() / name;
  std::ofstream(path) << text;
  return path.string();
}

// Each cost finite, all of them ×1e306: their sum is not. model::validate()
// rejects the instance at the first cost where the running sum overflows
// (fig3: 25 + 30 + 50 + 40 + 50 > 179.77 at /bids/4), and every command that
// loads it says so instead of answering with an infinite total.
TEST(Cli, CostsSummingPastTheLargestDoubleAreRejectedByEveryCommand) {
  const std::string source = std::string(COBA_SOURCE_DIR) + "/data/examples/fig3/";
  std::ifstream in(source + "instance.json");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string huge =
      write("huge-costs.json", std::regex_replace(ss.str(), std::regex(R"("cost": ([0-9.]+))"), "\"cost\": $1e306"));
  const std::string cert = (scratch() / "huge-costs-fig3.cert").string();
  ASSERT_EQ(run("solve " + source + "instance.json --proof " + cert).code, 0);
  const std::string where = "/bids/4/cost: the bid and reserve costs summed up to here exceed the largest number";
  const CommandRun check = run("check " + huge);
  EXPECT_EQ(check.code, 1) << check.output;
  EXPECT_NE(check.output.find(where), std::string::npos) << check.output;
  for (const std::string& args : {"solve " + huge, "allocate " + huge, "allocate --method exact " + huge,
                                  "verify " + huge + " " + source + "valid.json",
                                  "proof check " + cert + " --instance " + huge}) {
    const CommandRun r = run(args);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.output;
    EXPECT_NE(r.output.find(where), std::string::npos) << args << "\n" << r.output;
    EXPECT_EQ(r.output.find("inf"), std::string::npos) << args << "\n" << r.output;
  }
}

TEST(Cli, HelpAndVersion) {
  EXPECT_EQ(run("--help").code, 0);
  EXPECT_NE(run("--help").output.find("temporal"), std::string::npos);
  EXPECT_EQ(run("temporal solve --help").code, 0);
  EXPECT_NE(run("temporal solve --help").output.find("--proof"), std::string::npos);
  EXPECT_EQ(run("proof check --help").code, 0);
  const CommandRun v = run("--version");
  EXPECT_EQ(v.code, 0);
  EXPECT_NE(v.output.find("coba "), std::string::npos);
  EXPECT_EQ(run("").code, 2);
  EXPECT_EQ(run("no-such-command").code, 2);
}

TEST(Cli, SolvePrintsGqrLines) {
  const std::string file = write("two.gqr", "2 #cyc\n0 1 ( < )\n1 2 ( < )\n2 0 ( < )\n.\n1 #ok\n0 1 ( m )\n.\n");
  const CommandRun r = run("temporal solve " + file);
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(r.output, "#cyc: 0\n#ok: 1\n");
  EXPECT_EQ(run("temporal solve --scope complete --no-restarts --no-local-search " + file).output, "#cyc: 0\n#ok: 1\n");
  EXPECT_EQ(run("temporal solve --scope nonsense " + file).code, 2);
  const CommandRun pc = run("temporal pc " + file);
  EXPECT_EQ(pc.output, "#cyc: 0\n#ok: 1\n");
  const CommandRun js = run("temporal solve --json " + file);
  EXPECT_NE(js.output.find("\"name\": \"cyc\", \"consistent\": false"), std::string::npos) << js.output;
  EXPECT_NE(js.output.find("\"name\": \"ok\", \"consistent\": true"), std::string::npos) << js.output;
  EXPECT_NE(js.output.find("\"seconds\""), std::string::npos);
}

TEST(Cli, SolveReadsAPipe) {
  // A pipe cannot seek back to where the format was told: read into memory.
  const std::string file = write("piped.gqr", "\n2 #cyc\n0 1 ( < )\n1 2 ( < )\n2 0 ( < )\n.\n1 #ok\n0 1 ( m )\n.\n");
  const CommandRun piped = coba::testing::run_command("cat " + file + " | " + COBA_EXE + " temporal solve /dev/stdin");
  EXPECT_EQ(piped.code, 0) << piped.output;
  EXPECT_EQ(piped.output, "#cyc: 0\n#ok: 1\n");
  // Line numbers still count from the pipe's first line.
  const std::string bad = write("piped-bad.gqr", "\n\n1 #x\n0 1 ( foo )\n.\n");
  const CommandRun error = coba::testing::run_command("cat " + bad + " | " + COBA_EXE + " temporal solve /dev/stdin");
  EXPECT_EQ(error.code, 2);
  EXPECT_NE(error.output.find("/dev/stdin:4: unknown relation \"foo\""), std::string::npos) << error.output;
}

// The first letter of each network's "consistent" value in --json output
// (t, f or n), in order.
std::string verdicts(const std::string& out) {
  std::string v;
  for (std::size_t at = out.find("\"consistent\": "); at != std::string::npos; at = out.find("\"consistent\": ", at + 1)) {
    v += out[at + 14];
  }
  return v;
}

TEST(Cli, SolveRunsASecondSearchUnlessTold) {
  // --second-search 0 turns the portfolio's second tree search off; with or
  // without it the answers are the same, and --json says which search
  // decided. Bad budgets are refused.
  const std::string file = (scratch() / "second.gqr").string();
  ASSERT_EQ(run("temporal gen --model nebel -n 60 -d 9.5 -l 6.5 -c 6 -s 3 -o " + file).code, 0);
  const CommandRun with = run("temporal solve --json --no-local-search --restart-unit 4 --second-search 100 " + file);
  const CommandRun without = run("temporal solve --json --no-local-search --restart-unit 4 --second-search 0 " + file);
  ASSERT_EQ(with.code, 0) << with.output;
  ASSERT_EQ(without.code, 0) << without.output;
  EXPECT_EQ(verdicts(with.output), verdicts(without.output));
  EXPECT_EQ(verdicts(with.output).size(), 6U);
  EXPECT_EQ(without.output.find("\"second_search\": true"), std::string::npos) << without.output;
  EXPECT_NE(with.output.find("\"second_search\": "), std::string::npos) << with.output;
  const CommandRun negative = run("temporal solve --second-search -1 " + file);
  EXPECT_EQ(negative.code, 2) << negative.output;
}

TEST(Cli, SolveDecidesNetworksSideBySideInFileOrder) {
  // --threads 2 decides two networks at a time; the lines still come in the
  // order of the file (and of the files), the same as with one thread.
  const std::string a = (scratch() / "side-a.gqr").string(), b = (scratch() / "side-b.gqr").string();
  ASSERT_EQ(run("temporal gen --model nebel -n 50 -d 9.5 -l 6.5 -c 9 -s 11 -o " + a).code, 0);
  ASSERT_EQ(run("temporal gen --model planted -n 60 -d 9.5 -l 6.5 -c 4 -s 5 -o " + b).code, 0);
  const CommandRun two = run("temporal solve --threads 2 " + a + " " + b);
  const CommandRun one = run("temporal solve --threads 1 " + a + " " + b);
  ASSERT_EQ(two.code, 0) << two.output;
  ASSERT_EQ(one.code, 0) << one.output;
  EXPECT_EQ(two.output, one.output);
  EXPECT_EQ(std::count(two.output.begin(), two.output.end(), '\n'), 13);
  EXPECT_NE(two.output.find("#nebel-n50-d9.5-l6.5-s11: "), std::string::npos) << two.output;
  EXPECT_LT(two.output.find("s19: "), two.output.find("#planted-n60-d9.5-l6.5-s5: ")) << two.output;
}

TEST(Cli, SolveLearnsNogoodsUnlessTold) {
  // A(40, 9.5, 6.5) restarting after every backtrack: the search learns
  // nogoods; --no-nogoods gives the same answers without.
  const std::string file = (scratch() / "nogoods.gqr").string();
  ASSERT_EQ(run("temporal gen --model nebel -n 40 -d 9.5 -l 6.5 -c 6 -s 1 -o " + file).code, 0);
  const CommandRun with = run("temporal solve --json --no-local-search --restart-unit 1 " + file);
  const CommandRun without = run("temporal solve --json --no-local-search --restart-unit 1 --no-nogoods " + file);
  ASSERT_EQ(with.code, 0) << with.output;
  ASSERT_EQ(without.code, 0) << without.output;
  EXPECT_EQ(verdicts(with.output), verdicts(without.output));
  EXPECT_EQ(verdicts(with.output).size(), 6U);
  auto learnt = [](const std::string& out) {
    std::size_t sum = 0;
    for (std::size_t at = out.find("\"nogoods\": "); at != std::string::npos; at = out.find("\"nogoods\": ", at + 1)) {
      sum += std::stoul(out.substr(at + 11));
    }
    return sum;
  };
  EXPECT_GT(learnt(with.output), 10U) << with.output;
  EXPECT_EQ(learnt(without.output), 0U) << without.output;
}

TEST(Cli, ProofsWrittenAtomicallyAndChecked) {
  const std::string file = write("p.gqr", "2 #cyc\n0 1 ( < )\n1 2 ( < )\n2 0 ( < )\n.\n1 #ok\n0 1 ( m )\n.\n");
  const std::string proof = (scratch() / "p.proof").string();
  ASSERT_EQ(run("temporal solve " + file + " --proof " + proof).code, 0);
  const CommandRun check = run("proof check " + proof);
  EXPECT_EQ(check.code, 0) << check.output;
  EXPECT_NE(check.output.find("#cyc: unsat proof valid"), std::string::npos) << check.output;
  EXPECT_NE(check.output.find("#ok: sat proof valid"), std::string::npos) << check.output;
  for (const auto& e : std::filesystem::directory_iterator(scratch())) {
    EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << "temporary file left: " << e.path();
  }
  // A forged model is rejected with exit code 1.
  const std::string forged = write("forged.proof",
                                   "qcn-proof 1\nname f\nvars 2\ncon 0 1 <\nsat\nx 0 5 6\nx 1 0 1\nend\n");
  const CommandRun bad = run("proof check " + forged);
  EXPECT_EQ(bad.code, 1) << bad.output;
  EXPECT_EQ(run("proof check " + (scratch() / "missing.proof").string()).code, 2);
}

TEST(Cli, BadInputNamesFileAndLineAndExitsTwo) {
  const std::string file = write("bad.gqr", "3 #x\n0 1 ( < )\n0 7 ( < )\n.\n");
  const CommandRun r = run("temporal solve " + file);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find(file + ":3:"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("out of range"), std::string::npos) << r.output;
  const CommandRun unknown = run("temporal pc " + write("bad2.gqr", "1 #x\n0 1 ( < zz )\n.\n"));
  EXPECT_EQ(unknown.code, 2);
  EXPECT_NE(unknown.output.find(":2:"), std::string::npos);
  EXPECT_NE(unknown.output.find("unknown relation \"zz\""), std::string::npos) << unknown.output;
  EXPECT_EQ(run("temporal solve /nonexistent/file.gqr").code, 2);
}

TEST(Cli, GenIsDeterministicAndReadable) {
  const std::string a = (scratch() / "g1.gqr").string(), b = (scratch() / "g2.gqr").string();
  ASSERT_EQ(run("temporal gen --model nebel -n 30 -d 9.5 -l 6.5 -c 3 -s 11 -o " + a).code, 0);
  ASSERT_EQ(run("temporal gen --model nebel -n 30 -d 9.5 -l 6.5 -c 3 -s 11 -o " + b).code, 0);
  std::ifstream fa(a), fb(b);
  const std::string ta((std::istreambuf_iterator<char>(fa)), {}), tb((std::istreambuf_iterator<char>(fb)), {});
  EXPECT_EQ(ta, tb);
  const CommandRun solved = run("temporal solve " + a);
  EXPECT_EQ(solved.code, 0) << solved.output;
  EXPECT_EQ(std::count(solved.output.begin(), solved.output.end(), '\n'), 3);
  ASSERT_EQ(run("temporal gen --model planted -n 50 -d 12 -c 2 -s 3 -o " + a).code, 0);
  const CommandRun planted = run("temporal solve --json " + a);
  EXPECT_EQ(planted.output.find("\"consistent\": false"), std::string::npos) << planted.output;
  EXPECT_EQ(std::count(planted.output.begin(), planted.output.end(), '\n'), 2);
  EXPECT_EQ(run("temporal gen --model nope").code, 2);
}

TEST(CheckCli, CountsAreSingularForOne) {
  // Once "1 types, 1 sub-networks".
  const std::string one = write("one-of-each.json", R"({"format": "coba-instance 1",
  "types": [{"id": "T"}], "subnetworks": ["N1"],
  "robots": [{"id": "a0", "type": "T", "subnetwork": "N1"}],
  "tree": {"root": "L", "nodes": [{"id": "L", "kind": "LEAF", "location": [0, 0], "capable": ["T"], "duration": 5}]},
  "bids": [],
  "auction": {"auctioneer": "a0", "reserve": [{"node": "L", "cost": 2, "duration": 5}]}})");
  const CommandRun r = run("check " + one);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find(one + ": valid instance: 1 robot, 1 type, 1 sub-network, 1 node (0 OR), 0 bids (0 indirect, 0 dropped "
                          "before clearing), 1 reserve\n"),
            std::string::npos)
      << r.output;
  const CommandRun fig3 = run("check " + std::string(COBA_SOURCE_DIR) + "/data/examples/fig3/instance.json");
  EXPECT_NE(fig3.output.find(": valid instance: 6 robots, 3 types, 2 sub-networks, "), std::string::npos) << fig3.output;
}

}  // namespace
