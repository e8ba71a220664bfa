#include "coba/sim/sweep.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <exception>
#include <mutex>
#include <fmt/format.h>
#include <thread>

#include "coba/sim/simulation.hpp"
#include "coba/sim/team.hpp"

namespace coba::sim {
namespace {

SweepPoint point(std::string label, double x, SimConfig config) {
  const std::array<int, kTypeCount> counts = {config.types[0].count, config.types[1].count, config.types[2].count};
  return {std::move(label), x, social_entropy(counts), std::move(config)};
}

const std::vector<Approach> kAll = {Approach::Coba, Approach::TraderBots, Approach::Cobos};

// Issue 19's switches at the model before issue 19.
void urgency_off(SimConfig& c) { c.site.urgent_fraction = 0.0; }
void idle_bidders(SimConfig& c) { c.coordination.busy_bidders = false; }
void idle_relays(SimConfig& c) { c.coordination.busy_relays = false; }
void auctioneer_never_relays(SimConfig& c) { c.coordination.auctioneer_relays = false; }
void leaf_bids_only(SimConfig& c) { c.coordination.inner_bids = false; }

/// The ablation's points: each the base with the switches it names set (one
/// table; a new variant is one more line).
constexpr AblationVariant kAblation[] = {
    {"as read", "none (the base config)", [](SimConfig&) {}},
    {"urgency off", "site.urgent_fraction 0", urgency_off},
    {"idle bidders only", "coordination.busy_bidders false", idle_bidders},
    {"idle relays only", "coordination.busy_relays false", idle_relays},
    {"auctioneer never relays", "coordination.auctioneer_relays false", auctioneer_never_relays},
    {"leaf bids only", "coordination.inner_bids false", leaf_bids_only},
    {"sections 2x2", "communication.sections [2, 2]", [](SimConfig& c) { c.comm.sections = {2, 2}; }},
    {"sections 3x3", "communication.sections [3, 3]", [](SimConfig& c) { c.comm.sections = {3, 3}; }},
    {"model before issue 19",
     "site.urgent_fraction 0, coordination.busy_bidders false, coordination.busy_relays false, "
     "coordination.auctioneer_relays false, coordination.inner_bids false, communication.sections [1, 1]",
     [](SimConfig& c) { c = before_readings(c); }},
};

Figure ablation_figure(const SimConfig& base) {
  Figure f;
  f.name = std::string(kAblationFigure);
  f.parameter = "variant";
  f.title = "Ablation (issue 19): one modelling switch at a time";
  f.approaches = kAll;
  for (const AblationVariant& v : kAblation) {
    SimConfig c = base;
    v.apply(c);
    f.points.push_back(point(std::string(v.label), static_cast<double>(f.points.size()), c));
  }
  return f;
}

}  // namespace

std::span<const AblationVariant> ablation_variants() { return kAblation; }

std::string figure_stem(const Figure& figure) { return figure.number != 0 ? "fig" + figure.name : figure.name; }

std::optional<Figure> make_figure(std::string_view name, const SimConfig& base) {
  if (name == kAblationFigure) return ablation_figure(base);
  for (const int n : kFigureNumbers) {
    if (name == std::to_string(n)) return make_figure(n, base);
  }
  return std::nullopt;
}

std::optional<Figure> make_figure(int number, const SimConfig& base) {
  Figure f;
  f.number = number;
  f.name = std::to_string(number);
  f.approaches = kAll;
  switch (number) {
    case 5:
      // §5.1: "The number of each type of robot is n_r/3"; the axis values are not in the text.
      f.parameter = "n_r";
      f.title = "Figure 5: team size n_r (equal thirds)";
      for (const int n : {9, 15, 21, 30, 45, 60}) {
        SimConfig c = base;
        for (RobotTypeConfig& t : c.types) t.count = n / 3;
        f.points.push_back(point(std::to_string(n), n, c));
      }
      break;
    case 6:
      f.parameter = "lambda";
      f.title = "Figure 6: rate of task issuance lambda";
      for (int l = 4; l <= 10; ++l) {
        SimConfig c = base;
        c.arrivals.lambda = l;
        f.points.push_back(point(std::to_string(l), l, c));
      }
      break;
    case 7:
      // "from 80 to 200"; the text names 180, so steps of 20.
      f.parameter = "mu2";
      f.title = "Figure 7: communication reliability factor mu2";
      for (int m = 80; m <= 200; m += 20) {
        SimConfig c = base;
        c.comm.mu2 = m;
        f.points.push_back(point(std::to_string(m), m, c));
      }
      break;
    case 8: {
      // Table 2; n_TYPE1 = n_TYPE2 = (n_r − n_TYPE3) / 2 (eq. 13), n_r = 20.
      f.parameter = "composition";
      f.title = "Figure 8: team composition (n_TYPE1/n_TYPE2/n_TYPE3, social entropy)";
      int index = 0;
      for (const int n3 : {2, 4, 6, 8, 10, 12, 14, 16}) {
        SimConfig c = base;
        const int n12 = (20 - n3) / 2;
        c.types[0].count = n12;
        c.types[1].count = n12;
        c.types[2].count = n3;
        f.points.push_back(point(fmt::format("{}/{}/{}", n12, n12, n3), index++, c));
      }
      break;
    }
    case 9:
      // CoBA only (the figure's caption); the axis values are not in the text.
      f.parameter = "mu1";
      f.title = "Figure 9: acquaintance relationship parameter mu1 (CoBA)";
      f.approaches = {Approach::Coba};
      for (const int m : {100, 200, 300, 400, 500}) {
        SimConfig c = base;
        c.acquaintance.mu1 = m;
        f.points.push_back(point(std::to_string(m), m, c));
      }
      break;
    default: return std::nullopt;
  }
  return f;
}

std::vector<SweepRun> sweep_runs(const Figure& figure, int runs) {
  std::vector<SweepRun> out;
  for (std::size_t p = 0; p < figure.points.size(); ++p) {
    for (const Approach a : figure.approaches) {
      for (int k = 0; k < runs; ++k) out.push_back({p, k, a});
    }
  }
  return out;
}

SweepRunResult run_sweep_point(const Figure& figure, const SweepRun& run, std::int64_t steps, std::uint64_t seed) {
  SimConfig c = figure.points[run.point].config;
  c.approach = run.approach;
  const RunResult r = run_simulation(c, {.seed = seed + static_cast<std::uint64_t>(run.run), .steps = steps, .trace = false});
  SweepRunResult out;
  out.nct = r.stats.nct;
  out.nft = r.stats.nft;
  out.sites_issued = r.stats.sites_issued;
  out.sites_discovered = r.stats.sites_discovered;
  out.auctions_candidate_absent = r.coordination.auctions_candidate_absent;
  out.indirect_awards = r.coordination.indirect_awards;
  out.mean_subnetworks = r.stats.steps > 0 ? r.stats.subnetworks_sum / static_cast<double>(r.stats.steps) : 0.0;
  return out;
}

std::string run_fingerprint(const Figure& figure, const SweepRun& run, std::int64_t steps, std::uint64_t seed) {
  SimConfig c = figure.points[run.point].config;
  c.approach = run.approach;
  c.steps = steps;
  c.seed = seed + static_cast<std::uint64_t>(run.run);
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const char ch : write_config(c)) {
    h ^= static_cast<unsigned char>(ch);
    h *= 0x100000001b3ULL;
  }
  return fmt::format("{:016x}", h);
}

