// coba allocate and coba gap, run as a user would (exit codes, files, the
// messages on bad input). The study's engine is tested in tests/study/.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>
#include <sys/wait.h>


namespace {

struct CommandRun {
  int code = -1;
  std::string output;  // stdout and stderr together
};

CommandRun run(const std::string& args) {
  const std::string command = std::string(COBA_EXE) + " " + args + " 2>&1";
  CommandRun r;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return r;
  std::array<char, 4096> buffer{};
  std::size_t got = 0;
  while ((got = fread(buffer.data(), 1, buffer.size(), pipe)) > 0) r.output.append(buffer.data(), got);
  const int status = pclose(pipe);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

/// A folder per test suite (CTest may run them in parallel).
std::filesystem::path scratch(const std::string& suite = "gap") {
  auto dir = std::filesystem::path(COBA_BINARY_DIR) / "gap-cli-test" / suite;
  std::filesystem::create_directories(dir);
  return dir;
}

std::string source(const std::string& relative) { return std::string(COBA_SOURCE_DIR) + "/" + relative; }

std::string read(const std::string& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), {}};
}

std::string write(const std::string& name, const std::string& text) {
  const auto path = scratch("allocate") / name;
  std::ofstream(path) << text;
  return path.string();
}

/// The CSV without its last column (seconds, which differ run to run).
std::string without_timing(const std::string& csv) {
  std::istringstream in(csv);
  std::string out;
  for (std::string line; std::getline(in, line);) out += line.substr(0, line.rfind(',')) + '\n';
  return out;
}

TEST(AllocateCli, EveryMethodWritesAnAllocationThatVerifies) {
  const std::string inst = source("data/examples/fig3/instance.json");
  for (const char* method : {"coba", "greedy", "traderbots", "cobos", "exact"}) {
    const std::string out = (scratch("allocate") / (std::string(method) + ".json")).string();
    const CommandRun r = run("allocate " + inst + " --method " + method + " -o " + out + " --stats");
    ASSERT_EQ(r.code, 0) << method << ": " << r.output;
    EXPECT_NE(r.output.find("allocated by " + std::string(method)), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("seconds: "), std::string::npos) << r.output;
    const CommandRun v = run("verify " + inst + " " + out);
    EXPECT_EQ(v.code, 0) << method << ": " << v.output;
  }
  EXPECT_NE(run("allocate " + inst + " --method exact").output.find("(optimal), cost 240"), std::string::npos);
  const CommandRun js = run("allocate " + inst + " --method greedy --json");
  EXPECT_EQ(js.code, 0);
  EXPECT_NE(js.output.find("\"status\": \"allocated\""), std::string::npos) << js.output;
  EXPECT_NE(js.output.find("\"leaves_auctioned\""), std::string::npos) << js.output;
  for (const auto& e : std::filesystem::directory_iterator(scratch("allocate"))) {
    EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << "temporary file left: " << e.path();
  }
}

TEST(AllocateCli, NoAllocationExitsOneAndWritesNothing) {
  const std::string out = (scratch("allocate") / "none.json").string();
  std::filesystem::remove(out);
  // r1 is the only bidder on both leaves.
  const std::string conflict = write("conflict.json", R"({"format": "coba-instance 1", "types": [{"id": "T"}],
  "robots": [{"id": "a0", "type": "T"}, {"id": "r1", "type": "T"}],
  "tree": {"root": "R", "nodes": [{"id": "R", "kind": "AND", "children": ["A", "B"]},
    {"id": "A", "kind": "LEAF", "location": [0, 0], "capable": ["T"], "duration": 5},
    {"id": "B", "kind": "LEAF", "location": [0, 0], "capable": ["T"], "duration": 5}]},
  "bids": [{"robot": "r1", "node": "A", "cost": 1, "duration": 5}, {"robot": "r1", "node": "B", "cost": 1, "duration": 5}],
  "auction": {"auctioneer": "a0", "reserve": []}})");
  const CommandRun r = run("allocate " + conflict + " --method greedy -o " + out);
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("greedy found no allocation (robot-conflict)"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(out));
  const CommandRun js = run("allocate " + source("tests/regress/solver/candidate-absent.json") + " --method cobos --json");
  EXPECT_EQ(js.code, 1);
  EXPECT_NE(js.output.find("\"reason\": \"candidate-absent\""), std::string::npos) << js.output;
}

