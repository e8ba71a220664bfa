#include "coba/study/report.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <optional>
#include <ostream>

namespace coba::study {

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
        if (r.outcome == Outcome::Valid) ++s.allocated_with_optimum;
        if (r.tie) ++s.ties;
      }
      if (r.gap) s.gaps.push_back(*r.gap);
      if (r.gap_at_most) s.gaps_at_most.push_back(*r.gap_at_most);
      switch (r.outcome) {
        case Outcome::Valid: ++s.valid; break;
        case Outcome::NoAllocation: {
          const std::string& why = r.run.reason;
          if (why == "candidate-absent") {
            ++s.candidate_absent;
          } else if (why == "robot-conflict") {
            ++s.robot_conflict;
          } else if (why == "temporal") {
            ++s.temporal;
          } else if (why == "limit" || why == "unclassified") {  // both: a limit stopped the search
            ++s.limit;
          } else {
            ++s.other_reason;
          }
          break;
        }
        case Outcome::Invalid: ++s.invalid; break;
        case Outcome::Below: ++s.below; break;
        case Outcome::Malformed: ++s.malformed; break;
        case Outcome::Crashed: ++s.crashed; break;
        case Outcome::TimedOut: ++s.timed_out; break;
        case Outcome::OutOfMemory: ++s.out_of_memory; break;
      }
      s.rescued += r.rescued;
    }
    std::sort(s.gaps.begin(), s.gaps.end());
    std::sort(s.gaps_at_most.begin(), s.gaps_at_most.end());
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
  std::size_t width = 11;
  for (const MethodSummary& s : summaries) width = std::max(width, s.method.size());
  out << fmt::format("{:<{}} {:>8} {:>8} {:>10} {:>8} {:>8} {:>8} {:>7} {:>13} {:>9} {:>9} {:>22} {:>7} {:>7} {:>5} {:>9} {:>5} "
                     "{:>7} {:>4}\n",
                     "method", width, "alloc", "gap_mean", "gap_median", "gap_p90", "gap_p99", "gap_max", "ties",
                     "gap_ub_median", "ms_median", "ms_mean", "fail_ca/rc/t/lim/other", "rescued", "invalid", "below",
                     "malformed", "crash", "timeout", "oom");
  for (const MethodSummary& s : summaries) {
    const std::vector<double>& g = s.gaps;
    out << fmt::format("{:<{}} {:>8} {:>8} {:>10} {:>8} {:>8} {:>8} {:>7} {:>13} {:>9.3f} {:>9.3f} {:>22} {:>7} {:>7} {:>5} "
                       "{:>9} {:>5} {:>7} {:>4}\n",
                       s.method, width, percent(s.allocated_with_optimum, s.with_optimum), gap_percent(g, mean(g)),
                       gap_percent(g, quantile(g, 0.5)), gap_percent(g, quantile(g, 0.9)), gap_percent(g, quantile(g, 0.99)),
                       gap_percent(g, g.empty() ? 0.0 : g.back()), percent(s.ties, s.with_optimum),
                       gap_percent(s.gaps_at_most, quantile(s.gaps_at_most, 0.5)), 1e3 * quantile(s.seconds, 0.5),
                       1e3 * mean(s.seconds),
                       fmt::format("{}/{}/{}/{}/{}", s.candidate_absent, s.robot_conflict, s.temporal, s.limit, s.other_reason),
                       s.rescued, s.invalid, s.below, s.malformed, s.crashed, s.timed_out, s.out_of_memory);
  }
}

std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + '"';
}

void write_csv(std::ostream& out, const std::vector<StudyRow>& rows) {
  out << "instance,seed,method,outcome,cost,optimum,lower_bound,gap,gap_at_most,tie,reason,uses_indirect,"
         "rescued_by_indirect,detail,seconds\n";
  const auto number = [](const std::optional<double>& v) { return v ? fmt::format("{:.17g}", *v) : std::string(); };
  for (const StudyRow& r : rows) {
    const bool costed = r.outcome == Outcome::Valid || r.outcome == Outcome::Below ||
                        (r.outcome == Outcome::Invalid && std::isfinite(r.run.cost));
    out << fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{:.6f}\n", csv_field(r.instance), r.seed, r.method,
                       to_string(r.outcome), costed ? number(r.run.cost) : "", number(r.optimum), number(r.lower_bound),
                       number(r.gap), number(r.gap_at_most), r.tie ? 1 : 0,
                       r.outcome == Outcome::NoAllocation ? csv_field(r.run.reason) : "", r.run.uses_indirect ? 1 : 0,
                       r.rescued ? 1 : 0, csv_field(r.detail), r.run.seconds);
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

}  // namespace coba::study
