// coba sim: the disaster-response simulation of the paper's §5 (docs/sim.md).
#include <algorithm>
#include <array>
#include <fmt/format.h>
#include <iostream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "coba/atomic_file.hpp"
#include "coba/commands.hpp"
#include "coba/io/number.hpp"
#include "coba/options.hpp"
#include "coba/sim_config_input.hpp"
#include "coba/sim/config.hpp"
#include "coba/sim/report.hpp"
#include "coba/sim/simulation.hpp"
#include "coba/sim/sweep.hpp"

namespace coba::apps {
namespace {

struct SimCommandOptions {
  std::string config;  ///< empty: Table 1's defaults
  std::optional<std::uint64_t> seed;
  std::optional<std::int64_t> steps;
  std::optional<std::string> approach;
  std::string trace;
  int runs = 1;
  unsigned jobs = 0;
  bool json = false;
  bool stats = false;  ///< every statistic, `name: value`, instead of the table
};

/// `text` as one shell word: unchanged when it holds only characters no
/// shell treats specially, else in single quotes.
std::string shell_word(const std::string& text) {
  const bool plain = !text.empty() && text.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-./=+,:@%") ==
                                          std::string::npos;
  if (plain) return text;
  std::string out = "'";
  for (const char c : text) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

/// The command that replays a run of `seed` (docs/sim.md "Output").
std::string replay_command(const SimCommandOptions& opt, const sim::SimConfig& config, const std::string& seed) {
  std::string command = fmt::format("coba sim --seed {} --steps {} --approach {}", seed, config.steps, sim::to_string(config.approach));
  if (!opt.config.empty()) command += " --config " + shell_word(opt.config);
  return command;
}

/// A number of the table: counts as integers, means and percentages to 0.01.
std::string table_number(double value) { return io::human_number(value, 0.01); }

/// The table of one run: a row per headline figure, names aligned.
void print_run_table(const sim::RunResult& result, const char* approach) {
  const sim::Headline h = sim::headline(result);
  const auto d = [](std::int64_t v) { return static_cast<double>(v); };
  const std::vector<std::pair<std::string, std::string>> rows = {
      {"approach", approach},
      {"seed", std::to_string(result.seed)},
      {"steps", table_number(d(h.steps))},
      {"sites issued", table_number(d(h.sites_issued))},
      {"NCT (completed)", table_number(d(h.nct))},
      {"NFT (failed)", table_number(d(h.nft))},
      {"open at the end", table_number(d(h.open))},
      {"success %", h.success_pct ? table_number(*h.success_pct) : std::string("-")},
      {"mean sub-networks", table_number(h.mean_subnetworks)},
      {"auctions", table_number(d(h.auctions))},
      {"candidate-absent", table_number(d(h.candidate_absent))},
      {"indirect awards", table_number(d(h.indirect_awards))},
  };
  std::size_t width = 0;
  for (const auto& row : rows) width = std::max(width, row.first.size());
  for (const auto& [name, value] : rows) std::cout << fmt::format("{:<{}}  {}\n", name, width, value);
}

/// The columns of the `--runs` table: a heading and the headline member it shows.
struct RunsColumn {
  const char* heading;
  const char* item;  ///< a headline_items() name
};
constexpr std::array<RunsColumn, 9> kRunsColumns = {{{"issued", "sites_issued"},
                                                     {"NCT", "nct"},
                                                     {"NFT", "nft"},
                                                     {"open", "open"},
                                                     {"success%", "success_pct"},
                                                     {"subnets", "mean_subnetworks"},
                                                     {"auctions", "auctions"},
                                                     {"absent", "candidate_absent"},
                                                     {"indirect", "indirect_awards"}}};
constexpr std::size_t kRunsColumnWidth = 9;

/// One row of the `--runs` table: its first two cells, then a value per column ("-" for none).
std::string runs_row(const std::string& first, std::size_t first_width, const std::string& second, std::size_t second_width,
                     const std::vector<std::string>& cells) {
  std::string row = fmt::format("{:<{}}  {:<{}}", first, first_width, second, second_width);
  for (const std::string& cell : cells) row += fmt::format(" {:>{}}", cell, kRunsColumnWidth);
  return row + '\n';
}

std::optional<double> item_value(const std::vector<std::pair<std::string, double>>& items, const std::string& name) {
  for (const auto& [n, v] : items) {
    if (n == name) return v;
  }
  return std::nullopt;
}

/// Mean, standard deviation and 95 % half-width of named values that arrive
/// one run at a time; a name missing from a run is not counted for that run
/// (success_pct of a run that issued no site).
class NamedSummaries {
 public:
  void add(const std::vector<std::pair<std::string, double>>& items) {
    for (const auto& [name, value] : items) {
      auto it = std::find_if(entries_.begin(), entries_.end(), [&](const auto& e) { return e.first == name; });
      if (it == entries_.end()) it = entries_.insert(entries_.end(), {name, sim::RunningSummary{}});
      it->second.add(value);
    }
  }
  [[nodiscard]] std::optional<sim::Summary> of(const std::string& name) const {
    for (const auto& [n, s] : entries_) {
      if (n == name) return s.summary();
    }
    return std::nullopt;
  }
  [[nodiscard]] const std::vector<std::pair<std::string, sim::RunningSummary>>& entries() const { return entries_; }

 private:
  std::vector<std::pair<std::string, sim::RunningSummary>> entries_;  ///< in the order the names first came
};

/// `field` of each summary by name; with `names`, in their order, null for
/// a name no run had (success_pct when no run issued a site).
nlohmann::ordered_json summary_json(const NamedSummaries& summaries, double sim::Summary::*field, const std::vector<std::string>& names = {}) {
  nlohmann::ordered_json out = nlohmann::ordered_json::object();
  if (names.empty()) {
    for (const auto& [name, s] : summaries.entries()) out[name] = s.summary().*field;
    return out;
  }
  for (const std::string& name : names) {
    const std::optional<sim::Summary> s = summaries.of(name);
    out[name] = s ? nlohmann::ordered_json((*s).*field) : nlohmann::ordered_json(nullptr);
  }
  return out;
}

int run_sim(const SimCommandOptions& opt) {
  OpenedOutputs outputs = open_outputs({opt.config}, {opt.trace});
  if (!outputs.ok()) {
    std::cerr << "coba sim: " << outputs.error << '\n';
    return kExitBadInput;
  }
  std::optional<sim::SimConfig> loaded = load_sim_config(opt.config, "coba sim");
  if (!loaded) return kExitBadInput;
  sim::SimConfig& config = *loaded;
  if (opt.seed) config.seed = *opt.seed;
  if (opt.steps) config.steps = *opt.steps;
  if (opt.approach && !sim::parse_approach(*opt.approach, config.approach)) {
    std::cerr << "coba sim: --approach: expected coba, traderbots or cobos, not \"" << *opt.approach << "\"\n";
    return kExitBadInput;
  }
  if (const auto problems = sim::validate(config); !problems.empty()) {
    const std::string source = opt.config.empty() ? std::string("the default config") : opt.config;
    for (const model::Problem& p : problems) std::cerr << "coba sim: " << source << ": at " << p.describe() << '\n';
    return kExitBadInput;
  }
  if (!opt.trace.empty() && opt.runs > 1) {
    std::cerr << "coba sim: --trace records one run; drop it or use --runs 1\n";
    return kExitBadInput;
  }
  const char* approach = sim::to_string(config.approach);

  if (opt.runs == 1) {
    const sim::RunResult result =
        sim::run_simulation(config, {.seed = config.seed, .steps = config.steps, .trace = !opt.trace.empty()});
    if (opt.json) {
      std::cout << sim::run_json(result, config.approach) << '\n';
    } else if (opt.stats) {
      std::cout << "approach: " << approach << "\nseed: " << result.seed << '\n';
      for (const auto& [name, value] : sim::stat_items(result)) std::cout << name << ": " << io::human_number(value) << '\n';
      std::cout << "replay: " << replay_command(opt, config, std::to_string(result.seed)) << '\n';
    } else {
      print_run_table(result, approach);
      std::cout << "\nreplay: " << replay_command(opt, config, std::to_string(result.seed)) << '\n';
    }
    if (outputs.files[0] != nullptr &&
        !finish_output(*outputs.files[0], [&](std::ostream& o) { sim::write_trace(o, result.trace, config); })) {
      return kExitBadInput;
    }
    return kExitOk;
  }

  // Runs k = 0..runs-1 use seeds seed + k, each printed as it ends (in
  // order); then mean and sample standard deviation per statistic, kept
  // running so that nothing grows with the number of runs.
  const auto runs = static_cast<std::size_t>(opt.runs);
  const bool table = !opt.json && !opt.stats;
  // The table's first columns: "k/R" and the seed (the last seed is not
  // always the widest: seed + k wraps around at 2^64).
  const std::size_t run_width = std::max<std::size_t>(4, 2 * std::to_string(runs).size() + 1);
  const std::size_t seed_width = std::max({std::size_t{4}, std::to_string(config.seed).size(),
                                           std::to_string(config.seed + static_cast<std::uint64_t>(runs - 1)).size()});
  if (opt.stats) std::cout << "approach: " << approach << "\nruns: " << opt.runs << '\n' << std::flush;
  if (table) {
    std::cout << fmt::format("approach {}, {} runs of {} steps, seeds {} to {}\n", approach, opt.runs, config.steps, config.seed,
                             config.seed + static_cast<std::uint64_t>(runs - 1));
    std::vector<std::string> headings;
    for (const RunsColumn& c : kRunsColumns) headings.emplace_back(c.heading);
    std::cout << runs_row("run", run_width, "seed", seed_width, headings) << std::flush;
  }
  NamedSummaries headlines, stats;
  sim::run_each(
      config, runs, [&](std::size_t k) { return config.seed + static_cast<std::uint64_t>(k); }, config.steps, opt.jobs,
      [&](std::size_t k, const sim::RunResult& r) {
        const auto items = sim::headline_items(sim::headline(r));
        headlines.add(items);
        stats.add(sim::stat_items(r));
        if (opt.json) {
          std::cout << sim::run_json(r, config.approach, k) << '\n';
        } else if (opt.stats) {
          std::cout << fmt::format("run: {}/{} seed: {} nct: {} nft: {} open: {} sites_issued: {}\n", k + 1, runs, r.seed,
                                   io::human_number(static_cast<double>(r.stats.nct)), io::human_number(static_cast<double>(r.stats.nft)),
                                   r.sites_open, r.stats.sites_issued);
        } else {
          std::vector<std::string> cells;
          for (const RunsColumn& c : kRunsColumns) {
            const std::optional<double> v = item_value(items, c.item);
            cells.push_back(v ? table_number(*v) : std::string("-"));
          }
          std::cout << runs_row(fmt::format("{}/{}", k + 1, runs), run_width, std::to_string(r.seed), seed_width, cells);
        }
        std::cout << std::flush;
      });
  if (opt.json) {
    nlohmann::ordered_json summary = nlohmann::ordered_json::object();
    summary["type"] = "summary";
    summary["approach"] = approach;
    summary["runs"] = runs;
    summary["first_seed"] = config.seed;
    summary["steps"] = config.steps;
    // Every headline name, success_pct among them even if no run had one.
    sim::Headline any;
    any.success_pct = 0.0;
    std::vector<std::string> names;
    for (const auto& item : sim::headline_items(any)) names.push_back(item.first);
    const std::optional<sim::Summary> success = headlines.of("success_pct");
    summary["success_pct_runs"] = success ? success->n : 0;
    summary["mean"] = summary_json(headlines, &sim::Summary::mean, names);
    summary["stddev"] = summary_json(headlines, &sim::Summary::stddev, names);
    summary["ci95"] = summary_json(headlines, &sim::Summary::ci95, names);
    summary["stats"] = {{"mean", summary_json(stats, &sim::Summary::mean)}, {"stddev", summary_json(stats, &sim::Summary::stddev)}};
    std::cout << summary.dump() << '\n';
  } else if (opt.stats) {
    for (const auto& [name, s] : stats.entries()) {
      std::cout << name << "_mean: " << io::human_number(s.summary().mean) << '\n';
      std::cout << name << "_stddev: " << io::human_number(s.summary().stddev) << '\n';
    }
    std::cout << "replay: " << replay_command(opt, config, "SEED") << " (SEED: a run's seed)\n";
  } else {
    for (const auto& [label, field] : {std::pair{"mean", &sim::Summary::mean}, std::pair{"sd", &sim::Summary::stddev},
                                       std::pair{"ci95", &sim::Summary::ci95}}) {
      std::vector<std::string> cells;
      for (const RunsColumn& c : kRunsColumns) {
        const std::optional<sim::Summary> s = headlines.of(c.item);
        cells.push_back(s ? table_number((*s).*field) : std::string("-"));
      }
      std::cout << runs_row(label, run_width, "", seed_width, cells);
    }
    std::cout << "\nreplay a run: " << replay_command(opt, config, "SEED") << " (SEED from its row)\n";
  }
  return kExitOk;
}

}  // namespace

void add_sim_commands(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<SimCommandOptions>();
  CLI::App* cmd = app.add_subcommand("sim", "Run the disaster-response simulation (paper §5; docs/sim.md); prints NCT, NFT, open sites and statistics");
  cmd->add_option("--config", opt->config, "Config file (JSON, docs/sim.md; data/paper/table1.json holds Table 1; -: standard input); default: Table 1");
  cmd->add_option("--seed", opt->seed, "Seed (overrides the config's run.seed)");
  cmd->add_option("--steps", opt->steps, fmt::format("Time steps, at most {} (overrides run.steps)", sim::kMaxSteps))
      ->check(between(0, static_cast<double>(sim::kMaxSteps)));
  cmd->add_option("--approach", opt->approach, "coba, traderbots or cobos (overrides run.approach)");
  cmd->add_option("--trace", opt->trace, "Write the event log (JSON lines) here");
  cmd->add_option("--runs", opt->runs,
                  fmt::format("Independent runs, at most {}, seeds seed, seed+1, ...; prints each run as it ends, then mean and standard "
                              "deviation",
                              sim::kMaxRuns))
      ->check(between(1, sim::kMaxRuns))
      ->capture_default_str();
  cmd->add_option("--jobs", opt->jobs, "Threads for --runs (0: one per core)")->capture_default_str();
  cmd->add_flag("--stats", opt->stats, "Print every statistic, name: value, instead of the table");
  cmd->add_flag("--json", opt->json,
                "Print JSON instead (docs/sim.md \"Output\"): one object for one run; with --runs JSON lines, one per run, then a "
                "summary");
  cmd->callback([opt, &exit_code] { exit_code = run_sim(*opt); });
}

}  // namespace coba::apps
