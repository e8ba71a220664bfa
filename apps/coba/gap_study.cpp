#include "coba/gap_study.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fmt/format.h>
#include <iostream>
#include <ostream>
#include <set>

#include "coba/atomic_file.hpp"
#include "coba/model/validate.hpp"
#include "coba/solver/branch_and_bound.hpp"

namespace coba::apps {

bool parse_method_spec(const std::string& text, MethodSpec& spec) {
  if (text == "exact") {
    spec = {"exact", std::nullopt};
    return true;
  }
  heuristic::Method m{};
  if (!heuristic::parse_method(text, m)) return false;
  spec = {heuristic::to_string(m), m};
  return true;
}

MethodRun run_method(const model::IndexedInstance& ix, const MethodSpec& spec, const RunOptions& options) {
  MethodRun run;
  const auto begin = std::chrono::steady_clock::now();
  if (spec.heuristic) {
    heuristic::AllocateOptions ao;
    ao.direct_only = options.direct_only;
    heuristic::HeuristicResult r = heuristic::allocate(ix, *spec.heuristic, ao);
    run.allocated = r.status == heuristic::AllocationStatus::Allocated;
    run.cost = r.cost;
    run.reason = heuristic::to_string(r.reason);
    run.explanation = std::move(r.explanation);
    run.uses_indirect = r.uses_indirect;
    run.allocation = std::move(r.allocation);
    run.stats = std::move(r.stats);
  } else {
    const model::IndexedInstance* target = &ix;
    model::Instance direct;
    model::IndexedInstance direct_ix;
    if (options.direct_only) {
      direct = *ix.source;
      std::erase_if(direct.bids, [](const model::Bid& b) { return b.indirect(); });
      direct_ix = model::index_instance(direct);
      target = &direct_ix;
    }
    solver::ClearingOptions co;
    co.time_limit_s = options.time_limit;
    solver::BranchAndBoundStats s;
    solver::ClearingResult r = solver::solve_branch_and_bound(*target, co, &s);
    run.allocated = r.has_allocation;
    run.proven = r.status != solver::ClearingStatus::Limit;
    run.cost = r.cost;
    run.reason = r.status == solver::ClearingStatus::Limit && !r.has_allocation ? "limit" : solver::to_string(r.reason);
    run.explanation = std::move(r.explanation);
    run.allocation = std::move(r.allocation);
    for (const model::Award& a : run.allocation.awards) run.uses_indirect |= a.winner == model::WinnerKind::Indirect;
    const auto add = [&](const char* name, double v) { run.stats.push_back({name, v}); };
    add("nodes", static_cast<double>(s.nodes));
    add("bound_prunes", static_cast<double>(s.bound_prunes));
    add("conflict_prunes", static_cast<double>(s.conflict_prunes));
    add("robot_prunes", static_cast<double>(s.robot_prunes));
    add("temporal_prunes", static_cast<double>(s.temporal_prunes));
    add("schedules", static_cast<double>(s.schedules));
    add("incumbents", static_cast<double>(s.incumbents));
    add("root_bound", s.root_bound);
  }
  if (!run.allocated) run.cost = model::kInfinity;
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  return run;
}

bool write_output(const std::string& path, const std::string& what, const std::function<void(std::ostream&)>& body) {
  AtomicFile out(path);
  if (!out.is_open()) {
    std::cerr << "coba: " << path << ": cannot write the " << what << '\n';
    return false;
  }
  return finish_output(out, body);
}

double quantile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return 0.0;
  const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(sorted.size())));
  return sorted[std::min(sorted.size() - 1, rank == 0 ? 0 : rank - 1)];
}

