// coba gap: the gap study (docs/gap-study.md) — generated instances, every
// chosen heuristic and the exact solver on each, every allocation verified.
#include <fmt/format.h>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

#include "coba/atomic_file.hpp"
#include "coba/commands.hpp"
#include "coba/options.hpp"
#include "coba/gap_study.hpp"
#include "coba/progress.hpp"
#include "coba/model/generate.hpp"
#include "coba/model/json_io.hpp"
#include "coba/verify/check.hpp"

namespace coba::apps {
namespace {

struct GapCommandOptions {
  model::GenerateOptions generate;
  int count = 100;
  std::string methods = "coba,greedy,traderbots,cobos";
  std::string csv;
  std::string plot;
  double time_limit = 0.0;
  std::string regress_dir = "gap-failures";
  bool progress = false;
};

/// A method that misbehaved on one instance: its allocation fails the checker,
/// or it is cheaper than the proven optimum.
struct Misbehaviour {
  std::uint64_t seed = 0;
  MethodSpec method;
  model::Instance instance;
  std::string what;
};

constexpr double kTieTolerance = 1e-6;

double tolerance(double optimum) { return kTieTolerance * std::max(1.0, std::abs(optimum)); }

/// "The method still misbehaves on this instance", for shrinking.
bool still_fails(const model::Instance& inst, const MethodSpec& method, bool below_optimum, double time_limit) {
  const model::IndexedInstance ix = model::index_instance(inst);
  const MethodRun run = run_method(ix, method, {time_limit, false});
  if (!run.allocated) return false;
  if (!below_optimum) return !verify::check_allocation(inst, run.allocation).valid();
  const MethodRun exact = run_method(ix, {"exact", std::nullopt}, {time_limit, false});
  return exact.allocated && exact.proven && run.cost < exact.cost - tolerance(exact.cost);
}

/// "Candidate-absent without indirect bids, allocated with them."
bool rescued_by_indirect(const model::IndexedInstance& ix, const MethodSpec& method, const MethodRun& run, double time_limit) {
  if (!run.allocated || !run.uses_indirect) return false;
  return run_method(ix, method, {time_limit, true}).reason == "candidate-absent";
}

void draw_progress(int done, int total) {
  constexpr int kWidth = 40;
  const int filled = total == 0 ? kWidth : done * kWidth / total;
  std::cerr << '\r' << "coba gap [" << std::string(static_cast<std::size_t>(filled), '#')
            << std::string(static_cast<std::size_t>(kWidth - filled), '.') << "] " << done << '/' << total << std::flush;
}

int run_gap(const GapCommandOptions& opt) {
  if (const std::string bad = model::check_options(opt.generate); !bad.empty()) {
    std::cerr << "coba gap: " << bad << '\n';
    return kExitBadInput;
  }
  // Opened now: an unwritable --csv or --plot fails before the study, not after it.
  OpenedOutputs outputs = open_outputs({}, {opt.csv, opt.plot});
  if (!outputs.ok()) {
    std::cerr << "coba gap: " << outputs.error << '\n';
    return kExitBadInput;
  }
  std::vector<MethodSpec> methods;
  std::stringstream list(opt.methods);
  for (std::string name; std::getline(list, name, ',');) {
    MethodSpec spec;
    if (!parse_method_spec(name, spec) || !spec.heuristic) {
      std::cerr << "coba gap: --methods: expected a comma-separated list of coba, greedy, traderbots, cobos, got \"" << name
                << "\"\n";
      return kExitBadInput;
    }
    methods.push_back(spec);
  }
  if (methods.empty()) {
    std::cerr << "coba gap: --methods: no method given\n";
    return kExitBadInput;
  }
  const MethodSpec exact{"exact", std::nullopt};
  std::vector<MethodSpec> all = methods;
  all.push_back(exact);
  const bool progress = show_progress(opt.progress);

  std::vector<StudyRow> rows;
  std::vector<Misbehaviour> bugs;
  int exact_optimal = 0, exact_unallocatable = 0, exact_limit = 0;
  for (int k = 0; k < opt.count; ++k) {
    model::GenerateOptions g = opt.generate;
    g.seed = opt.generate.seed + static_cast<std::uint64_t>(k);
    const model::Instance inst = model::generate_instance(g);
    const model::IndexedInstance ix = model::index_instance(inst);
    std::vector<StudyRow> here;
    for (const MethodSpec& m : all) {
      StudyRow row;
      row.seed = g.seed;
      row.method = m.name;
      row.run = run_method(ix, m, {opt.time_limit, false});
      if (row.run.allocated) {
        const verify::Report report = verify::check_allocation(inst, row.run.allocation);
        if (!report.valid()) {
          row.verified = false;
          row.violation = report.violations.front().describe();
          bugs.push_back({g.seed, m, inst, "fails verification: " + row.violation});
        }
      }
      row.rescued = rescued_by_indirect(ix, m, row.run, opt.time_limit);
      here.push_back(std::move(row));
    }
    const MethodRun& ex = here.back().run;
    if (ex.allocated && ex.proven && here.back().verified) {
      ++exact_optimal;
      for (StudyRow& row : here) {
        row.optimum = ex.cost;
        if (!row.run.allocated || !row.verified) continue;
        row.gap = ex.cost > 0.0 ? row.run.cost / ex.cost - 1.0 : (row.run.cost <= tolerance(0.0) ? 0.0 : row.run.cost);
        row.tie = std::abs(row.run.cost - ex.cost) <= tolerance(ex.cost);
        if (row.run.cost < ex.cost - tolerance(ex.cost)) {
          row.below_optimum = true;
          const auto m = std::find_if(all.begin(), all.end(), [&](const MethodSpec& s) { return s.name == row.method; });
          bugs.push_back({g.seed, *m, inst, fmt::format("cost {} is below the proven optimum {}", row.run.cost, ex.cost)});
        }
      }
    } else if (ex.proven) {
      ++exact_unallocatable;
    } else {
      ++exact_limit;
    }
    for (StudyRow& row : here) rows.push_back(std::move(row));
    if (progress) draw_progress(k + 1, opt.count);
  }
  if (progress) std::cerr << '\n';

  const std::vector<MethodSummary> summaries = summarise(rows, all);
  fmt::print("coba gap: {} instances, seeds {}..{}; exact: {} optimal, {} unallocatable, {} stopped by the time limit\n",
             opt.count, opt.generate.seed, opt.generate.seed + static_cast<std::uint64_t>(opt.count) - 1, exact_optimal,
             exact_unallocatable, exact_limit);
  write_table(std::cout, summaries);
  bool files_ok = true;
  if (outputs.files[0] != nullptr) files_ok &= finish_output(*outputs.files[0], [&](std::ostream& o) { write_csv(o, rows); });
  if (outputs.files[1] != nullptr) {
    const std::string title = fmt::format("Optimality gap on {} instances (seed {}, {} with an optimum)", opt.count,
                                          opt.generate.seed, exact_optimal);
    files_ok &= finish_output(*outputs.files[1], [&](std::ostream& o) { write_gap_svg(o, summaries, title); });
  }
  if (!files_ok) return kExitBadInput;
  if (bugs.empty()) return kExitOk;

  // Every misbehaviour is a bug in coba: keep the smallest instance showing it.
  std::error_code ec;
  std::filesystem::create_directories(opt.regress_dir, ec);
  for (const Misbehaviour& b : bugs) {
    const bool below = b.what.find("below the proven optimum") != std::string::npos;
    const model::Instance small = shrink_instance(
        b.instance, [&](const model::Instance& x) { return still_fails(x, b.method, below, opt.time_limit); });
    const std::string path =
        (std::filesystem::path(opt.regress_dir) / fmt::format("{}-seed{}.json", b.method.name, b.seed)).string();
    const bool written = write_output(path, "shrunk instance", [&](std::ostream& o) { model::write_instance(o, small); });
    std::cerr << fmt::format("coba gap: BUG: {} on seed {} {}; shrunk instance ({} nodes, {} bids, {} robots) {}\n",
                             b.method.name, b.seed, b.what, small.tree.nodes.size(), small.bids.size(), small.robots.size(),
                             written ? "written to " + path + " (rerun: coba allocate " + path + " --method " +
                                           b.method.name + " -o A.json && coba verify " + path + " A.json)"
                                     : "could not be written");
  }
  return kExitNegative;
}

}  // namespace

void add_gap_commands(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<GapCommandOptions>();
  CLI::App* cmd = app.add_subcommand(
      "gap", "The gap study: heuristics against the exact optimum on generated instances (docs/gap-study.md); exit 0 "
             "done, 1 some allocation failed verification or beat the optimum (shrunk instances under --regress-dir), "
             "2 bad input");
  add_generate_options(*cmd, opt->generate);
  cmd->add_option("--count", opt->count, fmt::format("Number of instances, at most {} (instance k uses seed + k)", kMaxGapCount))
      ->check(between(1, kMaxGapCount))
      ->capture_default_str();
  cmd->add_option("--methods", opt->methods, "Comma-separated heuristics (the exact solver always runs)")->capture_default_str();
  cmd->add_option("--csv", opt->csv, "Write one row per instance and method");
  cmd->add_option("--plot", opt->plot, "Write the gap distribution per method as SVG (empirical CDF)");
  cmd->add_option("--time-limit", opt->time_limit, "Seconds per exact solve (0: none); stopped instances have no optimum")
      ->check(at_least(0));
  cmd->add_option("--regress-dir", opt->regress_dir, "Folder for shrunk instances a method misbehaves on")
      ->capture_default_str();
  cmd->add_flag("--progress", opt->progress, "Show the progress bar even when stderr is not a terminal");
  cmd->callback([opt, &exit_code] { exit_code = run_gap(*opt); });
}

}  // namespace coba::apps
