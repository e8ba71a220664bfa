// coba sweep: the experiments of the paper's §5.1, Figures 5-9, and the
// ablation of issue 19 (docs/reproduction.md). Every (point, approach, run)
// is one result file, written atomically once its run is done, so an
// interrupted sweep resumes where it stopped: a file whose fingerprint
// matches is reused, any other run is computed (in parallel). Then one CSV
// and one PNG per figure (and the ablation's Markdown table).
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
#include "coba/shard_options.hpp"
#include "coba/sim_config_input.hpp"
#include "coba/sim/config.hpp"
#include "coba/sim/sweep.hpp"
#include "coba/sweep_shard.hpp"

namespace coba::apps {
namespace {

namespace fs = std::filesystem;

struct SweepCommandOptions {
  std::vector<std::string> figures;
  int runs = 20;
  std::optional<std::int64_t> steps;
  std::optional<std::uint64_t> seed;
  std::string config;  ///< empty: Table 1's defaults
  std::string out = "sweep";
  unsigned jobs = 0;
  bool no_plot = false;
  bool progress = false;  ///< draw the bar even when stderr is not a terminal
  std::string shard;       ///< K/N: compute shard K of N of the runs only (docs/distributed.md)
  std::string shard_file;  ///< where the shard's results go, for coba merge
};

/// Counters of one sweep, printed `name: value`.
struct SweepStats {
  std::size_t runs_total = 0;
  std::size_t runs_reused = 0;  ///< found in the result files with a matching fingerprint
  std::size_t runs_computed = 0;
  double seconds = 0.0;  ///< wall time of the computed runs
};

fs::path run_file(const fs::path& dir, const sim::Figure& f, const sim::SweepRun& r) {
  return dir / sim::figure_stem(f) / "runs" / fmt::format("p{}-{}-r{}.json", r.point, sim::to_string(r.approach), r.run);
}

nlohmann::json to_json(const sim::SweepRunResult& r, const std::string& fingerprint) {
  nlohmann::json j = {{"format", sim::kSweepRunFormat}, {"fingerprint", fingerprint}};
  j.update(run_result_to_json(r));
  return j;
}

/// The stored result of a run, if the file holds one with this fingerprint.
std::optional<sim::SweepRunResult> read_run(const fs::path& file, const std::string& fingerprint) {
  std::ifstream in(file);
  if (!in) return std::nullopt;
  const nlohmann::json doc = nlohmann::json::parse(in, nullptr, false);
  if (doc.is_discarded() || !doc.is_object() || doc.value("fingerprint", "") != fingerprint) return std::nullopt;
  try {
    sim::SweepRunResult r;
    for (const auto& [name, field] : sim::kSweepRunCounts) r.*field = doc.at(name).get<std::int64_t>();
    r.mean_subnetworks = doc.at(sim::kSweepRunMean).get<double>();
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

int run_sweep(const SweepCommandOptions& opt) {
  const std::optional<sim::SimConfig> loaded = load_sim_config(opt.config, "coba sweep");
  if (!loaded) return kExitBadInput;
  sim::SimConfig base = *loaded;
  const std::int64_t steps = opt.steps.value_or(base.steps);
  const std::uint64_t seed = opt.seed.value_or(base.seed);
  base.steps = steps;  // validated below with the steps that will run (λ × steps bounds the sites)
  const SweepSpec spec{opt.figures, opt.runs, steps, seed, base};
  const std::optional<std::vector<sim::Figure>> made =
      make_figures(spec, opt.config.empty() ? std::string("the default config") : opt.config, "coba sweep");
  if (!made) return kExitBadInput;
  const std::vector<sim::Figure>& figures = *made;
  const std::optional<study::ShardArgument> shard_arg = parse_shard_options(opt.shard, opt.shard_file, "coba sweep");
  if (!shard_arg) return kExitBadInput;
  OpenedOutputs shard_output = open_outputs({}, {opt.shard_file});
  if (!shard_output.ok()) {
    std::cerr << "coba sweep: " << shard_output.error << '\n';
    return kExitBadInput;
  }

  const fs::path out(opt.out);
  std::error_code ec;
  for (const sim::Figure& f : figures) {
    fs::create_directories(out / sim::figure_stem(f) / "runs", ec);
    if (ec) {
      std::cerr << "coba sweep: " << out.string() << ": cannot create the output folder: " << ec.message() << '\n';
      return kExitBadInput;
    }
  }
  // Every run of the sweep; a shard keeps its share of them (docs/distributed.md).
  std::vector<sim::PlannedRun> jobs = sim::plan_sweep(figures, opt.runs, steps, seed);
  const std::size_t all_runs = jobs.size();
  const study::ShardRange range = study::shard_range(jobs.size(), shard_arg->index, shard_arg->of);
  jobs = std::vector<sim::PlannedRun>(jobs.begin() + static_cast<std::ptrdiff_t>(range.first),
                                      jobs.begin() + static_cast<std::ptrdiff_t>(range.last));
  std::vector<fs::path> files;
  for (const sim::PlannedRun& job : jobs) files.push_back(run_file(out, figures[job.figure], job.run));

  // Reuse what an earlier (perhaps interrupted) sweep stored; compute the rest.
  SweepStats stats;
  stats.runs_total = jobs.size();
  std::vector<sim::SweepRunResult> results(jobs.size());
  std::vector<std::size_t> missing;
  for (std::size_t k = 0; k < jobs.size(); ++k) {
    if (const auto stored = read_run(files[k], jobs[k].fingerprint)) {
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
    const sim::PlannedRun& job = jobs[missing[m]];
    results[missing[m]] = sim::run_sweep_point(figures[job.figure], job.run, steps, seed);
    std::string error;
    if (!write_file_atomically(files[missing[m]].string(), to_json(results[missing[m]], job.fingerprint).dump() + "\n", error)) {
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

  int code = kExitOk;
  if (shard_output.files[0] != nullptr) {
    // A shard writes its results for coba merge, no figures.
    SweepShard shard{shard_arg->index, shard_arg->of, range, spec, results, {}};
    for (const sim::PlannedRun& job : jobs) shard.fingerprints.push_back(job.fingerprint);
    if (!finish_output(*shard_output.files[0], [&](std::ostream& o) { o << sweep_shard_to_json(shard).dump() << '\n'; })) {
      return kExitBadInput;
    }
    std::cout << "shard: " << opt.shard_file << " (" << shard_arg->index << '/' << shard_arg->of << ": runs [" << range.first << ", "
              << range.last << ") of " << all_runs << ")\n";
  } else {
    code = write_sweep_figures(out, figures, jobs, results, opt.no_plot, "coba sweep");
    if (code == kExitBadInput) return code;
  }
  std::cout << "seed: " << seed << "\nsteps: " << steps << "\nruns_total: " << stats.runs_total << "\nruns_reused: " << stats.runs_reused << "\nruns_computed: " << stats.runs_computed
            << "\nseconds: " << fmt::format("{:.1f}", stats.seconds) << '\n';
  return code;
}

}  // namespace

void add_sweep_commands(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<SweepCommandOptions>();
  CLI::App* cmd = app.add_subcommand("sweep", "Run the experiments of the paper's Figures 5-9 and the ablation of issue 19 (docs/reproduction.md): CSV and PNG per "
                                     "figure, resumable");
  cmd->add_option("--figure,--figures", opt->figures,
                  "Figure(s): 5 (n_r), 6 (lambda), 7 (mu2), 8 (composition), 9 (mu1), ablation (issue 19's switches one at a time); "
                  "comma-separated or repeated")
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
  cmd->add_option("--shard", opt->shard,
                  "K/N: compute only shard K of N of all the runs (contiguous, balanced), for coba merge; no figures "
                  "(docs/distributed.md)");
  cmd->add_option("--shard-file", opt->shard_file, "With --shard: write the shard's results here (JSON, for coba merge)");
  cmd->callback([opt, &exit_code] { exit_code = run_sweep(*opt); });
}

}  // namespace coba::apps
