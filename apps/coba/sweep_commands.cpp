// coba sweep: the experiments of the paper's §5.1, Figures 5-9
// (docs/reproduction.md). Every (point, approach, run) is one result file,
// written atomically once its run is done, so an interrupted sweep resumes
// where it stopped: a file whose fingerprint matches is reused, any other
// run is computed (in parallel). Then one CSV and one PNG per figure.
#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <tuple>

#include "coba/atomic_file.hpp"
#include "coba/commands.hpp"
#include "coba/options.hpp"
#include "coba/progress.hpp"
#include "coba/sim_config_input.hpp"
#include "coba/sim/config.hpp"
#include "coba/sim/sweep.hpp"

namespace coba::apps {
namespace {

namespace fs = std::filesystem;

struct SweepCommandOptions {
  std::vector<int> figures;
  int runs = 20;
  std::optional<std::int64_t> steps;
  std::optional<std::uint64_t> seed;
  std::string config;  ///< empty: Table 1's defaults
  std::string out = "sweep";
  unsigned jobs = 0;
  bool no_plot = false;
  bool progress = false;  ///< draw the bar even when stderr is not a terminal
};

/// Counters of one sweep, printed `name: value`.
struct SweepStats {
  std::size_t runs_total = 0;
  std::size_t runs_reused = 0;  ///< found in the result files with a matching fingerprint
  std::size_t runs_computed = 0;
  double seconds = 0.0;  ///< wall time of the computed runs
};

/// One run of one figure, with where its result lives.
struct Job {
  std::size_t figure = 0;  ///< index into the figures
  sim::SweepRun run;
  fs::path file;
  std::string fingerprint;
};

fs::path run_file(const fs::path& dir, const sim::Figure& f, const sim::SweepRun& r) {
  return dir / fmt::format("fig{}", f.number) / "runs" / fmt::format("p{}-{}-r{}.json", r.point, sim::to_string(r.approach), r.run);
}

nlohmann::json to_json(const sim::SweepRunResult& r, const std::string& fingerprint) {
  return {{"format", "coba-sweep-run 1"},
          {"fingerprint", fingerprint},
          {"nct", r.nct},
          {"nft", r.nft},
          {"sites_issued", r.sites_issued},
          {"sites_discovered", r.sites_discovered},
          {"auctions_candidate_absent", r.auctions_candidate_absent},
          {"indirect_awards", r.indirect_awards},
          {"mean_subnetworks", r.mean_subnetworks}};
}

/// The stored result of a run, if the file holds one with this fingerprint.
std::optional<sim::SweepRunResult> read_run(const fs::path& file, const std::string& fingerprint) {
  std::ifstream in(file);
  if (!in) return std::nullopt;
  const nlohmann::json doc = nlohmann::json::parse(in, nullptr, false);
  if (doc.is_discarded() || !doc.is_object() || doc.value("fingerprint", "") != fingerprint) return std::nullopt;
  try {
    sim::SweepRunResult r;
    r.nct = doc.at("nct").get<std::int64_t>();
    r.nft = doc.at("nft").get<std::int64_t>();
    r.sites_issued = doc.at("sites_issued").get<std::int64_t>();
    r.sites_discovered = doc.at("sites_discovered").get<std::int64_t>();
    r.auctions_candidate_absent = doc.at("auctions_candidate_absent").get<std::int64_t>();
    r.indirect_awards = doc.at("indirect_awards").get<std::int64_t>();
    r.mean_subnetworks = doc.at("mean_subnetworks").get<double>();
    return r;
  } catch (const nlohmann::json::exception&) {
    return std::nullopt;  // not ours or damaged: compute it again
  }
}

std::string duration_text(double seconds) {
  const auto s = static_cast<long>(seconds + 0.5);
  return s >= 60 ? fmt::format("{}m{:02}s", s / 60, s % 60) : fmt::format("{}s", s);
}

/// "[#####.....] 12/40 runs" on stderr, redrawn in place; drawn only when
/// `shown` (show_progress()), timing the runs either way.
class Progress {
 public:
  Progress(std::size_t total, std::size_t reused, bool shown)
      : total_(total), done_(reused), reused_(reused), shown_(shown), start_(std::chrono::steady_clock::now()) {}
  void tick() {
    const std::lock_guard lock(mutex_);
    ++done_;
    draw();
  }
  void draw() const {
    if (!shown_) return;
    constexpr int kWidth = 30;
    const double fraction = total_ == 0 ? 1.0 : static_cast<double>(done_) / static_cast<double>(total_);
    const auto filled = static_cast<int>(fraction * kWidth);
    const double elapsed = seconds();
    const std::size_t computed = done_ - reused_;
    const std::string eta = computed == 0 ? "" : ", ~" + duration_text(elapsed / static_cast<double>(computed) * static_cast<double>(total_ - done_)) + " left";
    std::cerr << fmt::format("\rcoba sweep: [{}{}] {}/{} runs ({} reused), {}{}   ", std::string(static_cast<std::size_t>(filled), '#'),
                             std::string(static_cast<std::size_t>(kWidth - filled), '.'), done_, total_, reused_, duration_text(elapsed), eta)
              << std::flush;
  }
  [[nodiscard]] double seconds() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count(); }