std::vector<MethodSummary> summarise(const std::vector<StudyRow>& rows, const std::vector<MethodSpec>& methods) {
  std::vector<MethodSummary> out;
  for (const MethodSpec& m : methods) {
    MethodSummary s;
    s.method = m.name;
    for (const StudyRow& r : rows) {
      if (r.method != m.name) continue;
      ++s.instances;
      s.seconds.push_back(r.run.seconds);
      if (r.optimum) {
        ++s.with_optimum;
        if (r.run.allocated) ++s.allocated_with_optimum;
        if (r.tie) ++s.ties;
      }
      if (r.gap) s.gaps.push_back(*r.gap);
      if (!r.run.allocated) {
        s.candidate_absent += r.run.reason == "candidate-absent";
        s.robot_conflict += r.run.reason == "robot-conflict";
        s.temporal += r.run.reason == "temporal";
        s.limit += r.run.reason == "limit" || r.run.reason == "unclassified";  // both: a limit stopped the search
      }
      s.rescued += r.rescued;
      s.invalid += !r.verified;
      s.below_optimum += r.below_optimum;
    }
    std::sort(s.gaps.begin(), s.gaps.end());
    std::sort(s.seconds.begin(), s.seconds.end());
    out.push_back(std::move(s));
  }
  return out;
}

namespace {

double mean(const std::vector<double>& v) {
  double sum = 0.0;
  for (const double x : v) sum += x;
  return v.empty() ? 0.0 : sum / static_cast<double>(v.size());
}

std::string percent(int part, int whole) {
  return whole == 0 ? std::string("-") : fmt::format("{:.1f}%", 100.0 * part / whole);
}

std::string gap_percent(const std::vector<double>& gaps, double value) {
  return gaps.empty() ? std::string("-") : fmt::format("{:.2f}%", 100.0 * value);
}

/// The smallest "round" number (1, 1.5, 2, 2.5, 3, 4, 5, 6, 8 × 10^k) at or above x (x > 0).
double nice_ceiling(double x) {
  const double p = std::pow(10.0, std::floor(std::log10(x)));
  for (const double m : {1.0, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0}) {
    if (m * p >= x * (1 - 1e-12)) return m * p;
  }
  return 10.0 * p;
}

}  // namespace

void write_table(std::ostream& out, const std::vector<MethodSummary>& summaries) {
  // Every header one token (no spaces), so that `column -t` or a spreadsheet
  // reads the table as it is aligned.
  out << fmt::format("{:<11} {:>8} {:>8} {:>10} {:>8} {:>8} {:>8} {:>7} {:>9} {:>9} {:>18} {:>8} {:>7}\n", "method",
                     "alloc", "gap_mean", "gap_median", "gap_p90", "gap_p99", "gap_max", "ties", "ms_median", "ms_mean",
                     "fail_ca/rc/t/lim", "rescued", "invalid");
  for (const MethodSummary& s : summaries) {
    const std::vector<double>& g = s.gaps;
    out << fmt::format("{:<11} {:>8} {:>8} {:>10} {:>8} {:>8} {:>8} {:>7} {:>9.3f} {:>9.3f} {:>18} {:>8} {:>7}\n", s.method,
                       percent(s.allocated_with_optimum, s.with_optimum), gap_percent(g, mean(g)),
                       gap_percent(g, quantile(g, 0.5)), gap_percent(g, quantile(g, 0.9)), gap_percent(g, quantile(g, 0.99)),
                       gap_percent(g, g.empty() ? 0.0 : g.back()), percent(s.ties, s.with_optimum),
                       1e3 * quantile(s.seconds, 0.5), 1e3 * mean(s.seconds),
                       fmt::format("{}/{}/{}/{}", s.candidate_absent, s.robot_conflict, s.temporal, s.limit), s.rescued,
                       s.invalid + s.below_optimum);
  }
}

