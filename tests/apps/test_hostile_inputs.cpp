// Bad and hostile inputs to every command, as a new user or an attacker would
// give them (issue 16): each row is a command line and what it must answer —
// the exit code and a message naming the file, the place and what was
// expected — never a crash, a hang, a silently wrong answer or a lost file.
// Commands run under `timeout`, so a hang fails its row instead of CI.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "common/run_command.hpp"

namespace {

namespace fs = std::filesystem;
using coba::testing::CommandRun;

const fs::path& source() {
  static const fs::path dir(COBA_SOURCE_DIR);
  return dir;
}
std::string example(const std::string& rel) { return "'" + (source() / "data" / "examples" / rel).string() + "'"; }
const std::string kGqr = "'" + (source() / "data" / "temporal" / "example.gqr").string() + "'";
const std::string kTable1 = "'" + (source() / "data" / "paper" / "table1.json").string() + "'";

/// A scratch folder of the test's own, made fresh.
fs::path scratch(const std::string& name) {
  const fs::path dir = fs::path(COBA_BINARY_DIR) / "hostile-inputs" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

CommandRun coba(const std::string& args, const fs::path& cwd = fs::path(COBA_BINARY_DIR)) {
  return coba::testing::run_command("cd '" + cwd.string() + "' && timeout 60 " + std::string(COBA_EXE) + " " + args);
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

struct Row {
  const char* name;
  std::string args;  ///< after `coba`; {dir} is a scratch folder
  int code;
  std::vector<std::string> says;  ///< each must appear in the output
};

void PrintTo(const Row& row, std::ostream* out) { *out << row.name; }

const std::vector<Row>& rows() {
  static const std::vector<Row> table = {
      // --- devices, directories and streams that never end ---
      {"check_dev_zero", "check /dev/zero", 2, {"coba: /dev/zero:1: byte 0x00 cannot appear in a JSON document"}},
      {"check_dev_urandom", "check /dev/urandom", 2, {"coba: /dev/urandom:"}},
      {"verify_dev_zero_allocation", "verify " + example("fig3/instance.json") + " /dev/zero", 2,
       {"coba: /dev/zero:1: byte 0x00 cannot appear in a JSON document"}},
      {"temporal_solve_dev_zero", "temporal solve /dev/zero", 2,
       {"coba: /dev/zero:1: byte 0x00 cannot appear in this text format"}},
      {"temporal_pc_dev_urandom", "temporal pc /dev/urandom", 2, {"coba: /dev/urandom:"}},
      {"proof_check_dev_zero", "proof check /dev/zero", 2,
       {"coba: /dev/zero:1: byte 0x00 cannot appear in this text format"}},
      {"sim_config_dev_zero", "sim --config /dev/zero", 2, {"/dev/zero:1: byte 0x00 cannot appear in a JSON document"}},
      {"check_directory", "check {dir}", 2, {": is a directory, expected a file"}},
      {"verify_directory", "verify " + example("fig3/instance.json") + " {dir}", 2, {": is a directory, expected a file"}},
      {"sim_config_directory", "sim --config {dir}", 2, {": is a directory, expected a file"}},
      {"temporal_solve_directory", "temporal solve {dir}", 2, {": is a directory, expected a file"}},
      {"check_over_input_limit", "check " + example("fig3/instance.json") + "", 2, {"larger than the input limit of 100 bytes"}},
      {"check_missing_file", "check {dir}/none.json", 2, {"none.json: cannot open: No such file or directory"}},
      // --- numeric options: NaN, infinities, out of range ---
      {"verify_epsilon_nan", "verify --epsilon nan " + example("fig3/instance.json") + " " + example("fig3/invalid-schedule.json"), 2,
       {"--epsilon: expected a number from 0 to 1, got nan"}},
      {"verify_epsilon_inf", "verify --epsilon inf " + example("fig3/instance.json") + " " + example("fig3/valid.json"), 2,
       {"--epsilon: expected a number from 0 to 1, got inf"}},
      {"verify_epsilon_negative", "verify --epsilon -1 " + example("fig3/instance.json") + " " + example("fig3/valid.json"), 2,
       {"--epsilon: expected a number from 0 to 1, got -1"}},
      {"gantt_epsilon_nan", "gantt --epsilon nan " + example("fig3/instance.json") + " " + example("fig3/valid.json") + " -o {dir}/g.svg", 2,
       {"--epsilon: expected a number from 0 to 1, got nan"}},
      {"proof_check_epsilon_nan", "proof check --epsilon nan " + kGqr, 2, {"--epsilon: expected a finite number, got nan"}},
      {"solve_time_limit_nan", "solve --time-limit nan " + example("fig3/instance.json"), 2, {"--time-limit: expected a number >= 0, got nan"}},
      {"solve_time_limit_inf", "solve --time-limit inf " + example("fig3/instance.json"), 2, {"--time-limit: expected a number >= 0, got inf"}},
      {"allocate_time_limit_nan", "allocate --method exact --time-limit nan " + example("fig3/instance.json"), 2,
       {"--time-limit: expected a number >= 0, got nan"}},
      {"repair_margin_nan", "repair --margin nan " + example("fig3/instance.json") + " " + example("fig3/valid.json"), 2,
       {"--margin: expected a number > 0, got nan"}},
      {"temporal_time_limit_nan", "temporal solve --time-limit nan " + kGqr, 2, {"--time-limit: expected a number >= 0, got nan"}},
      {"temporal_second_search_inf", "temporal solve --second-search inf " + kGqr, 2, {"--second-search: expected a number >= 0, got inf"}},
      {"temporal_gen_label_size_nan", "temporal gen -l nan", 2, {"--label-size: expected a number from 1 to 13, got nan"}},
      {"solve_node_limit_negative", "solve --node-limit -1 " + example("fig3/instance.json"), 2,
       {"--node-limit: expected a whole number >= 0, got -1"}},
      {"gen_seed_negative", "gen --seed -1", 2, {"--seed: expected a whole number >= 0, got -1"}},
      {"gen_count_zero", "gen --count 0", 2, {"--count: expected a number >= 1, got 0"}},
      {"sim_runs_zero", "sim --runs 0", 2, {"--runs: expected a number from 1 to 1000000, got 0"}},
      // --- usage: unknown commands and options named, with a suggestion ---
      {"unknown_command_suggested", "verfy x", 2, {"coba: unknown command \"verfy\"; did you mean \"verify\"?"}},
      {"unknown_subcommand_suggested", "temporal slove x", 2, {"coba: unknown command \"temporal slove\"; did you mean \"temporal solve\"?"}},
      {"unknown_option_blamed_not_the_instance", "solve --bakend bb " + example("fig3/instance.json"), 2,
       {"coba: unknown option --bakend for \"solve\"; did you mean \"--backend\"?"}},
      // --- outputs that would overwrite an input, or cannot be written ---
      {"solve_output_is_the_input", "solve {dir}/i.json -o {dir}/./i.json", 2, {"refusing to overwrite an input"}},
      {"solve_proof_is_the_input", "solve {dir}/i.json --proof {dir}/i.json", 2, {"refusing to overwrite an input"}},
      {"solve_write_lp_is_the_input", "solve {dir}/i.json --write-lp {dir}/i.json", 2, {"refusing to overwrite an input"}},
      {"allocate_output_is_the_input", "allocate {dir}/i.json -o {dir}/i.json", 2, {"refusing to overwrite an input"}},
      {"gantt_output_is_the_allocation", "gantt {dir}/i.json {dir}/a.json -o {dir}/a.json", 2, {"refusing to overwrite an input"}},
      {"repair_output_is_the_allocation", "repair {dir}/i.json {dir}/a.json -o {dir}/link.json", 2, {"refusing to overwrite an input"}},
      {"temporal_proof_is_the_network", "temporal solve {dir}/n.gqr --proof {dir}/n.gqr", 2, {"refusing to overwrite an input"}},
      {"sim_trace_is_the_config", "sim --config {dir}/c.json --trace {dir}/c.json --steps 10", 2, {"refusing to overwrite an input"}},
      {"two_outputs_one_file", "solve {dir}/i.json -o {dir}/x.json --proof {dir}/x.json", 2, {"is also another output of this command"}},
      {"output_folder_missing", "solve {dir}/i.json -o {dir}/no/such/folder/x.json", 2, {"x.json: cannot create it"}},
      {"two_inputs_from_stdin", "verify - - < /dev/null", 2, {"more than one input is `-`"}},
  };
  return table;
}

/// The folder every row runs in: an instance, an allocation (and a hard link
/// to it), a network and a sim config.
fs::path prepare(const Row& row) {
  const fs::path dir = scratch(row.name);
  fs::copy_file(source() / "data/examples/fig3/instance.json", dir / "i.json");
  fs::copy_file(source() / "data/examples/fig3/invalid-schedule.json", dir / "a.json");
  fs::create_hard_link(dir / "a.json", dir / "link.json");
  fs::copy_file(source() / "data/temporal/example.gqr", dir / "n.gqr");
  fs::copy_file(source() / "data/paper/table1.json", dir / "c.json");
  return dir;
}

std::string substitute(std::string s, const fs::path& dir) {
  for (std::size_t at = s.find("{dir}"); at != std::string::npos; at = s.find("{dir}", at)) s.replace(at, 5, dir.string());
  return s;
}

class HostileInput : public ::testing::TestWithParam<Row> {};

TEST_P(HostileInput, ExitsWithItsCodeAndMessageAndKeepsEveryInput) {
  const Row& row = GetParam();
  const fs::path dir = prepare(row);
  std::vector<std::pair<fs::path, std::string>> before;
  for (const auto& f : fs::directory_iterator(dir)) before.emplace_back(f.path(), slurp(f.path()));
  const std::string env = std::string(row.name) == "check_over_input_limit" ? "COBA_MAX_INPUT_BYTES=100 " : "";
  const CommandRun r = coba::testing::run_command("cd '" + dir.string() + "' && " + env + "timeout 60 " +
                                                  std::string(COBA_EXE) + " " + substitute(row.args, dir));
  EXPECT_EQ(r.code, row.code) << "coba " << substitute(row.args, dir) << "\n" << r.output;
  for (const std::string& s : row.says) EXPECT_NE(r.output.find(s), std::string::npos) << "missing: " << s << "\n" << r.output;
  EXPECT_EQ(r.output.find("internal error"), std::string::npos) << r.output;
  for (const auto& [path, text] : before) EXPECT_EQ(slurp(path), text) << path << " was changed";
}

std::string row_name(const ::testing::TestParamInfo<Row>& info) { return info.param.name; }
INSTANTIATE_TEST_SUITE_P(Table, HostileInput, ::testing::ValuesIn(rows()), row_name);

// --- `-` is standard input and standard output, for every command ---

TEST(StandardStreams, DashIsStandardInputForEveryInputFile) {
  const CommandRun check = coba("check - < " + example("fig3/instance.json"));
  EXPECT_EQ(check.code, 0) << check.output;
  EXPECT_NE(check.output.find("valid instance"), std::string::npos) << check.output;
  const CommandRun verify = coba("verify " + example("fig3/instance.json") + " - < " + example("fig3/valid.json"));
  EXPECT_EQ(verify.code, 0) << verify.output;
  const CommandRun bad = coba("verify " + example("fig3/instance.json") + " - < " + example("fig3/invalid-schedule.json"));
  EXPECT_EQ(bad.code, 1) << bad.output;
  const CommandRun net = coba("temporal solve - < " + kGqr);
  EXPECT_EQ(net.code, 0) << net.output;
  EXPECT_NE(net.output.find("#"), std::string::npos) << net.output;
  const CommandRun sim = coba("sim --steps 50 --config - < " + kTable1);
  EXPECT_EQ(sim.code, 0) << sim.output;
  const fs::path dir = scratch("proof-stdin");
  ASSERT_EQ(coba("temporal solve " + kGqr + " --proof '" + (dir / "p.txt").string() + "'").code, 0);
  const CommandRun proof = coba("proof check - < '" + (dir / "p.txt").string() + "'");
  EXPECT_EQ(proof.code, 0) << proof.output;
  EXPECT_NE(proof.output.find("proof valid"), std::string::npos) << proof.output;
}

TEST(StandardStreams, DashIsStandardOutputForEveryOutputFile) {
  const fs::path dir = scratch("stdout");
  for (const std::string& args :
       {"solve " + example("fig3/instance.json") + " -o -", "allocate " + example("fig3/instance.json") + " --method greedy -o -",
        std::string("gen --seed 3 -o -"), "gantt " + example("fig3/instance.json") + " " + example("fig3/valid.json") + " -o -",
        "repair " + example("fig3/instance.json") + " " + example("fig3/invalid-schedule.json") + " -o -"}) {
    const CommandRun r = coba(args, dir);
    EXPECT_EQ(r.code, 0) << args << "\n" << r.output;
    const bool svg = args.rfind("gantt", 0) == 0;
    EXPECT_NE(r.output.find(svg ? "<svg" : "\"format\": \"coba-"), std::string::npos) << args << "\n" << r.output;
    EXPECT_FALSE(fs::exists(dir / "-")) << args << " created a file named -";
  }
}

TEST(StandardStreams, OutputToADeviceIsWrittenNotReplaced) {
  const CommandRun r = coba("solve " + example("fig3/instance.json") + " -o /dev/null --proof /dev/null");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(fs::is_character_file("/dev/null"));
}

// --- temporal: one bad file among many; --status ---

TEST(TemporalExitCodes, ABadFileAmongManyIsReportedAndTheOthersStillDecided) {
  const fs::path dir = scratch("temporal-keep-going");
  std::ofstream(dir / "bad.gqr") << "1 #x\n0 1 ( nonsense )\n.\n";
  std::ofstream(dir / "good.gqr") << "1 #ok\n0 1 ( m )\n.\n";
  const CommandRun r = coba("temporal solve bad.gqr good.gqr", dir);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("bad.gqr:2:"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("#ok: 1"), std::string::npos) << r.output;
  const CommandRun pc = coba("temporal pc good.gqr bad.gqr", dir);
  EXPECT_EQ(pc.code, 2) << pc.output;
  EXPECT_NE(pc.output.find("#ok: 1"), std::string::npos) << pc.output;
}

TEST(TemporalExitCodes, StatusSaysInconsistentOrUndecided) {
  const fs::path dir = scratch("temporal-status");
  std::ofstream(dir / "cycle.gqr") << "2 #cyc\n0 1 ( < )\n1 2 ( < )\n2 0 ( < )\n.\n";
  std::ofstream(dir / "ok.gqr") << "1 #ok\n0 1 ( m )\n.\n";
  EXPECT_EQ(coba("temporal solve cycle.gqr ok.gqr", dir).code, 0);
  EXPECT_EQ(coba("temporal solve --status ok.gqr", dir).code, 0);
  EXPECT_EQ(coba("temporal solve --status cycle.gqr ok.gqr", dir).code, 1);
  EXPECT_EQ(coba("temporal pc --status cycle.gqr", dir).code, 1);
  EXPECT_EQ(coba("temporal pc --status ok.gqr", dir).code, 0);
  // Undecided: a node limit of 1 on a network the root closure does not decide.
  const CommandRun hard = coba("temporal gen -n 60 -s 3 -o hard.gqr", dir);
  ASSERT_EQ(hard.code, 0) << hard.output;
  const CommandRun limited = coba("temporal solve --status --threads 1 --no-local-search --node-limit 1 hard.gqr", dir);
  if (limited.output.find("unknown") != std::string::npos) {
    EXPECT_EQ(limited.code, 3) << limited.output;
  } else {
    EXPECT_TRUE(limited.code == 0 || limited.code == 1) << limited.output;
  }
}

}  // namespace

// --- numbers for people ---

namespace {

TEST(HumanNumbers, ReportsPrintTheShortestDecimalThatTellsValuesApart) {
  const fs::path dir = scratch("human-numbers");
  std::string text = slurp(source() / "data/examples/fig3/valid.json");
  const std::string from = "{\"node\": \"T1\", \"robot\": \"r1\", \"start\": 15}";
  ASSERT_NE(text.find(from), std::string::npos);
  text.replace(text.find(from), from.size(), "{\"node\": \"T1\", \"robot\": \"r1\", \"start\": 14.577379737113251}");
  std::ofstream(dir / "early.json") << text;
  const CommandRun verify = coba("verify " + example("fig3/instance.json") + " early.json", dir);
  EXPECT_EQ(verify.code, 1) << verify.output;
  EXPECT_NE(verify.output.find("starts at 14.57738, before its bid's earliest start 15"), std::string::npos) << verify.output;
  const CommandRun repair = coba("repair " + example("fig3/instance.json") + " early.json -o repaired.json", dir);
  EXPECT_EQ(repair.code, 0) << repair.output;
  EXPECT_NE(repair.output.find("T1: start 14.57738 -> 15 (shift +0.42262)"), std::string::npos) << repair.output;
  // JSON keeps every digit.
  const CommandRun json = coba("verify --json " + example("fig3/instance.json") + " early.json", dir);
  EXPECT_NE(json.output.find("14.577379737113251"), std::string::npos) << json.output;
  for (const CommandRun* r : {&verify, &repair}) {
    EXPECT_EQ(r->output.find("14.5773797"), std::string::npos) << r->output;
  }
}

}  // namespace