 private:
  std::size_t total_, done_, reused_;
  bool shown_;
  std::chrono::steady_clock::time_point start_;
  mutable std::mutex mutex_;
};

/// The CSV of a figure: one row per point and approach.
std::string figure_csv(const sim::Figure& f, const std::vector<Job>& jobs, const std::vector<sim::SweepRunResult>& results, std::size_t fig) {
  std::string csv =
      "figure,parameter,point,label,x,social_entropy,approach,runs,nct_mean,nct_stddev,nct_ci95,nft_mean,nft_stddev,nft_ci95,"
      "sites_issued_mean,sites_discovered_mean,candidate_absent_mean,indirect_awards_mean,mean_subnetworks_mean\n";
  for (std::size_t p = 0; p < f.points.size(); ++p) {
    for (const sim::Approach a : f.approaches) {
      std::map<std::string, std::vector<double>> v;
      for (std::size_t k = 0; k < jobs.size(); ++k) {
        if (jobs[k].figure != fig || jobs[k].run.point != p || jobs[k].run.approach != a) continue;
        const sim::SweepRunResult& r = results[k];
        v["nct"].push_back(static_cast<double>(r.nct));
        v["nft"].push_back(static_cast<double>(r.nft));
        v["issued"].push_back(static_cast<double>(r.sites_issued));
        v["discovered"].push_back(static_cast<double>(r.sites_discovered));
        v["absent"].push_back(static_cast<double>(r.auctions_candidate_absent));
        v["indirect"].push_back(static_cast<double>(r.indirect_awards));
        v["subnetworks"].push_back(r.mean_subnetworks);
      }
      const sim::Summary nct = sim::summarize(v["nct"]), nft = sim::summarize(v["nft"]);
      const auto mean = [&](const char* key) { return sim::summarize(v[key]).mean; };
      const sim::SweepPoint& pt = f.points[p];
      csv += fmt::format("{},{},{},{},{},{:.4f},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", f.number, f.parameter, p, pt.label, pt.x,
                         pt.social_entropy, sim::to_string(a), nct.n, nct.mean, nct.stddev, nct.ci95, nft.mean, nft.stddev, nft.ci95,
                         mean("issued"), mean("discovered"), mean("absent"), mean("indirect"), mean("subnetworks"));
    }
  }
  return csv;
}

std::string gnuplot_quote(const std::string& s) {
  std::string out = "'";
  for (const char c : s) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

/// A gnuplot script that reads the CSV and draws NCT and NFT side by side,
/// mean ± one standard deviation per approach (as the paper's figures).
/// `all_zero[c]`: every value of panel c (NCT, NFT) is 0, so [0:*] would be
/// an empty range (gnuplot warns and widens it): the panel gets [0:1].
std::string figure_script(const sim::Figure& f, const fs::path& csv, const fs::path& png, const std::array<bool, 2>& all_zero) {
  std::string xtics;
  for (const sim::SweepPoint& p : f.points) xtics += fmt::format("{}{} {}", xtics.empty() ? "" : ", ", gnuplot_quote(p.label), p.x);
  std::string s = fmt::format(
      "set terminal pngcairo size 1200,480 font 'Sans,10' noenhanced\nset output {}\nset datafile separator ','\n"
      "set key outside top center horizontal\nset grid ytics\nset xtics ({})\nset offsets graph 0.05, graph 0.05, 0, 0\n"
      "set multiplot layout 1,2 title {}\n",
      gnuplot_quote(png.string()), xtics, gnuplot_quote(f.title));
  const std::string xlabel = f.parameter == "composition" ? "n_TYPE1/n_TYPE2/n_TYPE3" : f.parameter;
  // The approaches' points sit side by side (1.5 % of the axis apart), so
  // equal means do not hide each other's error bars.
  double x_min = f.points.front().x, x_max = f.points.front().x;
  for (const sim::SweepPoint& p : f.points) {
    x_min = std::min(x_min, p.x);
    x_max = std::max(x_max, p.x);
  }
  const double dodge = 0.015 * std::max(x_max - x_min, 1.0);
  for (const auto& [column, name, zero] : {std::tuple{9, "NCT (completed sites)", all_zero[0]}, std::tuple{12, "NFT (failed sites)", all_zero[1]}}) {
    s += fmt::format("set xlabel {}\nset ylabel {}\nset yrange [0:{}]\nplot ", gnuplot_quote(xlabel), gnuplot_quote(std::string(name) + ", mean ± sd"),
                     zero ? "1" : "*");
    for (std::size_t k = 0; k < f.approaches.size(); ++k) {
      const std::string a = sim::to_string(f.approaches[k]);
      const double shift = dodge * (static_cast<double>(k) - 0.5 * static_cast<double>(f.approaches.size() - 1));
      s += fmt::format("{}{} using ($5 + {:.6g}):(strcol(7) eq '{}' ? ${} : NaN):{} with yerrorlines lw 2 pt 7 title '{}'",
                       k == 0 ? "" : ", \\\n     ", gnuplot_quote(csv.string()), shift, a, column, column + 1, a);
    }
    s += "\n";
  }
  return s + "unset multiplot\n";
}

bool have_gnuplot() { return std::system("command -v gnuplot >/dev/null 2>&1") == 0; }

/// gnuplot on `script`; its messages (warnings included) are shown only when it fails.
bool run_gnuplot(const fs::path& script) {
  const fs::path log = script.string() + ".log";
  const std::string command = "gnuplot " + gnuplot_quote(script.string()) + " >" + gnuplot_quote(log.string()) + " 2>&1";
  const bool drawn = std::system(command.c_str()) == 0;
  if (!drawn) {
    std::ifstream in(log);
    for (std::string line; std::getline(in, line);) std::cerr << "gnuplot: " << line << '\n';
  }
  std::error_code ec;
  fs::remove(log, ec);
  return drawn;
}

/// Whether every run of figure `fig` has NCT 0, and NFT 0: a panel to draw on [0:1].
std::array<bool, 2> all_zero(const std::vector<Job>& jobs, const std::vector<sim::SweepRunResult>& results, std::size_t fig) {
  std::array<bool, 2> zero{true, true};
  for (std::size_t k = 0; k < jobs.size(); ++k) {
    if (jobs[k].figure != fig) continue;
    zero[0] = zero[0] && results[k].nct == 0;
    zero[1] = zero[1] && results[k].nft == 0;
  }
  return zero;
}

int run_sweep(const SweepCommandOptions& opt) {
  const std::optional<sim::SimConfig> loaded = load_sim_config(opt.config, "coba sweep");
  if (!loaded) return kExitBadInput;
  sim::SimConfig base = *loaded;
  const std::int64_t steps = opt.steps.value_or(base.steps);
  const std::uint64_t seed = opt.seed.value_or(base.seed);
  base.steps = steps;  // validated below with the steps that will run (λ × steps bounds the sites)
  std::vector<sim::Figure> figures;
  for (const int n : opt.figures) {
    std::optional<sim::Figure> f = sim::make_figure(n, base);
    if (!f) {
      std::cerr << "coba sweep: --figure: expected 5, 6, 7, 8 or 9, not " << n << '\n';
      return kExitBadInput;
    }
    for (const sim::SweepPoint& p : f->points) {
      if (const auto problems = sim::validate(p.config); !problems.empty()) {
        std::cerr << "coba sweep: " << (opt.config.empty() ? std::string("the default config") : opt.config) << ": figure " << n << ", point "
                  << p.label << ": at " << problems[0].describe() << '\n';
        return kExitBadInput;
      }
    }
    figures.push_back(std::move(*f));
  }

  const fs::path out(opt.out);
  std::error_code ec;
  std::vector<Job> jobs;
  for (std::size_t i = 0; i < figures.size(); ++i) {
    fs::create_directories(out / fmt::format("fig{}", figures[i].number) / "runs", ec);
    if (ec) {
      std::cerr << "coba sweep: " << out.string() << ": cannot create the output folder: " << ec.message() << '\n';
      return kExitBadInput;
    }
    for (const sim::SweepRun& r : sim::sweep_runs(figures[i], opt.runs)) {
      jobs.push_back({i, r, run_file(out, figures[i], r), sim::run_fingerprint(figures[i], r, steps, seed)});
    }
  }

  // Reuse what an earlier (perhaps interrupted) sweep stored; compute the rest.
  SweepStats stats;
  stats.runs_total = jobs.size();
  std::vector<sim::SweepRunResult> results(jobs.size());
  std::vector<std::size_t> missing;
  for (std::size_t k = 0; k < jobs.size(); ++k) {
    if (const auto stored = read_run(jobs[k].file, jobs[k].fingerprint)) {
      results[k] = *stored;
      ++stats.runs_reused;
    } else {
      missing.push_back(k);
    }
  }
  Progress progress(jobs.size(), stats.runs_reused, show_progress(opt.progress));
  progress.draw();
  std::mutex error_mutex;
  std::string write_error;
  sim::parallel_for(missing.size(), opt.jobs, [&](std::size_t m) {
    const Job& job = jobs[missing[m]];
    results[missing[m]] = sim::run_sweep_point(figures[job.figure], job.run, steps, seed);
    std::string error;
    if (!write_file_atomically(job.file.string(), to_json(results[missing[m]], job.fingerprint).dump() + "\n", error)) {
      const std::lock_guard lock(error_mutex);
      write_error = error;
    }
    progress.tick();
  });
  if (show_progress(opt.progress)) std::cerr << '\n';
  stats.runs_computed = missing.size();
  stats.seconds = progress.seconds();
  if (!write_error.empty()) {
    std::cerr << "coba sweep: " << write_error << '\n';
    return kExitBadInput;
  }

  const bool plot = !opt.no_plot && have_gnuplot();
  if (!opt.no_plot && !plot) std::cerr << "coba sweep: gnuplot not found (scripts/setup.sh installs gnuplot-nox): CSV and .gp script only\n";
  int code = kExitOk;
  for (std::size_t i = 0; i < figures.size(); ++i) {
    const sim::Figure& f = figures[i];
    const fs::path csv = out / fmt::format("fig{}.csv", f.number);
    const fs::path png = out / fmt::format("fig{}.png", f.number);
    const fs::path script = out / fmt::format("fig{}.gp", f.number);
    const fs::path partial = out / fmt::format("fig{}.png.part", f.number);
    std::string error;
    if (!write_file_atomically(csv.string(), figure_csv(f, jobs, results, i), error) || !write_file_atomically(script.string(), figure_script(f, csv, partial, all_zero(jobs, results, i)), error)) {
      std::cerr << "coba sweep: " << error << '\n';
      return kExitBadInput;
    }
    std::cout << "csv: " << csv.string() << '\n';
    if (!plot) continue;
    // gnuplot draws into a partial file, renamed over the PNG once complete.
    const bool drawn = run_gnuplot(script);
    if (drawn) fs::rename(partial, png, ec);
    if (!drawn || ec) {
      std::cerr << "coba sweep: gnuplot failed on " << script.string() << (ec ? ": " + ec.message() : "") << '\n';
      code = kExitNegative;
      continue;
    }
    std::cout << "png: " << png.string() << '\n';
  }
  std::cout << "seed: " << seed << "\nsteps: " << steps << "\nruns_total: " << stats.runs_total << "\nruns_reused: " << stats.runs_reused << "\nruns_computed: " << stats.runs_computed
            << "\nseconds: " << fmt::format("{:.1f}", stats.seconds) << '\n';
  return code;
}

}  // namespace

void add_sweep_commands(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<SweepCommandOptions>();
  CLI::App* cmd = app.add_subcommand("sweep", "Run the experiments of the paper's Figures 5-9 (docs/reproduction.md): CSV and PNG per figure, resumable");
  cmd->add_option("--figure", opt->figures, "Figure(s): 5 (n_r), 6 (lambda), 7 (mu2), 8 (composition), 9 (mu1); comma-separated or repeated")
      ->required()
      ->delimiter(',');
  cmd->add_option("--runs", opt->runs, fmt::format("Runs per point and approach, at most {} (seeds seed, seed+1, ...)", sim::kMaxSweepRuns))
      ->check(between(1, sim::kMaxSweepRuns))
      ->capture_default_str();
  cmd->add_option("--steps", opt->steps, fmt::format("Steps per run, at most {} (default: the config's run.steps, 100000)", sim::kMaxSteps))
      ->check(between(1, static_cast<double>(sim::kMaxSteps)));
  cmd->add_option("--seed", opt->seed, "Base seed (default: the config's run.seed)");
  cmd->add_option("--config", opt->config, "Base config (docs/sim.md); default: Table 1");
  cmd->add_option("--out", opt->out, "Output folder (results are reused from it)")->capture_default_str();
  cmd->add_option("--jobs", opt->jobs, "Threads (0: one per core)")->capture_default_str();
  cmd->add_flag("--no-plot", opt->no_plot, "Write the CSV and the gnuplot script, not the PNG");
  cmd->add_flag("--progress", opt->progress, "Show the progress bar even when stderr is not a terminal");
  cmd->callback([opt, &exit_code] { exit_code = run_sweep(*opt); });
}

}  // namespace coba::apps
