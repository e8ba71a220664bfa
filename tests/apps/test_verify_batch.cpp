// `coba verify` over many allocations, run as a user would: one instance and
// several allocations, --pairs lists (comments, blank lines, quoted paths,
// malformed lines, standard input), `-` read once, the summary line, --json
// (one coba-verify-report 1 document) and --jsonl, and the exit code of the
// whole batch: 2 if anything was unreadable, else 1 if anything was invalid.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "common/run_command.hpp"

namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;
using coba::testing::CommandRun;
using coba::testing::Stderr;

std::string example(const std::string& rel) { return (fs::path(COBA_SOURCE_DIR) / "data" / "examples" / rel).string(); }
std::string quoted(const std::string& path) { return "'" + path + "'"; }

const std::string kFig3 = example("fig3/instance.json");
const std::string kDisaster = example("disaster/instance.json");

/// A scratch folder of the test's own, made fresh.
fs::path scratch(const std::string& name) {
  const fs::path dir = fs::path(COBA_BINARY_DIR) / "verify-batch-test" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

/// `coba ARGS` run in `cwd`; standard error apart from standard output.
CommandRun coba(const std::string& args, const fs::path& cwd = fs::path(COBA_BINARY_DIR)) {
  return coba::testing::run_command("cd " + quoted(cwd.string()) + " && timeout 60 " + std::string(COBA_EXE) + " " + args,
                                    Stderr::Separate);
}

std::string write(const fs::path& path, const std::string& text) {
  std::ofstream(path) << text;
  return path.string();
}

/// Expects each of `parts` in `text`.
void expect_all(const std::string& text, const std::vector<std::string>& parts) {
  for (const std::string& part : parts) EXPECT_THAT(text, HasSubstr(part));
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

TEST(VerifyBatch, SeveralAllocationsAreEachNamedAndTheWorstDecidesTheExit) {
  const CommandRun r = coba("verify " + quoted(kFig3) + " " + quoted(example("fig3/valid.json")) + " " +
                            quoted(example("fig3/invalid-schedule.json")) + " " + quoted(example("fig3/valid-reserve.json")) + " " +
                            quoted(example("fig3/invalid-winners.json")));
  EXPECT_EQ(r.code, 1) << r.output << r.err;
  expect_all(r.output, {"fig3/valid.json: valid (", "fig3/valid-reserve.json: valid (", "fig3/invalid-schedule.json: INVALID: ",
                        "fig3/invalid-winners.json: INVALID: "});
  // In the order given, the summary last.
  EXPECT_LT(r.output.find("valid.json: valid"), r.output.find("invalid-schedule.json: INVALID"));
  EXPECT_LT(r.output.find("invalid-schedule.json: INVALID"), r.output.find("valid-reserve.json: valid"));
  const std::vector<std::string> lines = lines_of(r.output);
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(lines.back(), "coba verify: 4 allocations: 2 valid, 2 invalid, 0 unreadable");
  EXPECT_EQ(r.err, "");
}

TEST(VerifyBatch, OneAllocationPrintsNoSummary) {
  const CommandRun r = coba("verify " + quoted(kFig3) + " " + quoted(example("fig3/valid.json")));
  EXPECT_EQ(r.code, 0) << r.output << r.err;
  EXPECT_EQ(lines_of(r.output).size(), 1U) << r.output;
  EXPECT_THAT(r.output, Not(HasSubstr("coba verify:")));
}

TEST(VerifyBatch, AnUnreadableAllocationDoesNotStopTheOthers) {
  const fs::path dir = scratch("unreadable");
  write(dir / "broken.json", "{\"awards\": [{\"node\": \"T1\", \"robot\": \"r1\", \"start\": \"soon\"}]}");
  const CommandRun r = coba("verify " + quoted(kFig3) + " " + quoted(example("fig3/valid.json")) +
                                " missing.json broken.json " + quoted(example("fig3/invalid-cut.json")) + " " +
                                quoted(example("fig3/valid-reserve.json")),
                            dir);
  EXPECT_EQ(r.code, 2) << r.output << r.err;
  expect_all(r.err, {"coba: missing.json: cannot open: No such file or directory",
                     "coba: broken.json: at /awards/0/start: expected a number"});
  expect_all(r.output, {"fig3/valid.json: valid (", "fig3/invalid-cut.json: INVALID: ", "fig3/valid-reserve.json: valid ("});
  EXPECT_EQ(lines_of(r.output).back(), "coba verify: 5 allocations: 2 valid, 1 invalid, 2 unreadable");
}

TEST(VerifyBatch, PairsListWithCommentsBlankLinesQuotedPathsAndTwoInstances) {
  const fs::path dir = scratch("pairs");
  fs::create_directories(dir / "with space");
  fs::copy_file(example("fig3/valid-reserve.json"), dir / "with space" / "my allocation.json");
  fs::copy_file(example("disaster/invalid-schedule.json"), dir / "bad.json");
  const std::string list = write(dir / "pairs.txt", "# instance allocation\n"
                                                    "\n"
                                                    "\"" + kFig3 + "\"\t" + example("fig3/valid.json") + "\n" +
                                                    "  " + kFig3 + " \"with space/my allocation.json\"\n" +
                                                    "   \n" +
                                                    "  # an indented comment\n" +
                                                    kDisaster + "   " + example("disaster/valid.json") + "\r\n" +
                                                    kDisaster + " bad.json\n");
  const CommandRun r = coba("verify --pairs pairs.txt", dir);  // relative: from the current directory
  EXPECT_EQ(r.code, 1) << r.output << r.err;
  EXPECT_EQ(r.err, "");
  expect_all(r.output, {"fig3/valid.json: valid (", "with space/my allocation.json: valid (", "disaster/valid.json: valid (",
                        "bad.json: INVALID: "});
  EXPECT_EQ(lines_of(r.output).back(), "coba verify: 4 allocations: 3 valid, 1 invalid, 0 unreadable");
  // The same pairs through --json: each result names its instance.
  const CommandRun j = coba("verify --json --pairs " + quoted(list), dir);
  EXPECT_EQ(j.code, 1) << j.output << j.err;
  const nlohmann::json doc = nlohmann::json::parse(j.output);
  ASSERT_EQ(doc["results"].size(), 4U);
  EXPECT_EQ(doc["results"][1]["instance"], kFig3);
  EXPECT_EQ(doc["results"][1]["allocation"], "with space/my allocation.json");
  EXPECT_EQ(doc["results"][2]["instance"], kDisaster);
  EXPECT_EQ(doc["results"][3]["allocation"], "bad.json");
  EXPECT_EQ(doc["results"][3]["status"], "invalid");
}

TEST(VerifyBatch, MalformedPairsLinesAreNamedAndTheRestIsChecked) {
  const fs::path dir = scratch("malformed");
  write(dir / "pairs.txt", kFig3 + " " + example("fig3/valid.json") + "\n" +
                               "# fine so far\n" +
                               kFig3 + "\n" +
                               kFig3 + " " + example("fig3/valid.json") + " extra\n" +
                               kFig3 + " \"unterminated.json\n" +
                               kFig3 + " " + example("fig3/invalid-cut.json") + "\n");
  const CommandRun r = coba("verify --pairs pairs.txt", dir);
  EXPECT_EQ(r.code, 2) << r.output << r.err;
  expect_all(r.err, {"coba: pairs.txt:3: expected two paths: INSTANCE ALLOCATION, got 1",
                     "coba: pairs.txt:4: expected two paths: INSTANCE ALLOCATION, got 3",
                     "coba: pairs.txt:5: expected a closing \" after the quoted path"});
  expect_all(r.output, {"fig3/valid.json: valid (", "fig3/invalid-cut.json: INVALID: "});
  EXPECT_EQ(lines_of(r.output).back(), "coba verify: 2 allocations: 1 valid, 1 invalid, 0 unreadable");
  // The document says what the list could not.
  const CommandRun j = coba("verify --json --pairs pairs.txt", dir);
  EXPECT_EQ(j.code, 2) << j.output << j.err;
  const nlohmann::json doc = nlohmann::json::parse(j.output);
  ASSERT_EQ(doc["errors"].size(), 3U);
  EXPECT_EQ(doc["errors"][0], "pairs.txt:3: expected two paths: INSTANCE ALLOCATION, got 1");
  EXPECT_EQ(doc["summary"]["allocations"], 2);
  // A list of comments only names no allocation.
  write(dir / "empty.txt", "# nothing yet\n\n");
  const CommandRun empty = coba("verify --pairs empty.txt", dir);
  EXPECT_EQ(empty.code, 0) << empty.output << empty.err;
  EXPECT_EQ(empty.output, "coba verify: 0 allocations: 0 valid, 0 invalid, 0 unreadable\n");
  // A list that cannot be read at all.
  const CommandRun missing = coba("verify --pairs none.txt", dir);
  EXPECT_EQ(missing.code, 2) << missing.output << missing.err;
  EXPECT_THAT(missing.err, HasSubstr("coba: none.txt: cannot open: No such file or directory"));
  const CommandRun directory = coba("verify --pairs .", dir);
  EXPECT_EQ(directory.code, 2);
  EXPECT_THAT(directory.err, HasSubstr(".: is a directory, expected a file"));
}

TEST(VerifyBatch, PairsListFromStandardInput) {
  const fs::path dir = scratch("pairs-stdin");
  const std::string list = write(dir / "pairs.txt", kFig3 + " " + example("fig3/valid.json") + "\n" + kDisaster + " " +
                                                        example("disaster/valid.json") + "\n");
  const CommandRun r = coba("verify --pairs - < pairs.txt", dir);
  EXPECT_EQ(r.code, 0) << r.output << r.err;
  EXPECT_THAT(r.output, HasSubstr("disaster/valid.json: valid ("));
  EXPECT_EQ(lines_of(r.output).back(), "coba verify: 2 allocations: 2 valid, 0 invalid, 0 unreadable");
  // Its errors call it <stdin>.
  write(dir / "short.txt", "\n" + kFig3 + "\n");
  const CommandRun bad = coba("verify --pairs - < short.txt", dir);
  EXPECT_EQ(bad.code, 2);
  EXPECT_THAT(bad.err, HasSubstr("coba: <stdin>:2: expected two paths: INSTANCE ALLOCATION, got 1"));
}

TEST(VerifyBatch, AnAllocationFromStandardInput) {
  const CommandRun r = coba("verify " + quoted(kFig3) + " " + quoted(example("fig3/valid.json")) + " - < " +
                            quoted(example("fig3/invalid-schedule.json")));
  EXPECT_EQ(r.code, 1) << r.output << r.err;
  EXPECT_THAT(r.output, HasSubstr("<stdin>: INVALID: "));
  EXPECT_THAT(r.output, HasSubstr("coba verify: 2 allocations: 1 valid, 1 invalid, 0 unreadable"));
}

TEST(VerifyBatch, AnInstanceNamedByManyPairsIsReadOnce) {
  // The instance comes from standard input, which can be read once: both
  // pairs are checked against it.
  const fs::path dir = scratch("read-once");
  write(dir / "pairs.txt", "- " + example("fig3/valid.json") + "\n- " + example("fig3/invalid-cut.json") + "\n");
  const CommandRun r = coba("verify --json --pairs pairs.txt < " + quoted(kFig3), dir);
  EXPECT_EQ(r.code, 1) << r.output << r.err;
  const nlohmann::json doc = nlohmann::json::parse(r.output);
  ASSERT_EQ(doc["results"].size(), 2U);
  EXPECT_EQ(doc["results"][0]["instance"], "<stdin>");
  EXPECT_EQ(doc["results"][0]["status"], "valid");
  EXPECT_EQ(doc["results"][1]["status"], "invalid");
}

TEST(VerifyBatch, TwoStandardInputsAreRefused) {
  const fs::path dir = scratch("two-stdin");
  const CommandRun positional =
      coba("verify " + quoted(kFig3) + " - " + quoted(example("fig3/valid.json")) + " - < /dev/null", dir);
  EXPECT_EQ(positional.code, 2);
  EXPECT_THAT(positional.err, HasSubstr("more than one input is `-`"));
  EXPECT_EQ(positional.output, "");
  write(dir / "pairs.txt", kFig3 + " -\n");
  const CommandRun list = coba("verify --pairs - < pairs.txt", dir);
  EXPECT_EQ(list.code, 2);
  EXPECT_THAT(list.err, HasSubstr("more than one input is `-`"));
  EXPECT_EQ(list.output, "");
  write(dir / "both.txt", "- " + example("fig3/valid.json") + "\n" + kFig3 + " -\n");
  const CommandRun both = coba("verify --pairs both.txt < /dev/null", dir);
  EXPECT_EQ(both.code, 2);
  EXPECT_THAT(both.err, HasSubstr("more than one input is `-`"));
}

TEST(VerifyBatch, JsonIsOneReportOfEveryResult) {
  const fs::path dir = scratch("json");
  const CommandRun r = coba("verify --json --epsilon 1e-5 " + quoted(kFig3) + " " + quoted(example("fig3/valid.json")) + " " +
                                quoted(example("fig3/invalid-schedule.json")) + " missing.json",
                            dir);
  EXPECT_EQ(r.code, 2) << r.output << r.err;
  EXPECT_THAT(r.err, HasSubstr("coba: missing.json: cannot open"));
  const nlohmann::json doc = nlohmann::json::parse(r.output);
  EXPECT_EQ(doc["format"], "coba-verify-report 1");
  EXPECT_EQ(doc["epsilon"], 1e-5);
  ASSERT_EQ(doc["results"].size(), 3U);
  const nlohmann::json& valid = doc["results"][0];
  EXPECT_EQ(valid["instance"], kFig3);
  EXPECT_EQ(valid["allocation"], example("fig3/valid.json"));
  EXPECT_EQ(valid["status"], "valid");
  EXPECT_EQ(valid["valid"], true);
  EXPECT_EQ(valid["epsilon"], 1e-5);
  EXPECT_EQ(valid["computed_total_cost"], 240.0);
  EXPECT_TRUE(valid["violations"].empty());
  EXPECT_FALSE(valid["intervals"].empty());
  EXPECT_TRUE(valid.contains("milestones"));
  EXPECT_FALSE(valid.contains("error"));
  const nlohmann::json& invalid = doc["results"][1];
  EXPECT_EQ(invalid["status"], "invalid");
  EXPECT_EQ(invalid["valid"], false);
  ASSERT_FALSE(invalid["violations"].empty());
  EXPECT_TRUE(invalid["violations"][0].contains("rule"));
  const nlohmann::json& unreadable = doc["results"][2];
  EXPECT_EQ(unreadable["allocation"], "missing.json");
  EXPECT_EQ(unreadable["status"], "unreadable");
  EXPECT_THAT(unreadable["error"].get<std::string>(), HasSubstr("missing.json: cannot open"));
  EXPECT_FALSE(unreadable.contains("violations"));
  EXPECT_TRUE(doc["errors"].empty());
  EXPECT_EQ(doc["summary"], nlohmann::json::parse(R"({"allocations": 3, "valid": 1, "invalid": 1, "unreadable": 1})"));
  // One allocation: the same document, with one result.
  const CommandRun one = coba("verify --json " + quoted(kFig3) + " " + quoted(example("fig3/valid.json")));
  EXPECT_EQ(one.code, 0) << one.output << one.err;
  const nlohmann::json single = nlohmann::json::parse(one.output);
  EXPECT_EQ(single["format"], "coba-verify-report 1");
  ASSERT_EQ(single["results"].size(), 1U);
  EXPECT_EQ(single["results"][0]["valid"], true);
  EXPECT_EQ(single["summary"]["valid"], 1);
}

TEST(VerifyBatch, AnUnusableInstanceMakesEachOfItsAllocationsUnreadable) {
  const fs::path dir = scratch("unusable-instance");
  write(dir / "pairs.txt", "none.json " + example("fig3/valid.json") + "\n" + kFig3 + " " + example("fig3/valid.json") + "\n" +
                               "none.json " + example("fig3/invalid-cut.json") + "\n");
  const CommandRun r = coba("verify --json --pairs pairs.txt", dir);
  EXPECT_EQ(r.code, 2) << r.output << r.err;
  // Reported once, where it was read.
  const std::string cannot = "coba: none.json: cannot open: No such file or directory";
  ASSERT_THAT(r.err, HasSubstr(cannot));
  EXPECT_EQ(r.err.find(cannot), r.err.rfind(cannot)) << r.err;
  const nlohmann::json doc = nlohmann::json::parse(r.output);
  ASSERT_EQ(doc["results"].size(), 3U);
  EXPECT_EQ(doc["results"][0]["status"], "unreadable");
  EXPECT_EQ(doc["results"][0]["error"], "none.json: cannot open: No such file or directory");
  EXPECT_EQ(doc["results"][1]["status"], "valid");
  EXPECT_EQ(doc["results"][2]["status"], "unreadable");
  EXPECT_EQ(doc["summary"]["unreadable"], 2);
}

TEST(VerifyBatch, JsonLinesAreOneObjectPerAllocationThenTheSummary) {
  const CommandRun r = coba("verify --jsonl " + quoted(kFig3) + " " + quoted(example("fig3/valid.json")) + " " +
                            quoted(example("fig3/invalid-winners.json")) + " " + quoted(example("fig3/valid-reserve.json")));
  EXPECT_EQ(r.code, 1) << r.output << r.err;
  const std::vector<std::string> lines = lines_of(r.output);
  ASSERT_EQ(lines.size(), 4U) << r.output;
  std::vector<nlohmann::json> objects;
  for (const std::string& line : lines) objects.push_back(nlohmann::json::parse(line));
  EXPECT_EQ(objects[0]["allocation"], example("fig3/valid.json"));
  EXPECT_EQ(objects[0]["status"], "valid");
  EXPECT_EQ(objects[1]["status"], "invalid");
  EXPECT_FALSE(objects[1]["violations"].empty());
  EXPECT_EQ(objects[2]["status"], "valid");
  EXPECT_FALSE(objects[2].contains("summary"));
  EXPECT_EQ(objects[3]["summary"], nlohmann::json::parse(R"({"allocations": 3, "valid": 2, "invalid": 1, "unreadable": 0})"));
}

TEST(VerifyBatch, UsageErrorsExitTwoBeforeAnyCheck) {
  const CommandRun both = coba("verify --json --jsonl " + quoted(kFig3) + " " + quoted(example("fig3/valid.json")));
  EXPECT_EQ(both.code, 2);
  EXPECT_THAT(both.err, HasSubstr("--json and --jsonl cannot be used together"));
  EXPECT_EQ(both.output, "");
  const fs::path dir = scratch("usage");
  write(dir / "pairs.txt", kFig3 + " " + example("fig3/valid.json") + "\n");
  const CommandRun mixed = coba("verify --pairs pairs.txt " + quoted(kFig3) + " " + quoted(example("fig3/valid.json")), dir);
  EXPECT_EQ(mixed.code, 2);
  EXPECT_THAT(mixed.err, HasSubstr("give either INSTANCE ALLOCATION... or --pairs LIST, not both"));
  EXPECT_EQ(mixed.output, "");
  const CommandRun alone = coba("verify " + quoted(kFig3));
  EXPECT_EQ(alone.code, 2);
  EXPECT_THAT(alone.err, HasSubstr("an instance and at least one allocation"));
  EXPECT_EQ(coba("verify").code, 2);
}

}  // namespace