TEST(AllocateCli, TheReasonForNoAllocationIsSaidOnce) {
  // Once "found no allocation (candidate-absent): candidate absent (…)".
  const std::string instance = source("tests/regress/solver/candidate-absent.json");
  for (const char* method : {"greedy", "traderbots", "cobos", "coba", "exact"}) {
    const CommandRun r = run("allocate " + instance + " --method " + method);
    EXPECT_EQ(r.code, 1) << method << "\n" << r.output;
    const std::string said = r.output.substr(std::min(r.output.size(), instance.size()));  // the file's name says it too
    EXPECT_EQ(said.rfind(std::string(": ") + method + " found no allocation: candidate absent", 0), 0U) << r.output;
    EXPECT_EQ(said.find("candidate-absent"), std::string::npos) << r.output;
    EXPECT_EQ(said.find("candidate absent", said.find("candidate absent") + 1), std::string::npos) << r.output;
  }
}

TEST(AllocateCli, BadInputNamesTheFileAndExitsTwo) {
  const std::string bad = write("bad.json", "{\"format\": \"coba-instance 1\",\n  \"robots\": [,]}\n");
  const CommandRun r = run("allocate " + bad + " --method greedy");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find(bad + ":2"), std::string::npos) << r.output;
  EXPECT_EQ(run("allocate /nonexistent/instance.json").code, 2);
  const CommandRun m = run("allocate " + source("data/examples/fig3/instance.json") + " --method best");
  EXPECT_EQ(m.code, 2);
  EXPECT_NE(m.output.find("expected coba, greedy, traderbots, cobos or exact"), std::string::npos) << m.output;
}

TEST(GapCli, TableCsvAndPlotDeterministicPerSeed) {
  const std::string csv1 = (scratch() / "g1.csv").string(), csv2 = (scratch() / "g2.csv").string();
  const std::string svg = (scratch() / "g.svg").string();
  const std::string regress = (scratch() / "regress").string();
  const std::string args = "gap --count 12 --seed 5 --robots 4 --max-nodes 12 --regress-dir " + regress;
  const CommandRun r = run(args + " --csv " + csv1 + " --plot " + svg);
  ASSERT_EQ(r.code, 0) << r.output;
  for (const char* m : {"coba", "greedy", "traderbots", "cobos", "exact"}) {
    EXPECT_NE(r.output.find(std::string("\n") + m + " "), std::string::npos) << m << "\n" << r.output;
  }
  EXPECT_NE(r.output.find("12 instances, seeds 5..16"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("coba gap ["), std::string::npos) << "no progress bar unless asked or on a terminal";
  const std::string text = read(csv1);
  EXPECT_EQ(text.substr(0, text.find('\n')),
            "instance,seed,method,outcome,cost,optimum,lower_bound,gap,gap_at_most,tie,reason,uses_indirect,rescued_by_indirect,"
            "detail,seconds");
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1 + 12 * 5);
  const std::string plot = read(svg);
  EXPECT_EQ(plot.rfind("<svg", 0), 0u);
  EXPECT_NE(plot.find("</svg>"), std::string::npos);
  EXPECT_NE(plot.find("optimality gap"), std::string::npos);
  EXPECT_NE(plot.find("traderbots (allocated"), std::string::npos);
  EXPECT_NE(plot.find("<polyline"), std::string::npos);
  // The same seed gives the same study (but for the timings); another seed does not.
  ASSERT_EQ(run(args + " --csv " + csv2).code, 0);
  EXPECT_EQ(without_timing(read(csv1)), without_timing(read(csv2)));
  ASSERT_EQ(run("gap --count 12 --seed 6 --robots 4 --max-nodes 12 --csv " + csv2).code, 0);
  EXPECT_NE(without_timing(read(csv1)), without_timing(read(csv2)));
  EXPECT_FALSE(std::filesystem::exists(regress)) << "no misbehaviour, so no shrunk instances";
}

TEST(GapCli, MethodsAndProgressAndBadOptions) {
  const CommandRun r = run("gap --count 3 --seed 1 --methods greedy,cobos --progress");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("coba gap ["), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("3/3"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("\ntraderbots "), std::string::npos) << r.output;
  const CommandRun bad = run("gap --count 3 --methods greedy,magic");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.output.find("\"magic\""), std::string::npos) << bad.output;
  EXPECT_EQ(run("gap --count 3 --robots 0").code, 2);
  EXPECT_EQ(run("gap --count 0").code, 2);
}

