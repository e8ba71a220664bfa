// sim/sweep: the figures' axes (Table 2's compositions and entropies), the
// summaries (mean, sample deviation, 95 % interval), the fingerprint of a run,
// and parallel_for doing every index once.
#include <gtest/gtest.h>

#include <rapidcheck/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <new>

#include "coba/sim/simulation.hpp"
#include "coba/sim/sweep.hpp"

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