void write_csv(std::ostream& out, const std::vector<StudyRow>& rows) {
  out << "seed,method,status,cost,optimum,gap,tie,reason,uses_indirect,rescued_by_indirect,verified,seconds\n";
  const auto number = [](double v) { return fmt::format("{:.17g}", v); };
  for (const StudyRow& r : rows) {
    out << fmt::format("{},{},{},{},{},{},{},{},{},{},{},{:.6f}\n", r.seed, r.method, r.run.allocated ? "allocated" : "failed",
                       r.run.allocated ? number(r.run.cost) : "", r.optimum ? number(*r.optimum) : "",
                       r.gap ? number(*r.gap) : "", r.tie ? 1 : 0, r.run.allocated ? "" : r.run.reason,
                       r.run.uses_indirect ? 1 : 0, r.rescued ? 1 : 0, r.verified && !r.below_optimum ? 1 : 0,
                       r.run.seconds);
  }
}

void write_gap_svg(std::ostream& out, const std::vector<MethodSummary>& summaries, const std::string& title) {
  constexpr double kWidth = 760, kHeight = 460, kLeft = 70, kRight = 20, kTop = 50, kBottom = 60;
  constexpr double kPlotW = kWidth - kLeft - kRight, kPlotH = kHeight - kTop - kBottom;
  static const char* const kColors[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#17becf"};
  // The axis ends at the largest p99 (rounded up), so that the tail of one
  // method does not squeeze the rest; the label says where it was cut.
  double max_gap = 0.0, max_p99 = 0.0;
  for (const MethodSummary& s : summaries) {
    if (s.gaps.empty()) continue;
    max_gap = std::max(max_gap, s.gaps.back());
    max_p99 = std::max(max_p99, quantile(s.gaps, 0.99));
  }
  const double x_max = max_p99 > 0.0 ? nice_ceiling(100.0 * max_p99) : 1.0;  // percent
  const bool cut = 100.0 * max_gap > x_max;
  const auto px = [&](double gap_pct) { return kLeft + kPlotW * std::min(gap_pct, x_max) / x_max; };
  const auto py = [&](double share) { return kTop + kPlotH * (1.0 - share); };
  out << fmt::format(R"svg(<svg xmlns="http://www.w3.org/2000/svg" width="{}" height="{}" viewBox="0 0 {} {}" font-family="sans-serif" font-size="12">)svg",
                     kWidth, kHeight, kWidth, kHeight)
      << '\n';
  out << fmt::format(R"svg(<rect width="{}" height="{}" fill="white"/>)svg", kWidth, kHeight) << '\n';
  out << fmt::format(R"svg(<text x="{}" y="24" text-anchor="middle" font-size="15">{}</text>)svg", kWidth / 2, title) << '\n';
  // Grid and ticks: five steps on each axis.
  for (int k = 0; k <= 5; ++k) {
    const double share = k / 5.0, gx = x_max * k / 5.0;
    out << fmt::format(R"svg(<line x1="{:.1f}" y1="{:.1f}" x2="{:.1f}" y2="{:.1f}" stroke="#ddd"/>)svg", kLeft, py(share),
                       kLeft + kPlotW, py(share))
        << '\n';
    out << fmt::format(R"svg(<text x="{:.1f}" y="{:.1f}" text-anchor="end">{:.0f}%</text>)svg", kLeft - 6, py(share) + 4,
                       100 * share)
        << '\n';
    out << fmt::format(R"svg(<line x1="{:.1f}" y1="{:.1f}" x2="{:.1f}" y2="{:.1f}" stroke="#ddd"/>)svg", px(gx), kTop, px(gx),
                       kTop + kPlotH)
        << '\n';
    out << fmt::format(R"svg(<text x="{:.1f}" y="{:.1f}" text-anchor="middle">{:g}%</text>)svg", px(gx), kTop + kPlotH + 18, gx)
        << '\n';
  }
  out << fmt::format(R"svg(<rect x="{}" y="{}" width="{}" height="{}" fill="none" stroke="black"/>)svg", kLeft, kTop, kPlotW, kPlotH)
      << '\n';
  out << fmt::format(R"svg(<text x="{:.1f}" y="{:.1f}" text-anchor="middle">optimality gap: cost / optimum − 1{}</text>)svg",
                     kLeft + kPlotW / 2, kHeight - 18,
                     cut ? fmt::format(" (axis cut at the largest p99; max {:.1f}%)", 100.0 * max_gap) : std::string())
      << '\n';
  out << fmt::format(R"svg(<text transform="translate(18 {:.1f}) rotate(-90)" text-anchor="middle">instances with an optimum allocated within the gap</text>)svg",
                     kTop + kPlotH / 2)
      << '\n';
  // One step curve per method: the share of instances with an optimum whose
  // gap is at most x; failures never count, so a curve ends below 100 %.
  for (std::size_t m = 0; m < summaries.size(); ++m) {
    const MethodSummary& s = summaries[m];
    if (s.with_optimum == 0) continue;
    const bool reference = s.method == "exact";
    const char* color = reference ? "#888" : kColors[m % std::size(kColors)];
    std::string points = fmt::format("{:.1f},{:.1f}", px(0.0), py(0.0));
    double y = 0.0;
    for (std::size_t k = 0; k < s.gaps.size(); ++k) {
      const double x = px(100.0 * s.gaps[k]);
      points += fmt::format(" {:.1f},{:.1f}", x, py(y));
      y = static_cast<double>(k + 1) / s.with_optimum;
      points += fmt::format(" {:.1f},{:.1f}", x, py(y));
    }
    points += fmt::format(" {:.1f},{:.1f}", px(x_max), py(y));
    out << fmt::format(R"svg(<polyline fill="none" stroke="{}" stroke-width="2"{} points="{}"/>)svg", color,
                       reference ? R"( stroke-dasharray="6 4")" : "", points) << '\n';
  }
  // Legend, bottom right (the curves rise towards the top left).
  const double lx = kLeft + kPlotW - 310, ly = kTop + kPlotH - 14 - 18.0 * static_cast<double>(summaries.size());
  out << fmt::format(R"svg(<rect x="{:.1f}" y="{:.1f}" width="300" height="{:.1f}" fill="white" stroke="#999"/>)svg", lx, ly,
                     18.0 * static_cast<double>(summaries.size()) + 8)
      << '\n';
  for (std::size_t m = 0; m < summaries.size(); ++m) {
    const MethodSummary& s = summaries[m];
    const double y = ly + 16 + 18.0 * static_cast<double>(m);
    out << fmt::format(R"svg(<line x1="{:.1f}" y1="{:.1f}" x2="{:.1f}" y2="{:.1f}" stroke="{}" stroke-width="3"{}/>)svg", lx + 8,
                       y - 4, lx + 32, y - 4, s.method == "exact" ? "#888" : kColors[m % std::size(kColors)],
                       s.method == "exact" ? R"( stroke-dasharray="6 4")" : "")
        << '\n';
    out << fmt::format(R"svg(<text x="{:.1f}" y="{:.1f}">{} (allocated {}, ties {})</text>)svg", lx + 40, y, s.method,
                       percent(s.allocated_with_optimum, s.with_optimum), percent(s.ties, s.with_optimum))
        << '\n';
  }
  out << "</svg>\n";
}

namespace {

/// The instance without the subtree of node `v` (not the root).
model::Instance without_subtree(const model::Instance& in, const std::string& v) {
  model::Instance out = in;
  std::set<std::string> gone{v};
  for (bool grew = true; grew;) {
    grew = false;
    for (const model::TaskNode& n : in.tree.nodes) {
      if (!gone.count(n.id)) continue;
      for (const std::string& c : n.children) grew |= gone.insert(c).second;
    }
  }
  std::erase_if(out.tree.nodes, [&](const model::TaskNode& n) { return gone.count(n.id) > 0; });
  for (model::TaskNode& n : out.tree.nodes) {
    std::erase(n.children, v);
    std::erase_if(n.interval_constraints, [&](const model::IntervalConstraint& c) { return c.first == v || c.second == v; });
    std::erase_if(n.point_constraints, [&](const model::PointConstraint& c) { return c.node == v; });
  }
  std::erase_if(out.bids, [&](const model::Bid& b) { return gone.count(b.node) > 0; });
  std::erase_if(out.auction.reserves, [&](const model::Reserve& r) { return gone.count(r.node) > 0; });
  return out;
}

/// The instance without robot k (not the auctioneer).
model::Instance without_robot(const model::Instance& in, std::size_t k) {
  model::Instance out = in;
  const std::string id = in.robots[k].id;
  out.robots.erase(out.robots.begin() + static_cast<std::ptrdiff_t>(k));
  std::erase_if(out.bids, [&](const model::Bid& b) { return b.robot == id || b.executor == id; });
  const auto n = static_cast<Eigen::Index>(in.robots.size());
  Eigen::MatrixXd a(n - 1, n - 1);
  const auto kk = static_cast<Eigen::Index>(k);
  for (Eigen::Index i = 0, oi = 0; i < n; ++i) {
    if (i == kk) continue;
    for (Eigen::Index j = 0, oj = 0; j < n; ++j) {
      if (j == kk) continue;
      a(oi, oj++) = in.acquaintance(i, j);
    }
    ++oi;
  }
  out.acquaintance = a;
  return out;
}

/// Every instance one deletion smaller, the biggest deletions first.
std::vector<model::Instance> smaller(const model::Instance& in) {
  std::vector<model::Instance> out;
  for (const model::TaskNode& n : in.tree.nodes) {
    if (n.id == in.tree.root) continue;
    out.push_back(without_subtree(in, n.id));
  }
  for (std::size_t k = 0; k < in.robots.size(); ++k) {
    if (in.robots[k].id != in.auction.auctioneer) out.push_back(without_robot(in, k));
  }
  for (std::size_t n = 0; n < in.tree.nodes.size(); ++n) {
    const model::TaskNode& node = in.tree.nodes[n];
    for (std::size_t c = 0; c < node.interval_constraints.size(); ++c) {
      model::Instance x = in;
      auto& v = x.tree.nodes[n].interval_constraints;
      v.erase(v.begin() + static_cast<std::ptrdiff_t>(c));
      out.push_back(std::move(x));
    }
    for (std::size_t c = 0; c < node.point_constraints.size(); ++c) {
      model::Instance x = in;
      auto& v = x.tree.nodes[n].point_constraints;
      v.erase(v.begin() + static_cast<std::ptrdiff_t>(c));
      out.push_back(std::move(x));
    }
    for (std::size_t c = 0; c < node.milestones.size(); ++c) {
      model::Instance x = in;
      auto& v = x.tree.nodes[n].milestones;
      v.erase(v.begin() + static_cast<std::ptrdiff_t>(c));
      out.push_back(std::move(x));  // invalid while a constraint names it; validate() skips it
    }
    if (!node.window.empty()) {
      model::Instance x = in;
      x.tree.nodes[n].window = {};
      out.push_back(std::move(x));
    }
  }
  for (std::size_t b = 0; b < in.bids.size(); ++b) {
    model::Instance x = in;
    x.bids.erase(x.bids.begin() + static_cast<std::ptrdiff_t>(b));
    out.push_back(std::move(x));
  }
  for (std::size_t r = 0; r < in.auction.reserves.size(); ++r) {
    model::Instance x = in;
    x.auction.reserves.erase(x.auction.reserves.begin() + static_cast<std::ptrdiff_t>(r));
    out.push_back(std::move(x));
  }
  return out;
}

}  // namespace

model::Instance shrink_instance(const model::Instance& instance, const std::function<bool(const model::Instance&)>& fails,
                                int budget) {
  model::Instance current = instance;
  for (bool progress = true; progress && budget > 0;) {
    progress = false;
    for (model::Instance& candidate : smaller(current)) {
      if (budget-- <= 0) break;
      if (!model::validate(candidate).empty() || !fails(candidate)) continue;
      current = std::move(candidate);
      progress = true;
      break;
    }
  }
  return current;
}

}  // namespace coba::apps