TEST(GapCli, SizesBeyondTheLimitsAreRefusedBeforeAllocating) {
  // `--robots 1000000` once ended in std::bad_alloc, exit 4.
  const CommandRun robots = run("gap --count 1 --robots 1000000");
  EXPECT_EQ(robots.code, 2) << robots.output;
  EXPECT_EQ(robots.output, "coba gap: robots must be in [1, 1000] (the generator's limit), found 1000000\n");
  const CommandRun nodes = run("gen --max-nodes 100000");
  EXPECT_EQ(nodes.code, 2) << nodes.output;
  EXPECT_EQ(nodes.output, "coba gen: max nodes must be in [1, 10000] (the generator's limit), found 100000\n");
  const CommandRun count = run("gap --count 100001");
  EXPECT_EQ(count.code, 2);
  EXPECT_NE(count.output.find("--count"), std::string::npos) << count.output;
  const CommandRun help = run("gap --help");
  EXPECT_NE(help.output.find("at most 1000"), std::string::npos) << help.output;
}

TEST(GapCli, PrintsSeedsAsIntegers) {
  // As sim, tune and sweep do: a seed printed as 1.2345678901234568e+16 would replay another instance.
  const std::string csv = (scratch() / "seeds.csv").string();
  const CommandRun r = run("gap --count 2 --seed 12345678901234567 --robots 3 --max-nodes 6 --methods greedy --csv " + csv);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("seeds 12345678901234567..12345678901234568;"), std::string::npos) << r.output;
  EXPECT_NE(read(csv).find("\n12345678901234568,12345678901234568,greedy,"), std::string::npos) << read(csv);
}

TEST(GapCli, TableHeadersAreOneTokenEach) {
  // So that `column -t` or a spreadsheet splits the table as it is aligned.
  const CommandRun r = run("gap --count 2 --seed 3 --robots 4 --max-nodes 10 --methods greedy");
  ASSERT_EQ(r.code, 0) << r.output;
  std::istringstream in(r.output);
  std::string title, header, row;
  std::getline(in, title);
  std::getline(in, header);
  std::getline(in, row);
  EXPECT_EQ(header.rfind("method ", 0), 0U) << r.output;
  const auto tokens = [](const std::string& line) {
    std::istringstream words(line);
    std::vector<std::string> out;
    for (std::string w; words >> w;) out.push_back(w);
    return out;
  };
  const std::vector<std::string> names = tokens(header);
  EXPECT_EQ(names, (std::vector<std::string>{"method", "alloc", "gap_mean", "gap_median", "gap_p90", "gap_p99", "gap_max", "ties",
                                             "gap_ub_median", "ms_median", "ms_mean", "fail_ca/rc/t/lim/other", "rescued",
                                             "invalid", "below", "malformed", "crash", "timeout", "oom"}));
  EXPECT_EQ(tokens(row).size(), names.size()) << row;
}

TEST(GapCli, StudiesTheUsersInstancesAndSkipsBadOnes) {
  const auto dir = scratch("instances");
  std::filesystem::remove_all(dir / "set");
  std::filesystem::create_directories(dir / "set");
  for (const char* example : {"fig3", "disaster", "decomposition"}) {
    std::filesystem::copy_file(source(std::string("data/examples/") + example + "/instance.json"),
                               dir / "set" / (std::string(example) + ".json"));
  }
  std::ofstream(dir / "set" / "broken.json") << "{\"format\": \"coba-instance 1\",\n  \"robots\": [}\n";
  std::ofstream(dir / "set" / "notes.txt") << "not an instance, and not a .json file: not studied\n";
  const std::string csv = (dir / "files.csv").string();
  const std::string impossible = source("data/examples/impossible/instance.json");
  const CommandRun r = run("gap --instances " + (dir / "set").string() + " " + impossible + " '" + source("data/examples/fig*/instance.json") +
                           "' --methods coba,greedy --csv " + csv);
  EXPECT_EQ(r.code, 2) << "an unreadable instance: " << r.output;
  EXPECT_NE(r.output.find("coba gap: skipped: " + (dir / "set" / "broken.json").string() + ":2:"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("5 instances from 6 files (1 unreadable)"), std::string::npos) << r.output;
  const std::string text = read(csv);
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1 + 5 * 3) << text;
  EXPECT_NE(text.find("\n" + (dir / "set" / "fig3.json").string() + ",4,coba,valid,"), std::string::npos) << text;
  EXPECT_NE(text.find("\n" + impossible + ",5,"), std::string::npos) << "the file's index gives its seed\n" << text;
  EXPECT_EQ(text.find("notes.txt"), std::string::npos);
  // Without the broken file the study exits 0.
  std::filesystem::remove(dir / "set" / "broken.json");
  EXPECT_EQ(run("gap --instances " + (dir / "set").string() + " --methods greedy").code, 0);
}

