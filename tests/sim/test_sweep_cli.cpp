// `coba sweep` as a user runs it: the CSV's columns and rows, the ablation's
// table, resuming after
// part of the results is lost (only the missing runs are computed, the numbers
// are the same), stale results recomputed, bad options exit 2.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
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

CommandRun sweep(const std::string& args) {
  return coba::testing::run_command(std::string(COBA_EXE) + " sweep " + args, coba::testing::Stderr::Separate);
}

fs::path fresh(const std::string& name) {
  const auto dir = fs::path(COBA_BINARY_DIR) / "sweep-cli-test" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}



std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

const std::string kTiny = " --runs 2 --steps 3000 --jobs 2 --no-plot --out ";

TEST(SweepCli, WritesOneCsvRowPerPointAndApproach) {
  const fs::path dir = fresh("rows");
  const CommandRun r = sweep("--figure 8,9 --progress" + kTiny + dir.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(contains(r.output, "runs_total: 58\n")) << r.output;  // 8 points x 3 approaches x 2 + 5 x 1 x 2
  EXPECT_TRUE(contains(r.output, "runs_computed: 58\n")) << r.output;
  EXPECT_TRUE(contains(r.err, "58/58 runs")) << r.err;  // the progress bar, asked for

  const auto rows = lines(slurp(dir / "fig8.csv"));
  ASSERT_EQ(rows.size(), 1U + 8U * 3U);
  EXPECT_EQ(rows[0],
            "figure,parameter,point,label,x,social_entropy,approach,runs,nct_mean,nct_stddev,nct_ci95,nft_mean,nft_stddev,nft_ci95,"
            "sites_issued_mean,sites_discovered_mean,candidate_absent_mean,indirect_awards_mean,mean_subnetworks_mean,"
            "open_mean,open_stddev,open_ci95,success_pct_mean,success_pct_stddev,success_pct_ci95,"
            "pairs_traderbots,dnct_traderbots_mean,dnct_traderbots_ci95,dnft_traderbots_mean,dnft_traderbots_ci95,"
            "success_pairs_traderbots,dsuccess_pct_traderbots_mean,dsuccess_pct_traderbots_ci95,"
            "pairs_cobos,dnct_cobos_mean,dnct_cobos_ci95,dnft_cobos_mean,dnft_cobos_ci95,"
            "success_pairs_cobos,dsuccess_pct_cobos_mean,dsuccess_pct_cobos_ci95");
  EXPECT_EQ(rows[1].rfind("8,composition,0,9/9/2,0,1.3690,coba,2,", 0), 0U) << rows[1];
  EXPECT_EQ(rows[2].rfind("8,composition,0,9/9/2,0,1.3690,traderbots,2,", 0), 0U) << rows[2];
  EXPECT_EQ(rows[24].rfind("8,composition,7,2/2/16,7,0.9219,cobos,2,", 0), 0U) << rows[24];
  const auto rows9 = lines(slurp(dir / "fig9.csv"));
  ASSERT_EQ(rows9.size(), 1U + 5U);  // CoBA only
  EXPECT_EQ(rows9[3].rfind("9,mu1,2,300,300,", 0), 0U) << rows9[3];
  EXPECT_TRUE(fs::exists(dir / "fig8.gp"));
  EXPECT_FALSE(fs::exists(dir / "fig8.png"));  // --no-plot
  // Accounting: the open sites are what NCT and NFT leave of the issued ones,
  // and the percentage of successful sites lies in [0, 100].
  for (std::size_t k = 1; k < rows.size(); ++k) {
    std::vector<std::string> cells;
    std::istringstream row(rows[k]);
    for (std::string cell; std::getline(row, cell, ',');) cells.push_back(cell);
    ASSERT_EQ(std::count(rows[k].begin(), rows[k].end(), ','), 40) << rows[k];
    ASSERT_GE(cells.size(), 25U) << rows[k];
    // The paired columns: on CoBA's rows only, over both runs (getline drops
    // the empty cell after the last comma of a baseline's row).
    EXPECT_EQ(cells.size(), cells[6] == "coba" ? 41U : 40U) << rows[k];
    if (cells[6] != "coba") {
      EXPECT_TRUE(std::all_of(cells.begin() + 25, cells.end(), [](const std::string& c) { return c.empty(); })) << rows[k];
    }
    if (cells[6] == "coba") {
      EXPECT_EQ(cells[25], "2") << rows[k];
    }
    EXPECT_NEAR(std::stod(cells[19]), std::stod(cells[14]) - std::stod(cells[8]) - std::stod(cells[11]), 1e-9) << rows[k];
    EXPECT_GE(std::stod(cells[22]), 0.0) << rows[k];
    EXPECT_LE(std::stod(cells[22]), 100.0) << rows[k];
  }
  // Figure 8 is the paper's percentage of successful tasks: its panel comes
  // first (CSV column 23), and the paired differences below (CoBA − TraderBots'
  // in columns 32 and 33); Figure 9 has only NCT and NFT, and no paired row.
  const std::string script8 = slurp(dir / "fig8.gp"), script9 = slurp(dir / "fig9.gp");
  EXPECT_TRUE(contains(script8, "set multiplot layout 2,3 ")) << script8;
  EXPECT_TRUE(contains(script8, "'successful sites (% of issued), mean ± sd'")) << script8;
  EXPECT_TRUE(contains(script8, "):23:24 with")) << script8;
  EXPECT_TRUE(contains(script8, "):32:33 with")) << script8;
  EXPECT_TRUE(contains(script9, "set multiplot layout 1,2 ")) << script9;
  EXPECT_FALSE(contains(script9, "successful")) << script9;
  EXPECT_FALSE(contains(script9, "CoBA − ")) << script9;
  for (std::size_t k = 1; k < rows9.size(); ++k) EXPECT_TRUE(rows9[k].ends_with(std::string(16, ','))) << rows9[k];
}

TEST(SweepCli, TheAblationIsAFigureOfVariantsWithItsTable) {
  const fs::path dir = fresh("ablation");
  const CommandRun r = sweep("--figures ablation --runs 2 --steps 2000 --jobs 2 --no-plot --out " + dir.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(contains(r.output, "runs_total: 54\n")) << r.output;  // 9 variants x 3 approaches x 2
  EXPECT_TRUE(contains(r.output, "table: " + (dir / "ablation.md").string() + "\n")) << r.output;
  EXPECT_TRUE(fs::exists(dir / "ablation" / "runs" / "p8-cobos-r1.json"));
  EXPECT_TRUE(fs::exists(dir / "ablation.gp"));
  const std::vector<std::string> labels = {"as read",      "urgency off",  "idle bidders only",    "idle relays only", "auctioneer never relays", "leaf bids only",
                                           "sections 2x2", "sections 3x3", "model before issue 19"};
  const auto rows = lines(slurp(dir / "ablation.csv"));
  ASSERT_EQ(rows.size(), 1U + 9U * 3U);
  EXPECT_TRUE(rows[0].ends_with(",success_pairs_cobos,dsuccess_pct_cobos_mean,dsuccess_pct_cobos_ci95")) << rows[0];
  for (std::size_t p = 0; p < labels.size(); ++p) {
    const std::string head = "ablation,variant," + std::to_string(p) + "," + labels[p] + "," + std::to_string(p) + ",";
    EXPECT_EQ(rows[1 + 3 * p].rfind(head, 0), 0U) << rows[1 + 3 * p];
    EXPECT_TRUE(contains(rows[1 + 3 * p], ",coba,2,")) << rows[1 + 3 * p];
    EXPECT_TRUE(contains(rows[2 + 3 * p], ",traderbots,2,")) << rows[2 + 3 * p];
    EXPECT_TRUE(contains(rows[3 + 3 * p], ",cobos,2,")) << rows[3 + 3 * p];
  }
  const auto md = lines(slurp(dir / "ablation.md"));
  const auto table = std::find_if(md.begin(), md.end(), [](const std::string& l) { return l.starts_with("| variant |"); });
  ASSERT_NE(table, md.end()) << slurp(dir / "ablation.md");
  EXPECT_EQ(*table,
            "| variant | switches | runs | NCT CoBA | NCT TraderBots | NCT COBOS | NFT CoBA | NFT TraderBots | NFT COBOS "
            "| ΔNCT CoBA − TraderBots | ΔNCT CoBA − COBOS | ΔNFT CoBA − TraderBots | ΔNFT CoBA − COBOS |");
  ASSERT_EQ(md.end() - table, 2 + 9);
  for (std::size_t p = 0; p < labels.size(); ++p) {
    const std::string& row = *(table + 2 + static_cast<std::ptrdiff_t>(p));
    EXPECT_EQ(row.rfind("| " + labels[p] + " | ", 0), 0U) << row;
    EXPECT_TRUE(contains(row, " ± ")) << row;
    EXPECT_EQ(std::count(row.begin(), row.end(), '|'), 14) << row;
  }
  EXPECT_TRUE(contains(*(table + 3), "| site.urgent_fraction 0 | 2 |")) << *(table + 3);
}

TEST(SweepCli, ResumesOnlyWhatIsMissingWithTheSameNumbers) {
  const fs::path dir = fresh("resume");
  ASSERT_EQ(sweep("--figure 8" + kTiny + dir.string()).code, 0);
  const std::string first = slurp(dir / "fig8.csv");
  // Lose five results, as an interrupted sweep would never have written them.
  int removed = 0;
  for (const auto& e : fs::directory_iterator(dir / "fig8" / "runs")) {
    if (removed == 5) break;
    fs::remove(e.path());
    ++removed;
  }
  fs::remove(dir / "fig8.csv");
  const CommandRun again = sweep("--figure 8" + kTiny + dir.string());
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_TRUE(contains(again.output, "runs_reused: 43\n")) << again.output;
  EXPECT_TRUE(contains(again.output, "runs_computed: 5\n")) << again.output;
  EXPECT_EQ(slurp(dir / "fig8.csv"), first);

  // Results of another run length are stale: all computed again.
  const CommandRun other = sweep("--figure 8 --runs 2 --steps 3001 --jobs 2 --no-plot --out " + dir.string());
  ASSERT_EQ(other.code, 0) << other.err;
  EXPECT_TRUE(contains(other.output, "runs_reused: 0\n")) << other.output;
}

TEST(SweepCli, DrawsNoProgressBarIntoAPipeOrAFile) {
  // stderr is a file here, as in a log or `2>&1 | tee`: no "\r" redraws.
  const fs::path dir = fresh("quiet");
  const CommandRun r = sweep("--figure 9 --runs 1 --steps 200 --jobs 2 --no-plot --out " + dir.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_FALSE(contains(r.err, "\r")) << r.err;
  EXPECT_FALSE(contains(r.err, "runs (")) << r.err;
  EXPECT_EQ(r.err, "");
}

TEST(SweepCli, PrintsTheSeedAsAnInteger) {
  const fs::path dir = fresh("seed");
  const CommandRun r = sweep("--figure 9 --runs 1 --steps 100 --jobs 2 --no-plot --seed 12345678901234567 --out " + dir.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(contains(r.output, "seed: 12345678901234567\n")) << r.output;
}

TEST(SweepCli, SizesBeyondTheLimitsAreRefused) {
  const fs::path dir = fresh("limits");
  const CommandRun runs = sweep("--figure 9 --runs 10001 --out " + dir.string());
  EXPECT_EQ(runs.code, 2);
  EXPECT_TRUE(contains(runs.err, "--runs")) << runs.err;
  const CommandRun steps = sweep("--figure 9 --steps 1000000001 --out " + dir.string());
  EXPECT_EQ(steps.code, 2);
  EXPECT_TRUE(contains(steps.err, "--steps")) << steps.err;
  // Figure 6 at λ = 10 per 10,000 steps over 10⁹ steps: a million sites a run.
  const CommandRun sites = sweep("--figure 6 --steps 1000000000 --out " + dir.string());
  EXPECT_EQ(sites.code, 2);
  EXPECT_TRUE(contains(sites.err, "at /arrivals/lambda: ")) << sites.err;
}

TEST(SweepCli, DrawsThePngWithGnuplot) {
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0) GTEST_SKIP() << "gnuplot not installed (scripts/setup.sh installs it)";
  const fs::path dir = fresh("png");
  // 300 steps: hardly a site fails, so every NFT is 0 (once gnuplot's "empty
  // y range" warning), and so is every paired difference of the ablation.
  const CommandRun r = sweep("--figure 9,ablation --runs 2 --steps 300 --jobs 2 --out " + dir.string());
  ASSERT_EQ(r.code, 0) << r.err << r.output;
  EXPECT_FALSE(contains(r.output + r.err, "arning")) << r.output << r.err;
  EXPECT_FALSE(contains(r.output + r.err, "empty y range")) << r.output << r.err;
  EXPECT_FALSE(fs::exists(dir / "fig9.gp.log"));
  const std::string png = slurp(dir / "fig9.png");
  ASSERT_GT(png.size(), 1000U);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  EXPECT_FALSE(fs::exists(dir / "fig9.png.part"));
  EXPECT_EQ(slurp(dir / "ablation.png").substr(1, 3), "PNG");
}

TEST(SweepCli, BadOptionsExitTwoWithAMessage) {
  const fs::path dir = fresh("bad");
  const CommandRun four = sweep("--figure 4 --out " + dir.string());
  EXPECT_EQ(four.code, 2);
  EXPECT_TRUE(contains(four.err, "--figure: expected 5, 6, 7, 8, 9 or ablation, not 4")) << four.err;
  const CommandRun named = sweep("--figures fig5 --out " + dir.string());
  EXPECT_EQ(named.code, 2);
  EXPECT_TRUE(contains(named.err, "--figure: expected 5, 6, 7, 8, 9 or ablation, not fig5")) << named.err;
  EXPECT_EQ(sweep("--out " + dir.string()).code, 2);  // --figure is required
  const CommandRun zero = sweep("--figure 5 --runs 0 --out " + dir.string());
  EXPECT_EQ(zero.code, 2);
  EXPECT_TRUE(contains(zero.err, "--runs")) << zero.err;
  EXPECT_EQ(sweep("--figure 5 --steps -3 --out " + dir.string()).code, 2);
  const fs::path bad = dir / "bad.json";
  std::ofstream(bad) << R"({"format": "coba-sim-config 1", "arrivals": {"lambda": -1}})";
  const CommandRun config = sweep("--figure 6 --config " + bad.string() + " --out " + dir.string());
  EXPECT_EQ(config.code, 2);
  EXPECT_TRUE(contains(config.err, "bad.json: at /arrivals/lambda")) << config.err;
}

}  // namespace
