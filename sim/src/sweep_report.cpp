#include "coba/sim/sweep_report.hpp"

#include <algorithm>
#include <array>
#include <climits>
#include <fmt/format.h>
#include <map>
#include <optional>
#include <tuple>
#include <vector>

namespace coba::sim {

std::string gnuplot_quote(const std::string& s) {
  std::string out = "'";
  for (const char c : s) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

namespace {

/// 100 · NCT / issued: the paper's "percentage of successful tasks"
/// (Figures 5 and 8); a run that issued no site has none.
std::optional<double> success_pct(const SweepRunResult& r) {
  if (r.sites_issued <= 0) return std::nullopt;
  return 100.0 * static_cast<double>(r.nct) / static_cast<double>(r.sites_issued);
}

}  // namespace

PairedDifference paired_difference(std::span<const SweepRunResult> coba, std::span<const SweepRunResult> baseline) {
  std::vector<double> nct, nft, success;
  for (std::size_t k = 0; k < coba.size() && k < baseline.size(); ++k) {
    nct.push_back(static_cast<double>(coba[k].nct - baseline[k].nct));
    nft.push_back(static_cast<double>(coba[k].nft - baseline[k].nft));
    const std::optional<double> a = success_pct(coba[k]), b = success_pct(baseline[k]);
    if (a && b) success.push_back(*a - *b);
  }
  return {summarize(nct), summarize(nft), summarize(success)};
}

namespace {

/// The baselines of the paired columns, in their order in the CSV.
constexpr std::array<Approach, 2> kBaselines = {Approach::TraderBots, Approach::Cobos};
/// The CSV's first paired column (1-based, as gnuplot counts) and the width
/// of one baseline's block: pairs, dnct mean/ci95, dnft mean/ci95,
/// success_pairs, dsuccess_pct mean/ci95.
constexpr int kPairedColumn = 26;
constexpr int kPairedWidth = 8;

/// How an approach is drawn: a colour (Okabe and Ito's, told apart by
/// colour-blind readers too), a point type and a dash pattern of its own.
struct Style {
  const char* label;
  const char* colour;
  int point_type;
  int dash;
};

Style style(Approach a) {
  switch (a) {
    case Approach::Coba: return {"CoBA", "#0072B2", 7, 1};
    case Approach::TraderBots: return {"TraderBots", "#D55E00", 5, 2};
    case Approach::Cobos: return {"COBOS", "#009E73", 9, 4};
  }
  return {"?", "#000000", 1, 1};
}

/// A figure's numbers at one point for one approach: a CSV row.
struct Row {
  std::size_t point = 0;
  Approach approach = Approach::Coba;
  Summary nct, nft, open, success;
  double issued = 0, discovered = 0, absent = 0, indirect = 0, subnetworks = 0;  ///< means
  /// CoBA's rows: the difference to kBaselines[i], when the figure compares it.
  std::array<std::optional<PairedDifference>, kBaselines.size()> paired;
};

/// The rows of figure `fig`, point by point, each point's approaches in the figure's order.
std::vector<Row> figure_rows(const Figure& f, std::span<const PlannedRun> jobs, std::span<const SweepRunResult> results, std::size_t fig) {
  // Every run of the figure by point, approach and run index.
  std::map<std::tuple<std::size_t, Approach, int>, const SweepRunResult*> runs;
  for (std::size_t k = 0; k < jobs.size(); ++k) {
    if (jobs[k].figure == fig) runs[{jobs[k].run.point, jobs[k].run.approach, jobs[k].run.run}] = &results[k];
  }
  const auto runs_of = [&](std::size_t p, Approach a) {
    std::map<int, const SweepRunResult*> out;
    for (auto it = runs.lower_bound({p, a, INT_MIN}); it != runs.end() && std::get<0>(it->first) == p && std::get<1>(it->first) == a; ++it) {
      out[std::get<2>(it->first)] = it->second;
    }
    return out;
  };
  std::vector<Row> rows;
  for (std::size_t p = 0; p < f.points.size(); ++p) {
    for (const Approach a : f.approaches) {
      std::vector<double> nct, nft, issued, discovered, absent, indirect, subnetworks, open, success;
      const std::map<int, const SweepRunResult*> mine = runs_of(p, a);
      for (const auto& [run, r] : mine) {
        nct.push_back(static_cast<double>(r->nct));
        nft.push_back(static_cast<double>(r->nft));
        issued.push_back(static_cast<double>(r->sites_issued));
        discovered.push_back(static_cast<double>(r->sites_discovered));
        absent.push_back(static_cast<double>(r->auctions_candidate_absent));
        indirect.push_back(static_cast<double>(r->indirect_awards));
        subnetworks.push_back(r->mean_subnetworks);
        open.push_back(static_cast<double>(r->sites_issued - r->nct - r->nft));
        if (const auto s = success_pct(*r)) success.push_back(*s);
      }
      Row row{p,
              a,
              summarize(nct),
              summarize(nft),
              summarize(open),
              summarize(success),
              summarize(issued).mean,
              summarize(discovered).mean,
              summarize(absent).mean,
              summarize(indirect).mean,
              summarize(subnetworks).mean,
              {}};
      for (std::size_t b = 0; a == Approach::Coba && b < kBaselines.size(); ++b) {
        if (std::find(f.approaches.begin(), f.approaches.end(), kBaselines[b]) == f.approaches.end()) continue;
        // Pairs by run index: the runs both approaches have.
        std::vector<SweepRunResult> left, right;
        const std::map<int, const SweepRunResult*> theirs = runs_of(p, kBaselines[b]);
        for (const auto& [run, r] : mine) {
          if (const auto it = theirs.find(run); it != theirs.end()) {
            left.push_back(*r);
            right.push_back(*it->second);
          }
        }
        row.paired[b] = paired_difference(left, right);
      }
      rows.push_back(std::move(row));
    }
  }
  return rows;
}

/// The CSV of a figure: one row per point and approach. The columns after
/// mean_subnetworks_mean came later (open sites, the percentage of successful
/// sites, then the paired differences of CoBA's rows): columns are only ever
/// added at the end, so that a reader by position still finds the older
/// ones. Open sites are derived from the run files (sites_issued − nct −
/// nft, which RunResult's invariant makes the count of sites open at the
/// end), so older run files serve as they are. The paired columns are empty
/// on the baselines' rows and for a baseline the figure does not compare.
std::string figure_csv(const Figure& f, std::span<const Row> rows) {
  std::string csv =
      "figure,parameter,point,label,x,social_entropy,approach,runs,nct_mean,nct_stddev,nct_ci95,nft_mean,nft_stddev,nft_ci95,"
      "sites_issued_mean,sites_discovered_mean,candidate_absent_mean,indirect_awards_mean,mean_subnetworks_mean,"
      "open_mean,open_stddev,open_ci95,success_pct_mean,success_pct_stddev,success_pct_ci95";
  for (const Approach b : kBaselines) {
    csv += fmt::format(",pairs_{0},dnct_{0}_mean,dnct_{0}_ci95,dnft_{0}_mean,dnft_{0}_ci95,success_pairs_{0},dsuccess_pct_{0}_mean,"
                       "dsuccess_pct_{0}_ci95",
                       to_string(b));
  }
  csv += '\n';
  for (const Row& r : rows) {
    const SweepPoint& pt = f.points[r.point];
    csv += fmt::format("{},{},{},{},{},{:.4f},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}", f.name, f.parameter, r.point,
                       pt.label, pt.x, pt.social_entropy, to_string(r.approach), r.nct.n, r.nct.mean, r.nct.stddev, r.nct.ci95, r.nft.mean,
                       r.nft.stddev, r.nft.ci95, r.issued, r.discovered, r.absent, r.indirect, r.subnetworks, r.open.mean, r.open.stddev,
                       r.open.ci95, r.success.mean, r.success.stddev, r.success.ci95);
    for (const std::optional<PairedDifference>& d : r.paired) {
      csv += d ? fmt::format(",{},{},{},{},{},{},{},{}", d->nct.n, d->nct.mean, d->nct.ci95, d->nft.mean, d->nft.ci95, d->success_pct.n,
                             d->success_pct.mean, d->success_pct.ci95)
               : std::string(kPairedWidth, ',');
    }
    csv += '\n';
  }
  return csv;
}

/// A column of a figure's PNG: the CSV column of its means (the next one
/// holds their standard deviations), its label, its y range's upper end, and
/// the offset of its paired difference in a baseline's block.
struct Panel {
  int column;
  const char* name;
  const char* difference;  ///< the paired panel's name
  std::string top;  ///< "*": gnuplot's choice
  int paired_offset;
  bool paired_zero;  ///< every paired difference and interval is 0: drawn on [-1:1]
};

/// A gnuplot script that reads the CSV and draws, per approach, NCT and NFT
/// side by side, mean ± one standard deviation (as the paper's figures);
/// Figures 5 and 8, which the paper states as the percentage of successful
/// tasks, get that panel first. Below each, when the figure compares CoBA
/// with a baseline, the paired difference CoBA − baseline, mean ± 95 %
/// interval, with a zero line. Each approach has its colour, point type and
/// dash pattern, and its points sit slightly apart from the others'; the
/// keys are below the panels, away from the title. A panel whose values are
/// all 0 gets [0:1] ([-1:1] for a difference): gnuplot warns on an empty range.
std::string figure_script(const Figure& f, std::span<const Row> rows, const std::string& csv, const std::string& png) {
  const auto every_zero = [&](auto&& value) {
    return std::all_of(rows.begin(), rows.end(), [&](const Row& r) { return value(r); });
  };
  const auto paired_zero = [&](Summary PairedDifference::* m) {
    return every_zero([&](const Row& r) {
      return std::all_of(r.paired.begin(), r.paired.end(), [&](const auto& d) { return !d || (((*d).*m).mean == 0 && ((*d).*m).ci95 == 0); });
    });
  };
  std::vector<Panel> panels;
  if (f.number == 5 || f.number == 8) {
    panels.push_back({23, "successful sites (% of issued)", "Δ successful sites (%)", "100", 6, paired_zero(&PairedDifference::success_pct)});
  }
  panels.push_back({9, "NCT (completed sites)", "ΔNCT", every_zero([](const Row& r) { return r.nct.mean == 0; }) ? "1" : "*", 1,
                    paired_zero(&PairedDifference::nct)});
  panels.push_back({12, "NFT (failed sites)", "ΔNFT", every_zero([](const Row& r) { return r.nft.mean == 0; }) ? "1" : "*", 3,
                    paired_zero(&PairedDifference::nft)});
  std::vector<std::size_t> baselines;  // indices into kBaselines
  for (std::size_t b = 0; b < kBaselines.size(); ++b) {
    if (std::find(f.approaches.begin(), f.approaches.end(), Approach::Coba) != f.approaches.end() &&
        std::find(f.approaches.begin(), f.approaches.end(), kBaselines[b]) != f.approaches.end()) {
      baselines.push_back(b);
    }
  }
  const int layout_rows = baselines.empty() ? 1 : 2;
  const bool named = f.number == 0;  // the ablation: long labels, slanted
  std::string xtics;
  for (const SweepPoint& p : f.points) xtics += fmt::format("{}{} {}", xtics.empty() ? "" : ", ", gnuplot_quote(p.label), p.x);
  std::string s = fmt::format(
      "set terminal pngcairo size {},{} font 'Sans,10' noenhanced\nset output {}\nset datafile separator ','\n"
      "set key below center horizontal\nset bmargin {}\nset grid ytics\nset xtics ({}){}\nset offsets graph 0.05, graph 0.05, 0, 0\n"
      "set multiplot layout {},{} title {} font ',12'\n",
      600 * panels.size(), (named ? 520 : 450) * layout_rows, gnuplot_quote(png), named ? 11 : 6, xtics, named ? "\nset xtics rotate by 25 right" : "",
      layout_rows, panels.size(), gnuplot_quote(f.title));
  const std::string xlabel = f.parameter == "composition" ? "n_TYPE1/n_TYPE2/n_TYPE3" : f.parameter;
  // The approaches' points sit side by side (3 % of the axis apart), so
  // equal means do not hide each other's error bars.
  double x_min = f.points.front().x, x_max = f.points.front().x;
  for (const SweepPoint& p : f.points) {
    x_min = std::min(x_min, p.x);
    x_max = std::max(x_max, p.x);
  }
  const double dodge = 0.03 * std::max(x_max - x_min, 1.0);
  const auto shift = [&](std::size_t k, std::size_t count) { return dodge * (static_cast<double>(k) - 0.5 * static_cast<double>(count - 1)); };
  const auto series = [&](std::size_t k, std::size_t row, std::size_t count, int mean_column, Approach a, const std::string& title) {
    const Style st = style(a);
    // Rows are point-major: every `approaches`-th data line from `row` is one approach's.
    return fmt::format("{}{} skip 1 every {}::{} using ($5 + {:.6g}):{}:{} with yerrorlines lw 2 lc rgb '{}' pt {} ps 1.3 dt {} title {}",
                       k == 0 ? "" : ", \\\n     ", gnuplot_quote(csv), f.approaches.size(), row, shift(k, count), mean_column,
                       mean_column + 1, st.colour, st.point_type, st.dash, gnuplot_quote(title));
  };
  for (const Panel& panel : panels) {
    s += fmt::format("set xlabel {}\nset ylabel {}\nset yrange [0:{}]\nplot ", gnuplot_quote(xlabel),
                     gnuplot_quote(std::string(panel.name) + ", mean ± sd"), panel.top);
    for (std::size_t k = 0; k < f.approaches.size(); ++k) {
      s += series(k, k, f.approaches.size(), panel.column, f.approaches[k], style(f.approaches[k]).label);
    }
    s += "\n";
  }
  for (const Panel& panel : panels) {
    if (baselines.empty()) break;
    // The zero line first, under the differences.
    s += fmt::format("set ylabel {}\nset yrange [{}]\nplot 0 with lines lc rgb 'gray40' lw 1 dt 1 notitle, \\\n     ",
                     gnuplot_quote(fmt::format("{}, CoBA − baseline: paired mean ± 95 % CI", panel.difference)), panel.paired_zero ? "-1:1" : "*:*");
    for (std::size_t k = 0; k < baselines.size(); ++k) {
      const Approach b = kBaselines[baselines[k]];
      const int column = kPairedColumn + kPairedWidth * static_cast<int>(baselines[k]) + panel.paired_offset;
      s += series(k, 0, baselines.size(), column, b, fmt::format("CoBA − {}", style(b).label));
    }
    s += "\n";
  }
  return s + "unset multiplot\n";
}

/// The ablation's table: per variant, NCT and NFT per approach and CoBA's
/// paired differences to each baseline, mean ± 95 % half-width.
std::string ablation_markdown(const Figure& f, std::span<const Row> rows) {
  const auto switches = [](const std::string& label) {
    for (const AblationVariant& v : ablation_variants()) {
      if (v.label == label) return std::string(v.switches);
    }
    return std::string();
  };
  std::string head = "| variant | switches | runs |", rule = "|---|---|---:|";
  for (const char* metric : {"NCT", "NFT"}) {
    for (const Approach a : f.approaches) {
      head += fmt::format(" {} {} |", metric, style(a).label);
      rule += "---:|";
    }
  }
  for (const char* metric : {"ΔNCT", "ΔNFT"}) {
    for (const Approach b : kBaselines) {
      head += fmt::format(" {} CoBA − {} |", metric, style(b).label);
      rule += "---:|";
    }
  }
  std::string md = fmt::format(
      "# {}\n\n"
      "Each variant is the base config with the switches it names set, the rest as read. Every variant runs the\n"
      "same seeds for every approach (seed + run index), so CoBA and a baseline pair by run. NCT, NFT: mean over\n"
      "the runs; Δ: mean of CoBA − baseline per run ± the half-width of its 95 % confidence interval (Student's t).\n"
      "Written by `coba sweep --figure ablation` (docs/reproduction.md).\n\n{}\n{}\n",
      f.title, head, rule);
  for (std::size_t p = 0; p < f.points.size(); ++p) {
    std::string line;
    int runs = 0;
    for (const Summary Row::* m : {&Row::nct, &Row::nft}) {
      for (const Row& r : rows) {
        if (r.point != p) continue;
        line += fmt::format(" {:.2f} |", (r.*m).mean);
        runs = runs == 0 ? (r.*m).n : std::min(runs, (r.*m).n);
      }
    }
    for (const Summary PairedDifference::* m : {&PairedDifference::nct, &PairedDifference::nft}) {
      for (std::size_t b = 0; b < kBaselines.size(); ++b) {
        std::string cell = "–";
        for (const Row& r : rows) {
          if (r.point == p && r.paired[b]) cell = fmt::format("{:+.2f} ± {:.2f}", ((*r.paired[b]).*m).mean, ((*r.paired[b]).*m).ci95);
        }
        line += " " + cell + " |";
      }
    }
    md += fmt::format("| {} | {} | {} |{}\n", f.points[p].label, switches(f.points[p].label), runs, line);
  }
  return md;
}

}  // namespace

std::vector<PlannedRun> plan_sweep(std::span<const Figure> figures, int runs, std::int64_t steps, std::uint64_t seed) {
  std::vector<PlannedRun> plan;
  for (std::size_t i = 0; i < figures.size(); ++i) {
    for (const SweepRun& r : sweep_runs(figures[i], runs)) plan.push_back({i, r, run_fingerprint(figures[i], r, steps, seed)});
  }
  return plan;
}

FigureFiles figure_files(const Figure& f, std::size_t figure, std::span<const PlannedRun> plan, std::span<const SweepRunResult> results,
                         const std::string& csv_path, const std::string& png_path) {
  const std::vector<Row> rows = figure_rows(f, plan, results, figure);
  return {figure_csv(f, rows), figure_script(f, rows, csv_path, png_path), f.name == kAblationFigure ? ablation_markdown(f, rows) : ""};
}

}  // namespace coba::sim
