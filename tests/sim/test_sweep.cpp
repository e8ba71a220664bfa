// sim/sweep and sim/sweep_report: the figures' axes (Table 2's compositions
// and entropies), the ablation's variants, the summaries (mean, sample
// deviation, 95 % interval), the paired differences CoBA − baseline, the
// fingerprint of a run, and parallel_for doing every index once.
#include <gtest/gtest.h>

#include <rapidcheck/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <map>
#include <new>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "coba/sim/simulation.hpp"
#include "coba/sim/sweep.hpp"
#include "coba/sim/sweep_report.hpp"

namespace coba::sim {
namespace {

TEST(Sweep, FiguresVaryOneParameterOfTheBase) {
  const SimConfig base;
  for (const int n : kFigureNumbers) {
    const auto f = make_figure(n, base);
    ASSERT_TRUE(f) << n;
    EXPECT_FALSE(f->points.empty());
    for (const SweepPoint& p : f->points) EXPECT_TRUE(validate(p.config).empty()) << n << " " << p.label;
  }
  EXPECT_FALSE(make_figure(4, base));
  EXPECT_FALSE(make_figure(10, base));

  const auto f5 = make_figure(5, base);
  for (const SweepPoint& p : f5->points) {
    EXPECT_EQ(p.config.robot_count(), static_cast<int>(p.x)) << p.label;
    EXPECT_EQ(p.config.types[0].count, p.config.types[2].count) << p.label;  // equal thirds
  }
  const auto f6 = make_figure(6, base);
  EXPECT_EQ(f6->points.front().config.arrivals.lambda, 4.0);
  EXPECT_EQ(f6->points.back().config.arrivals.lambda, 10.0);
  const auto f7 = make_figure(7, base);
  EXPECT_EQ(f7->points.front().config.comm.mu2, 80.0);
  EXPECT_EQ(f7->points.back().config.comm.mu2, 200.0);
  EXPECT_TRUE(std::any_of(f7->points.begin(), f7->points.end(), [](const SweepPoint& p) { return p.config.comm.mu2 == 180.0; }));
  const auto f9 = make_figure(9, base);
  EXPECT_EQ(f9->approaches, std::vector<Approach>{Approach::Coba});  // Figure 9 shows CoBA only
  EXPECT_EQ(f5->approaches.size(), 3U);
  // Everything else stays the base's.
  EXPECT_EQ(write_config([&] {
              SimConfig c = f7->points[2].config;
              c.comm.mu2 = base.comm.mu2;
              return c;
            }()),
            write_config(base));
}

TEST(Sweep, Figure8IsTable2) {
  const auto f = make_figure(8, SimConfig{});
  ASSERT_EQ(f->points.size(), 8U);
  const std::vector<std::string> labels = {"9/9/2", "8/8/4", "7/7/6", "6/6/8", "5/5/10", "4/4/12", "3/3/14", "2/2/16"};
  const std::vector<double> entropy = {1.37, 1.52, 1.58, 1.57, 1.50, 1.37, 1.18, 0.92};
  for (std::size_t k = 0; k < 8; ++k) {
    EXPECT_EQ(f->points[k].label, labels[k]);
    EXPECT_EQ(f->points[k].config.robot_count(), 20);
    EXPECT_NEAR(f->points[k].social_entropy, entropy[k], 0.005) << labels[k];
  }
}

TEST(Sweep, SummaryIsMeanSampleDeviationAndStudentInterval) {
  const std::vector<double> v = {1, 2, 3, 4};
  const Summary s = summarize(v);
  EXPECT_EQ(s.n, 4);
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_NEAR(s.stddev, std::sqrt(5.0 / 3.0), 1e-12);
  EXPECT_NEAR(s.ci95, 3.182 * std::sqrt(5.0 / 3.0) / 2.0, 1e-12);
  const std::vector<double> one = {7};
  EXPECT_EQ(summarize(one).ci95, 0.0);
  EXPECT_EQ(summarize(std::vector<double>{}).n, 0);
  EXPECT_NEAR(student_t975(1), 12.706, 1e-9);
  EXPECT_NEAR(student_t975(19), 2.093, 1e-9);
  EXPECT_NEAR(student_t975(31), 2.0395, 1e-3);
  EXPECT_NEAR(student_t975(100), 1.984, 1e-3);
  EXPECT_NEAR(student_t975(100000), 1.960, 1e-3);
}

TEST(Sweep, ARunIsItsSeedsSimulationAndItsFingerprintNamesIt) {
  const auto f = make_figure(7, SimConfig{});
  const SweepRun run{1, 2, Approach::Cobos};
  const SweepRunResult r = run_sweep_point(*f, run, 2000, 10);
  SimConfig c = f->points[1].config;
  c.approach = Approach::Cobos;
  const RunResult direct = run_simulation(c, {.seed = 12, .steps = 2000, .trace = false});
  EXPECT_EQ(r.nct, direct.stats.nct);
  EXPECT_EQ(r.nft, direct.stats.nft);
  EXPECT_EQ(r.sites_issued, direct.stats.sites_issued);
  EXPECT_EQ(r, run_sweep_point(*f, run, 2000, 10));

  const std::string fp = run_fingerprint(*f, run, 2000, 10);
  EXPECT_EQ(fp.size(), 16U);
  EXPECT_EQ(fp, run_fingerprint(*f, run, 2000, 10));
  EXPECT_NE(fp, run_fingerprint(*f, run, 2001, 10));
  EXPECT_NE(fp, run_fingerprint(*f, run, 2000, 11));
  EXPECT_NE(fp, run_fingerprint(*f, {1, 3, Approach::Cobos}, 2000, 10));
  EXPECT_NE(fp, run_fingerprint(*f, {2, 2, Approach::Cobos}, 2000, 10));
  EXPECT_NE(fp, run_fingerprint(*f, {1, 2, Approach::Coba}, 2000, 10));
}

TEST(Sweep, RunsArePointMajorThenApproachThenRun) {
  const auto f = make_figure(8, SimConfig{});
  const auto runs = sweep_runs(*f, 3);
  ASSERT_EQ(runs.size(), 8U * 3U * 3U);
  EXPECT_EQ(runs[0].point, 0U);
  EXPECT_EQ(runs[0].approach, Approach::Coba);
  EXPECT_EQ(runs[3].approach, Approach::TraderBots);
  EXPECT_EQ(runs[2].run, 2);
  EXPECT_EQ(runs[9].point, 1U);
}

TEST(Sweep, FiguresAreNamedAndTheirFilesByTheirStem) {
  const SimConfig base;
  for (const int n : kFigureNumbers) {
    const auto f = make_figure(std::to_string(n), base);
    ASSERT_TRUE(f) << n;
    EXPECT_EQ(f->number, n);
    EXPECT_EQ(f->name, std::to_string(n));
    EXPECT_EQ(figure_stem(*f), "fig" + std::to_string(n));
    EXPECT_EQ(write_config(f->points[0].config), write_config(make_figure(n, base)->points[0].config));
  }
  const auto a = make_figure("ablation", base);
  ASSERT_TRUE(a);
  EXPECT_EQ(a->number, 0);
  EXPECT_EQ(figure_stem(*a), "ablation");
  EXPECT_EQ(a->parameter, "variant");
  EXPECT_EQ(a->approaches, (std::vector<Approach>{Approach::Coba, Approach::TraderBots, Approach::Cobos}));
  for (const char* bad : {"4", "10", "fig5", "Ablation", ""}) EXPECT_FALSE(make_figure(std::string_view(bad), base)) << bad;
}

/// write_config's members, object by object down to the leaves (an array is one leaf).
std::map<std::string, std::string> members(const SimConfig& c) {
  std::map<std::string, std::string> out;
  const auto walk = [&](auto&& self, const nlohmann::json& j, const std::string& at) -> void {
    if (!j.is_object()) {
      out[at] = j.dump();
      return;
    }
    for (const auto& [key, value] : j.items()) self(self, value, at + "/" + key);
  };
  walk(walk, nlohmann::json::parse(write_config(c)), "");
  return out;
}

std::set<std::string> differing(const SimConfig& a, const SimConfig& b) {
  const auto ma = members(a), mb = members(b);
  std::set<std::string> out;
  for (const auto& [at, value] : ma) {
    if (!mb.contains(at) || mb.at(at) != value) out.insert(at);
  }
  for (const auto& [at, value] : mb) {
    if (!ma.contains(at)) out.insert(at);
  }
  return out;
}

TEST(Sweep, EachAblationVariantSetsExactlyItsSwitches) {
  // A base with every switch at issue 19's readings (and a grid of sections
  // the variants' are not), so that each switch a variant sets shows.
  SimConfig read;
  read.site.urgent_fraction = 0.5;
  read.coordination.busy_bidders = true;
  read.coordination.busy_relays = true;
  read.coordination.auctioneer_relays = true;
  read.coordination.inner_bids = true;
  read.comm.sections = {4, 2};
  ASSERT_TRUE(validate(read).empty());
  const std::string urgent = "/site/urgent_fraction", bidders = "/coordination/busy_bidders", relays = "/coordination/busy_relays",
                    auctioneer = "/coordination/auctioneer_relays", inner = "/coordination/inner_bids",
                    sections = "/communication/sections";
  const std::vector<std::pair<std::string, std::set<std::string>>> expected = {
      {"as read", {}},
      {"urgency off", {urgent}},
      {"idle bidders only", {bidders}},
      {"idle relays only", {relays}},
      {"auctioneer never relays", {auctioneer}},
      {"leaf bids only", {inner}},
      {"sections 2x2", {sections}},
      {"sections 3x3", {sections}},
      {"model before issue 19", {urgent, bidders, relays, auctioneer, inner, sections}},
  };
  const auto f = make_figure("ablation", read);
  ASSERT_TRUE(f);
  ASSERT_EQ(f->points.size(), expected.size());
  ASSERT_EQ(ablation_variants().size(), expected.size());
  for (std::size_t k = 0; k < expected.size(); ++k) {
    const SweepPoint& p = f->points[k];
    EXPECT_EQ(p.label, expected[k].first);
    EXPECT_EQ(ablation_variants()[k].label, expected[k].first);
    EXPECT_EQ(p.x, static_cast<double>(k));
    EXPECT_TRUE(validate(p.config).empty()) << p.label;
    EXPECT_EQ(differing(read, p.config), expected[k].second) << p.label;
  }
  // The values set are the model before issue 19's (and the sections' grids).
  EXPECT_EQ(f->points[1].config.site.urgent_fraction, 0.0);
  EXPECT_FALSE(f->points[2].config.coordination.busy_bidders);
  EXPECT_FALSE(f->points[3].config.coordination.busy_relays);
  EXPECT_FALSE(f->points[4].config.coordination.auctioneer_relays);
  EXPECT_FALSE(f->points[5].config.coordination.inner_bids);
  EXPECT_EQ(f->points[6].config.comm.sections, (std::array<int, 2>{2, 2}));
  EXPECT_EQ(f->points[7].config.comm.sections, (std::array<int, 2>{3, 3}));
  const SimConfig& before = f->points[8].config;
  EXPECT_EQ(before.site.urgent_fraction, 0.0);
  EXPECT_FALSE(before.coordination.busy_bidders || before.coordination.busy_relays || before.coordination.auctioneer_relays ||
               before.coordination.inner_bids);
  EXPECT_EQ(before.comm.sections, (std::array<int, 2>{1, 1}));

  // A run's fingerprint differs between two variants exactly where their
  // configs do. Over the defaults (the model as read) every variant is
  // another config; over the model before issue 19 only the sections'
  // variants are.
  const auto before_figure = make_figure("ablation", before);
  for (const SimConfig& base : {read, SimConfig{}, before}) {
    const auto g = make_figure("ablation", base);
    for (std::size_t i = 0; i < g->points.size(); ++i) {
      for (std::size_t j = 0; j < g->points.size(); ++j) {
        const bool same = write_config(g->points[i].config) == write_config(g->points[j].config);
        for (const Approach a : g->approaches) {
          EXPECT_EQ(run_fingerprint(*g, {i, 1, a}, 2000, 7) == run_fingerprint(*g, {j, 1, a}, 2000, 7), same)
              << g->points[i].label << " / " << g->points[j].label;
        }
      }
    }
  }
  const auto defaults = make_figure("ablation", SimConfig{});
  for (std::size_t k = 1; k < defaults->points.size(); ++k) {
    EXPECT_NE(run_fingerprint(*defaults, {0, 0, Approach::Coba}, 2000, 7), run_fingerprint(*defaults, {k, 0, Approach::Coba}, 2000, 7))
        << defaults->points[k].label;
  }
  EXPECT_EQ(run_fingerprint(*before_figure, {0, 0, Approach::Coba}, 2000, 7), run_fingerprint(*before_figure, {8, 0, Approach::Coba}, 2000, 7));
}

SweepRunResult result(std::int64_t nct, std::int64_t nft, std::int64_t issued) {
  SweepRunResult r;
  r.nct = nct;
  r.nft = nft;
  r.sites_issued = issued;
  return r;
}

// Run k of CoBA against run k of the baseline; run 2 of CoBA issued no site,
// so it has no percentage and its pair is left out of success_pct alone.
const std::vector<SweepRunResult> kCoba = {result(10, 2, 12), result(8, 1, 10), result(0, 0, 0), result(5, 0, 5)};
const std::vector<SweepRunResult> kBaseline = {result(7, 3, 12), result(8, 0, 10), result(1, 0, 1), result(3, 1, 5)};

TEST(Sweep, PairedDifferencesAreRunByRun) {
  const PairedDifference d = paired_difference(kCoba, kBaseline);
  // ΔNCT = 3, 0, -1, 2: mean 1, squared deviations 4 + 1 + 4 + 1 = 10.
  EXPECT_EQ(d.nct.n, 4);
  EXPECT_DOUBLE_EQ(d.nct.mean, 1.0);
  EXPECT_NEAR(d.nct.ci95, 3.182 * std::sqrt(10.0 / 3.0) / 2.0, 1e-12);
  // ΔNFT = -1, 1, 0, -1: mean -1/4, squared deviations 9/16 + 25/16 + 1/16 + 9/16 = 11/4.
  EXPECT_EQ(d.nft.n, 4);
  EXPECT_DOUBLE_EQ(d.nft.mean, -0.25);
  EXPECT_NEAR(d.nft.ci95, 3.182 * std::sqrt(11.0 / 12.0) / 2.0, 1e-12);
  // Δsuccess = 100·10/12 − 100·7/12 = 25, 80 − 80 = 0, (run 2 skipped), 100 − 60 = 40:
  // mean 65/3, sample variance 1225/3, so ci95 = t(2) · (35/√3) / √3.
  EXPECT_EQ(d.success_pct.n, 3);
  EXPECT_NEAR(d.success_pct.mean, 65.0 / 3.0, 1e-12);
  EXPECT_NEAR(d.success_pct.stddev, 35.0 / std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(d.success_pct.ci95, 4.303 * 35.0 / 3.0, 1e-12);
  // A baseline's run without a site is skipped as well; NCT and NFT keep the pair.
  const std::vector<SweepRunResult> one = {result(1, 0, 1)}, none = {result(0, 0, 0)};
  const PairedDifference e = paired_difference(one, none);
  EXPECT_EQ(e.nct.n, 1);
  EXPECT_EQ(e.nct.mean, 1.0);
  EXPECT_EQ(e.success_pct.n, 0);
}

std::vector<std::string> cells(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  for (const char c : line) {
    if (c == ',') {
      out.push_back(cell);
      cell.clear();
    } else {
      cell += c;
    }
  }
  out.push_back(cell);
  return out;
}

TEST(Sweep, TheCsvHoldsThePairedDifferencesOnCobasRows) {
  // One point of Figure 6, four runs per approach: CoBA and TraderBots as
  // above, COBOS equal to CoBA (every difference 0).
  auto f = make_figure(6, SimConfig{});
  f->points.resize(1);
  const std::vector<Figure> figures = {*f};
  const std::vector<PlannedRun> plan = plan_sweep(figures, 4, 100, 1);
  std::vector<SweepRunResult> results;
  for (const PlannedRun& p : plan) {
    results.push_back((p.run.approach == Approach::TraderBots ? kBaseline : kCoba)[static_cast<std::size_t>(p.run.run)]);
  }
  const FigureFiles files = figure_files(figures[0], 0, plan, results, "f.csv", "f.png");
  EXPECT_TRUE(files.markdown.empty());  // the ablation's only
  std::istringstream in(files.csv);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) rows.push_back(cells(line));
  ASSERT_EQ(rows.size(), 4U);
  const std::vector<std::string>& head = rows[0];
  ASSERT_EQ(head.size(), 41U);
  EXPECT_EQ(head[24], "success_pct_ci95");  // the older columns first, unchanged
  const std::vector<std::string> paired = {"pairs_traderbots",      "dnct_traderbots_mean",      "dnct_traderbots_ci95",
                                           "dnft_traderbots_mean",  "dnft_traderbots_ci95",      "success_pairs_traderbots",
                                           "dsuccess_pct_traderbots_mean", "dsuccess_pct_traderbots_ci95", "pairs_cobos",
                                           "dnct_cobos_mean",       "dnct_cobos_ci95",           "dnft_cobos_mean",
                                           "dnft_cobos_ci95",       "success_pairs_cobos",       "dsuccess_pct_cobos_mean",
                                           "dsuccess_pct_cobos_ci95"};
  EXPECT_EQ(std::vector<std::string>(head.begin() + 25, head.end()), paired);
  const auto at = [&](const std::vector<std::string>& row, const std::string& column) {
    return row[static_cast<std::size_t>(std::find(head.begin(), head.end(), column) - head.begin())];
  };
  const std::vector<std::string>& coba = rows[1];
  ASSERT_EQ(coba.size(), 41U);
  EXPECT_EQ(at(coba, "approach"), "coba");
  EXPECT_EQ(at(coba, "pairs_traderbots"), "4");
  EXPECT_EQ(at(coba, "dnct_traderbots_mean"), "1");
  EXPECT_NEAR(std::stod(at(coba, "dnct_traderbots_ci95")), 3.182 * std::sqrt(10.0 / 3.0) / 2.0, 1e-12);
  EXPECT_EQ(at(coba, "dnft_traderbots_mean"), "-0.25");
  EXPECT_EQ(at(coba, "success_pairs_traderbots"), "3");
  EXPECT_NEAR(std::stod(at(coba, "dsuccess_pct_traderbots_mean")), 65.0 / 3.0, 1e-12);
  EXPECT_NEAR(std::stod(at(coba, "dsuccess_pct_traderbots_ci95")), 4.303 * 35.0 / 3.0, 1e-12);
  for (const char* c : {"dnct_cobos_mean", "dnct_cobos_ci95", "dnft_cobos_mean", "dsuccess_pct_cobos_mean"}) EXPECT_EQ(at(coba, c), "0") << c;
  EXPECT_EQ(at(coba, "success_pairs_cobos"), "3");
  // The baselines' rows leave them empty.
  for (const std::size_t r : {2U, 3U}) {
    ASSERT_EQ(rows[r].size(), 41U);
    for (std::size_t c = 25; c < 41; ++c) EXPECT_EQ(rows[r][c], "") << at(rows[r], "approach") << " " << head[c];
  }
  // The script draws the differences below: CoBA's rows (every 3rd line from
  // the first), ΔNCT and ΔNFT against each baseline, with a zero line.
  EXPECT_NE(files.script.find("set multiplot layout 2,2 "), std::string::npos) << files.script;
  EXPECT_NE(files.script.find("every 3::0 using ($5 + -0.015):27:28 with yerrorlines"), std::string::npos) << files.script;
  EXPECT_NE(files.script.find("every 3::0 using ($5 + 0.015):35:36 with yerrorlines"), std::string::npos) << files.script;
  EXPECT_NE(files.script.find("plot 0 with lines"), std::string::npos) << files.script;
  EXPECT_NE(files.script.find("title 'CoBA − COBOS'"), std::string::npos) << files.script;
}

TEST(Sweep, Figure9HasNoPairedPanel) {
  const auto f = make_figure(9, SimConfig{});
  const std::vector<Figure> figures = {*f};
  const std::vector<PlannedRun> plan = plan_sweep(figures, 2, 100, 1);
  const std::vector<SweepRunResult> results(plan.size(), result(3, 1, 4));
  const FigureFiles files = figure_files(figures[0], 0, plan, results, "f.csv", "f.png");
  EXPECT_NE(files.script.find("set multiplot layout 1,2 "), std::string::npos) << files.script;
  EXPECT_EQ(files.script.find("CoBA − "), std::string::npos) << files.script;
  std::istringstream in(files.csv);
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) EXPECT_EQ(line.substr(line.size() - 16), std::string(16, ',')) << line;
}

RC_GTEST_PROP(Sweep, ParallelForDoesEveryIndexOnce, ()) {
  const auto count = *rc::gen::inRange<std::size_t>(0, 200);
  const auto jobs = *rc::gen::inRange<unsigned>(0, 5);
  std::vector<std::atomic<int>> calls(count);
  parallel_for(count, jobs, [&](std::size_t k) { ++calls[k]; });
  for (std::size_t k = 0; k < count; ++k) RC_ASSERT(calls[k].load() == 1);
}

TEST(Sweep, ParallelForHandsAnExceptionToTheCaller) {
  // Thrown on a worker thread it once terminated the process (a std::bad_alloc
  // in `coba sim --runs` became an abort instead of exit 2).
  for (const unsigned jobs : {1U, 2U, 4U}) {
    std::atomic<int> done{0};
    EXPECT_THROW(parallel_for(100, jobs,
                              [&](std::size_t k) {
                                if (k == 3) throw std::bad_alloc();
                                ++done;
                              }),
                 std::bad_alloc)
        << jobs;
    EXPECT_LT(done.load(), 100) << jobs;
  }
}

TEST(Sweep, RunningSummaryEqualsSummarize) {
  const std::vector<double> values = {3, 1, 4, 1, 5, 9, 2, 6};
  RunningSummary running;
  for (const double v : values) running.add(v);
  const Summary a = running.summary(), b = summarize(values);
  EXPECT_EQ(a.n, b.n);
  EXPECT_DOUBLE_EQ(a.mean, b.mean);
  EXPECT_DOUBLE_EQ(a.stddev, b.stddev);
  EXPECT_DOUBLE_EQ(a.ci95, b.ci95);
  EXPECT_EQ(RunningSummary{}.summary().n, 0);
}

}  // namespace
}  // namespace coba::sim
