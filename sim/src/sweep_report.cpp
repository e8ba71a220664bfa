#include "coba/sim/sweep_report.hpp"

#include <algorithm>
#include <array>
#include <fmt/format.h>
#include <map>
#include <vector>

namespace coba::sim {

std::string gnuplot_quote(const std::string& s) {
  std::string out = "'";
  for (const char c : s) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

namespace {

/// The CSV of a figure: one row per point and approach. The columns after
/// mean_subnetworks_mean came later (open sites, the percentage of successful
/// sites): columns are only ever added at the end, so that a reader by
/// position still finds the older ones. Open sites are derived from the run
/// files (sites_issued − nct − nft, which RunResult's invariant makes the
/// count of sites open at the end), so older run files serve as they are.
std::string figure_csv(const Figure& f, std::span<const PlannedRun> jobs, std::span<const SweepRunResult> results, std::size_t fig) {
  std::string csv =
      "figure,parameter,point,label,x,social_entropy,approach,runs,nct_mean,nct_stddev,nct_ci95,nft_mean,nft_stddev,nft_ci95,"
      "sites_issued_mean,sites_discovered_mean,candidate_absent_mean,indirect_awards_mean,mean_subnetworks_mean,"
      "open_mean,open_stddev,open_ci95,success_pct_mean,success_pct_stddev,success_pct_ci95\n";
  for (std::size_t p = 0; p < f.points.size(); ++p) {
    for (const Approach a : f.approaches) {
      std::map<std::string, std::vector<double>> v;
      for (std::size_t k = 0; k < jobs.size(); ++k) {
        if (jobs[k].figure != fig || jobs[k].run.point != p || jobs[k].run.approach != a) continue;
        const SweepRunResult& r = results[k];
        v["nct"].push_back(static_cast<double>(r.nct));
        v["nft"].push_back(static_cast<double>(r.nft));
        v["issued"].push_back(static_cast<double>(r.sites_issued));
        v["discovered"].push_back(static_cast<double>(r.sites_discovered));
        v["absent"].push_back(static_cast<double>(r.auctions_candidate_absent));
        v["indirect"].push_back(static_cast<double>(r.indirect_awards));
        v["subnetworks"].push_back(r.mean_subnetworks);
        v["open"].push_back(static_cast<double>(r.sites_issued - r.nct - r.nft));
        // 100 · NCT / issued: the paper's "percentage of successful tasks"
        // (Figures 5 and 8); a run that issued no site has none.
        if (r.sites_issued > 0) v["success"].push_back(100.0 * static_cast<double>(r.nct) / static_cast<double>(r.sites_issued));
      }
      const Summary nct = summarize(v["nct"]), nft = summarize(v["nft"]), open = summarize(v["open"]), success = summarize(v["success"]);
      const auto mean = [&](const char* key) { return summarize(v[key]).mean; };
      const SweepPoint& pt = f.points[p];
      csv += fmt::format("{},{},{},{},{},{:.4f},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", f.number, f.parameter, p, pt.label,
                         pt.x, pt.social_entropy, to_string(a), nct.n, nct.mean, nct.stddev, nct.ci95, nft.mean, nft.stddev, nft.ci95,
                         mean("issued"), mean("discovered"), mean("absent"), mean("indirect"), mean("subnetworks"), open.mean, open.stddev,
                         open.ci95, success.mean, success.stddev, success.ci95);
    }
  }
  return csv;
}


/// A panel of a figure's PNG: the CSV column of its means (the next one holds
/// their standard deviations), its label and its y range's upper end.
struct Panel {
  int column;
  const char* name;
  const char* top;  ///< "*": gnuplot's choice
};

/// A gnuplot script that reads the CSV and draws NCT and NFT side by side,
/// mean ± one standard deviation per approach (as the paper's figures);
/// Figures 5 and 8, which the paper states as the percentage of successful
/// tasks, get that panel first. `all_zero[c]`: every value of panel c (NCT,
/// NFT) is 0, so [0:*] would be an empty range (gnuplot warns and widens it):
/// the panel gets [0:1].
std::string figure_script(const Figure& f, const std::string& csv, const std::string& png, const std::array<bool, 2>& all_zero) {
  std::vector<Panel> panels;
  if (f.number == 5 || f.number == 8) panels.push_back({23, "successful sites (% of issued)", "100"});
  panels.push_back({9, "NCT (completed sites)", all_zero[0] ? "1" : "*"});
  panels.push_back({12, "NFT (failed sites)", all_zero[1] ? "1" : "*"});
  std::string xtics;
  for (const SweepPoint& p : f.points) xtics += fmt::format("{}{} {}", xtics.empty() ? "" : ", ", gnuplot_quote(p.label), p.x);
  std::string s = fmt::format(
      "set terminal pngcairo size {},480 font 'Sans,10' noenhanced\nset output {}\nset datafile separator ','\n"
      "set key outside top center horizontal\nset grid ytics\nset xtics ({})\nset offsets graph 0.05, graph 0.05, 0, 0\n"
      "set multiplot layout 1,{} title {}\n",
      600 * panels.size(), gnuplot_quote(png), xtics, panels.size(), gnuplot_quote(f.title));
  const std::string xlabel = f.parameter == "composition" ? "n_TYPE1/n_TYPE2/n_TYPE3" : f.parameter;
  // The approaches' points sit side by side (1.5 % of the axis apart), so
  // equal means do not hide each other's error bars.
  double x_min = f.points.front().x, x_max = f.points.front().x;
  for (const SweepPoint& p : f.points) {
    x_min = std::min(x_min, p.x);
    x_max = std::max(x_max, p.x);
  }
  const double dodge = 0.015 * std::max(x_max - x_min, 1.0);
  for (const auto& [column, name, top] : panels) {
    s += fmt::format("set xlabel {}\nset ylabel {}\nset yrange [0:{}]\nplot ", gnuplot_quote(xlabel), gnuplot_quote(std::string(name) + ", mean ± sd"),
                     top);
    for (std::size_t k = 0; k < f.approaches.size(); ++k) {
      const std::string a = to_string(f.approaches[k]);
      const double shift = dodge * (static_cast<double>(k) - 0.5 * static_cast<double>(f.approaches.size() - 1));
      s += fmt::format("{}{} using ($5 + {:.6g}):(strcol(7) eq '{}' ? ${} : NaN):{} with yerrorlines lw 2 pt 7 title '{}'",
                       k == 0 ? "" : ", \\\n     ", gnuplot_quote(csv), shift, a, column, column + 1, a);
    }
    s += "\n";
  }
  return s + "unset multiplot\n";
}

/// Whether every run of figure `fig` has NCT 0, and NFT 0: a panel to draw on [0:1].
std::array<bool, 2> all_zero(std::span<const PlannedRun> jobs, std::span<const SweepRunResult> results, std::size_t fig) {
  std::array<bool, 2> zero{true, true};
  for (std::size_t k = 0; k < jobs.size(); ++k) {
    if (jobs[k].figure != fig) continue;
    zero[0] = zero[0] && results[k].nct == 0;
    zero[1] = zero[1] && results[k].nft == 0;
  }
  return zero;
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
  return {figure_csv(f, plan, results, figure), figure_script(f, csv_path, png_path, all_zero(plan, results, figure))};
}

}  // namespace coba::sim
