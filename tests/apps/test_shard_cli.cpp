// coba gap --shard / coba sweep --shard and coba merge, as a user (or a Slurm
// job array) runs them: the merged shards print and write what the single run
// does (docs/distributed.md), and every bad shard set is refused, exit 2.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/run_command.hpp"
#include "common/text.hpp"

namespace {

namespace fs = std::filesystem;
using coba::testing::CommandRun;
using coba::testing::contains;
using coba::testing::slurp;

CommandRun coba_run(const std::string& args) {
  return coba::testing::run_command(std::string(COBA_EXE) + " " + args, coba::testing::Stderr::Separate);
}

fs::path fresh(const std::string& name) {
  const auto dir = fs::path(COBA_BINARY_DIR) / "shard-cli-test" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}



/// The CSV without its last column (seconds).
std::string without_seconds(const std::string& csv) {
  std::istringstream in(csv);
  std::string out;
  for (std::string line; std::getline(in, line);) out += line.substr(0, line.rfind(',')) + '\n';
  return out;
}

/// The table without its two timing columns (ms_median, ms_mean: the 10th and 11th fields).
std::string without_timing(const std::string& table) {
  std::istringstream in(table);
  std::string out;
  for (std::string line; std::getline(in, line);) {
    std::istringstream fields(line);
    std::string field;
    for (int k = 1; fields >> field; ++k) {
      if (line.rfind("coba gap:", 0) == 0 || (k != 10 && k != 11)) out += field + ' ';
    }
    out += '\n';
  }
  return out;
}

/// `study` (the options of coba gap) as one run and as `of` shards merged, compared.
void expect_shards_merge_to_the_single_run(const fs::path& dir, const std::string& study, int of, int code) {
  const CommandRun single =
      coba_run("gap " + study + " --csv " + (dir / "single.csv").string() + " --plot " + (dir / "single.svg").string());
  ASSERT_EQ(single.code, code) << single.err;
  std::string shards;
  for (int k = 1; k <= of; ++k) {
    const std::string file = (dir / ("shard-" + std::to_string(k) + ".json")).string();
    const CommandRun part = coba_run("gap " + study + " --shard " + std::to_string(k) + "/" + std::to_string(of) + " --shard-file " + file);
    EXPECT_TRUE(contains(part.output, "shard " + std::to_string(k) + "/" + std::to_string(of))) << part.output;
    shards = file + " " + shards;  // in reverse: any order merges
  }
  const CommandRun merged = coba_run("merge " + shards + "--csv " + (dir / "merged.csv").string() + " --plot " + (dir / "merged.svg").string());
  ASSERT_EQ(merged.code, code) << merged.err;
  EXPECT_EQ(without_seconds(slurp(dir / "merged.csv")), without_seconds(slurp(dir / "single.csv")));
  EXPECT_EQ(slurp(dir / "merged.svg"), slurp(dir / "single.svg"));
  EXPECT_EQ(without_timing(merged.output), without_timing(single.output));
  EXPECT_FALSE(merged.output.empty());
}

TEST(ShardCli, GapShardsMergeToTheSingleRun) {
  const fs::path dir = fresh("gap");
  expect_shards_merge_to_the_single_run(dir, "--count 30 --seed 5 --methods coba,greedy --jobs 2", 3, 0);
}

TEST(ShardCli, GapShardsOfFilesMergeToTheSingleRunUnreadableIncluded) {
  const fs::path dir = fresh("files");
  const fs::path instances = dir / "instances";
  fs::create_directories(instances);
  ASSERT_EQ(coba_run("gen --count 7 --seed 3 -o " + (instances / "i").string()).code, 0);
  std::ofstream(instances / "broken.json") << "{\"format\": \"coba-instance 1\",\n";
  // The unreadable file makes both exit 2, and both print it.
  expect_shards_merge_to_the_single_run(dir, "--instances " + instances.string() + " --methods coba", 3, 2);
  const CommandRun merged = coba_run("merge " + (dir / "shard-1.json").string() + " " + (dir / "shard-2.json").string() + " " +
                                     (dir / "shard-3.json").string());
  EXPECT_TRUE(contains(merged.err, "coba merge: skipped: ")) << merged.err;
  EXPECT_TRUE(contains(merged.err, "broken.json")) << merged.err;
}

TEST(ShardCli, SweepShardsMergeToTheSingleSweep) {
  const fs::path dir = fresh("sweep");
  // Figure 9 and the ablation, which shards name "ablation".
  const std::string sweep = "sweep --figure 9,ablation --runs 2 --steps 300 --jobs 2 --no-plot ";
  ASSERT_EQ(coba_run(sweep + "--out " + (dir / "single").string()).code, 0);
  for (const char* k : {"1", "2"}) {
    const CommandRun part = coba_run(sweep + "--out " + (dir / "runs").string() + " --shard " + k + "/2 --shard-file " +
                                     (dir / (std::string("s") + k + ".json")).string());
    ASSERT_EQ(part.code, 0) << part.err;
    EXPECT_TRUE(contains(part.output, "runs [")) << part.output;
    EXPECT_FALSE(fs::exists(dir / "runs" / "fig9.csv"));  // a shard draws no figure
  }
  const CommandRun merged = coba_run("merge " + (dir / "s2.json").string() + " " + (dir / "s1.json").string() + " --no-plot -o " +
                                     (dir / "single-merged").string());
  ASSERT_EQ(merged.code, 0) << merged.err;
  EXPECT_TRUE(contains(merged.output, "csv: ")) << merged.output;
  EXPECT_EQ(slurp(dir / "single-merged" / "fig9.csv"), slurp(dir / "single" / "fig9.csv"));
  EXPECT_EQ(slurp(dir / "single-merged" / "ablation.csv"), slurp(dir / "single" / "ablation.csv"));
  EXPECT_EQ(slurp(dir / "single-merged" / "ablation.md"), slurp(dir / "single" / "ablation.md"));
  EXPECT_TRUE(contains(slurp(dir / "s1.json"), R"("figures":[9,"ablation"])"));
  std::string script = slurp(dir / "single-merged" / "fig9.gp");
  for (std::size_t at; (at = script.find("single-merged")) != std::string::npos;) script.replace(at, 13, "single");
  EXPECT_EQ(script, slurp(dir / "single" / "fig9.gp"));
  // Shards of another sweep (other steps) are refused.
  ASSERT_EQ(coba_run("sweep --figure 9 --runs 2 --steps 301 --jobs 2 --no-plot --out " + (dir / "runs").string() +
                     " --shard 2/2 --shard-file " + (dir / "other.json").string())
                .code,
            0);
  const CommandRun mixed = coba_run("merge " + (dir / "s1.json").string() + " " + (dir / "other.json").string() + " -o " +
                                    (dir / "x").string());
  EXPECT_EQ(mixed.code, 2);
  EXPECT_TRUE(contains(mixed.err, "are shards of different sweeps (their spec differs at /spec/")) << mixed.err;
  const CommandRun missing = coba_run("merge " + (dir / "s1.json").string() + " -o " + (dir / "x").string());
  EXPECT_EQ(missing.code, 2);
  EXPECT_TRUE(contains(missing.err, "shard 2 of 2 is missing")) << missing.err;
}

TEST(ShardCli, BadShardsAndBadShardOptionsExitTwo) {
  const fs::path dir = fresh("errors");
  for (const char* bad : {"0/3", "4/3", "x", "1/0", "2"}) {
    const CommandRun r = coba_run("gap --count 3 --shard " + std::string(bad) + " --shard-file " + (dir / "s.json").string());
    EXPECT_EQ(r.code, 2) << bad;
    EXPECT_TRUE(contains(r.err, "coba gap: --shard: expected K/N")) << r.err;
  }
  EXPECT_TRUE(contains(coba_run("gap --count 3 --shard 1/2").err, "--shard needs --shard-file"));
  EXPECT_TRUE(contains(coba_run("sweep --figure 9 --shard 1/0 --shard-file x.json --out " + dir.string()).err, "coba sweep: --shard:"));
  EXPECT_TRUE(contains(coba_run("gap --count 3 --shard-file " + (dir / "s.json").string()).err, "give --shard K/N too"));

  const std::string s1 = (dir / "a1.json").string(), s2 = (dir / "a2.json").string(), b2 = (dir / "b2.json").string();
  ASSERT_EQ(coba_run("gap --count 6 --methods greedy --shard 1/2 --shard-file " + s1).code, 0);
  ASSERT_EQ(coba_run("gap --count 6 --methods greedy --shard 2/2 --shard-file " + s2).code, 0);
  ASSERT_EQ(coba_run("gap --count 6 --methods coba --shard 2/2 --shard-file " + b2).code, 0);
  const CommandRun foreign = coba_run("merge " + s1 + " " + b2);
  EXPECT_EQ(foreign.code, 2);
  EXPECT_TRUE(contains(foreign.err, s1 + " and " + b2 + " are shards of different studies (their spec differs at /spec/methods/0"))
      << foreign.err;
  const CommandRun missing = coba_run("merge " + s2);
  EXPECT_EQ(missing.code, 2);
  EXPECT_TRUE(contains(missing.err, "shard 1 of 2 is missing")) << missing.err;
  const CommandRun twice = coba_run("merge " + s1 + " " + s2 + " " + s2);
  EXPECT_EQ(twice.code, 2);
  EXPECT_TRUE(contains(twice.err, "shard 2 of 2 is given twice")) << twice.err;

  // A damaged field: the file and the JSON pointer.
  std::string text = slurp(s2);
  const std::size_t at = text.find("\"outcome\":\"");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 11, "\"outcome\":\"x");
  const std::string damaged = (dir / "damaged.json").string();
  std::ofstream(damaged) << text;
  const CommandRun corrupt = coba_run("merge " + s1 + " " + damaged);
  EXPECT_EQ(corrupt.code, 2);
  EXPECT_TRUE(contains(corrupt.err, damaged + ": at /result/rows/0/outcome: expected one of")) << corrupt.err;
  std::ofstream(dir / "cut.json") << text.substr(0, text.size() / 2);
  const CommandRun cut = coba_run("merge " + s1 + " " + (dir / "cut.json").string());
  EXPECT_EQ(cut.code, 2);
  EXPECT_TRUE(contains(cut.err, "cut.json")) << cut.err;
  const CommandRun not_shard = coba_run("merge " + std::string(COBA_SOURCE_DIR) + "/data/examples/fig3/instance.json");
  EXPECT_EQ(not_shard.code, 2);
  EXPECT_TRUE(contains(not_shard.err, "at /format: expected \"coba-gap-shard\" or \"coba-sweep-shard\"")) << not_shard.err;
  EXPECT_EQ(coba_run("merge " + s1 + " " + s2 + " -o " + (dir / "out").string()).code, 2);  // -o is for sweep shards
}

}  // namespace