double student_t975(int dof) {
  // Exact table to 30 degrees of freedom, then the Cornish-Fisher expansion
  // around the normal quantile (error < 1e-4 beyond 30).
  static constexpr std::array<double, 30> kTable = {12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228,
                                                    2.201,  2.179, 2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086,
                                                    2.080,  2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048, 2.045, 2.042};
  if (dof < 1) return 0.0;
  if (dof <= 30) return kTable[static_cast<std::size_t>(dof - 1)];
  const double z = 1.959964, n = dof;
  return z + (z * z * z + z) / (4.0 * n) + (5.0 * std::pow(z, 5) + 16.0 * z * z * z + 3.0 * z) / (96.0 * n * n);
}

Summary summarize(std::span<const double> values) {
  Summary s;
  s.n = static_cast<int>(values.size());
  if (s.n == 0) return s;
  for (const double v : values) s.mean += v;
  s.mean /= s.n;
  if (s.n < 2) return s;
  double sq = 0.0;
  for (const double v : values) sq += (v - s.mean) * (v - s.mean);
  s.stddev = std::sqrt(sq / (s.n - 1));
  s.ci95 = student_t975(s.n - 1) * s.stddev / std::sqrt(static_cast<double>(s.n));
  return s;
}

void RunningSummary::add(double value) {
  ++n_;
  const double delta = value - mean_;
  mean_ += delta / n_;
  squares_ += delta * (value - mean_);
}

Summary RunningSummary::summary() const {
  Summary s;
  s.n = n_;
  s.mean = mean_;
  if (n_ < 2) return s;
  s.stddev = std::sqrt(squares_ / (n_ - 1));
  s.ci95 = student_t975(n_ - 1) * s.stddev / std::sqrt(static_cast<double>(n_));
  return s;
}

void parallel_for(std::size_t count, unsigned jobs, const std::function<void(std::size_t)>& work) {
  if (jobs == 0) jobs = std::max(1U, std::thread::hardware_concurrency());
  jobs = std::min<unsigned>(jobs, static_cast<unsigned>(std::max<std::size_t>(1, count)));
  // Each worker takes the next unclaimed index. The first exception (say
  // std::bad_alloc) stops the claiming and is rethrown here, on the calling
  // thread: escaping a worker it would terminate the process.
  std::atomic<std::size_t> next{0};
  std::mutex failure_mutex;
  std::exception_ptr failure;
  const auto loop = [&] {
    try {
      for (std::size_t k = next++; k < count; k = next++) work(k);
    } catch (...) {
      next = count;
      const std::lock_guard lock(failure_mutex);
      if (!failure) failure = std::current_exception();
    }
  };
  {
    std::vector<std::jthread> workers;
    for (unsigned j = 1; j < jobs; ++j) workers.emplace_back(loop);
    loop();
  }  // joined
  if (failure) std::rethrow_exception(failure);
}

}  // namespace coba::sim