TEST(GapCli, InstancesRefuseGeneratorOptionsAndNamesThatMatchNothing) {
  const std::string fig3 = source("data/examples/fig3/instance.json");
  const CommandRun robots = run("gap --instances " + fig3 + " --robots 8");
  EXPECT_EQ(robots.code, 2);
  EXPECT_NE(robots.output.find("--robots is a generator option"), std::string::npos) << robots.output;
  const CommandRun count = run("gap --instances " + fig3 + " --count 3");
  EXPECT_EQ(count.code, 2);
  EXPECT_NE(count.output.find("--count"), std::string::npos) << count.output;
  EXPECT_EQ(run("gap --instances " + fig3 + " --seed 9 --methods greedy").code, 0) << "--seed numbers the files";
  const CommandRun none = run("gap --instances '" + source("data/examples/*/nothing-*.json") + "'");
  EXPECT_EQ(none.code, 2);
  EXPECT_NE(none.output.find("no file matches"), std::string::npos) << none.output;
  const CommandRun missing = run("gap --instances /nonexistent/i.json --methods greedy");
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.output.find("skipped: /nonexistent/i.json: cannot open"), std::string::npos) << missing.output;
}

TEST(GapCli, ExternalMethodOptionsAreChecked) {
  for (const char* bad : {"--method mine", "--method 'greedy=cmd:true'", "--method 'a b=cmd:true'", "--method 'm=true'",
                          "--method 'm=cmd:true' --method 'm=cmd:false'", "--method 'm=cmd:true' --method-memory 12X",
                          "--method 'm=cmd:true' --method-memory 0", "--method 'm=cmd:true' --jobs 0",
                          "--method 'm=cmd:true' --method-time-limit -1", "--methods '' "}) {
    const CommandRun r = run(std::string("gap --count 1 ") + bad);
    EXPECT_EQ(r.code, 2) << bad << "\n" << r.output;
    EXPECT_EQ(r.output.find("coba gap: 1 instances"), std::string::npos) << bad << ": refused before the study";
  }
}

TEST(GapCli, JobsDoNotChangeTheStudy) {
  // Built-in methods and an external one (coba itself through the protocol).
  const std::string external = std::string("--method 'via-coba=cmd:") + COBA_EXE + " allocate --method cobos {instance} -o {output} >/dev/null'";
  const std::string args = "gap --count 16 --seed 40 --robots 4 --max-nodes 14 --methods coba,greedy " + external;
  const std::string one = (scratch("jobs") / "one.csv").string(), two = (scratch("jobs") / "two.csv").string();
  const CommandRun serial = run(args + " --jobs 1 --csv " + one);
  ASSERT_EQ(serial.code, 0) << serial.output;
  const CommandRun parallel = run(args + " --jobs 2 --progress --csv " + two);
  ASSERT_EQ(parallel.code, 0) << parallel.output;
  EXPECT_NE(parallel.output.find("16/16"), std::string::npos) << "the bar counts instances\n" << parallel.output;
  EXPECT_EQ(without_timing(read(one)), without_timing(read(two)));
  EXPECT_NE(read(one).find(",via-coba,valid,"), std::string::npos) << read(one);
}

TEST(GapCli, CasesOfFilesWithOneStemDoNotOverwriteEachOther) {
  // data/examples/*/instance.json all have the stem "instance".
  const auto dir = scratch("stems");
  std::filesystem::remove_all(dir / "failures");
  const CommandRun r = run("gap --instances '" + source("data/examples/*/instance.json") + "' --methods '' --regress-dir " +
                           (dir / "failures").string() + " --method 'empty=cmd:cat >/dev/null; echo \"{\\\"awards\\\": []}\"'");
  ASSERT_EQ(r.code, 1) << r.output;
  std::size_t cases = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir / "failures")) cases += entry.path().extension() == ".json";
  EXPECT_EQ(cases, 4u) << "one per example instance (decomposition, disaster, fig3, impossible)\n" << r.output;
  EXPECT_TRUE(std::filesystem::exists(dir / "failures" / "empty-instance-seed1.json")) << r.output;
}

}  // namespace
