// coba allocate INSTANCE --method M: one auction round cleared by a heuristic
// (CoBA or a baseline, docs/baselines.md) or by the exact branch-and-bound.
#include <algorithm>
#include <cstdio>
#include <fmt/format.h>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "coba/atomic_file.hpp"
#include "coba/commands.hpp"
#include "coba/options.hpp"
#include "coba/io/input.hpp"
#include "coba/io/number.hpp"
#include "coba/study/method.hpp"
#include "coba/model/json_io.hpp"
#include "coba/model/load.hpp"
#include "coba/verify/check.hpp"

namespace coba::apps {
namespace {

struct AllocateCommandOptions {
  std::string instance;
  std::string method = "coba";
  std::string output;
  double time_limit = 0.0;
  bool json = false;
  bool stats = false;
};

int run_allocate(const AllocateCommandOptions& opt) {
  const std::optional<study::MethodSpec> parsed = study::parse_builtin_method(opt.method);
  if (!parsed) {
    std::cerr << "coba allocate: --method: expected coba, greedy, traderbots, cobos or exact, got \"" << opt.method << "\"\n";
    return kExitBadInput;
  }
  const study::MethodSpec& spec = *parsed;
  OpenedOutputs outputs = open_outputs({opt.instance}, {opt.output});
  if (!outputs.ok()) {
    std::cerr << "coba: " << outputs.error << '\n';
    return kExitBadInput;
  }
  const model::LoadResult loaded = model::load_instance(opt.instance);
  if (!loaded.error.message.empty()) {
    std::cerr << "coba: " << loaded.error.describe() << '\n';
    return kExitBadInput;
  }
  if (!loaded.problems.empty()) {
    std::cerr << "coba: " << opt.instance << ": not a meaningful instance:\n";
    for (const model::Problem& p : loaded.problems) std::cerr << "  " << p.describe() << '\n';
    return kExitBadInput;
  }
  const model::IndexedInstance ix = model::index_instance(loaded.instance);
  study::RunOptions ro;
  ro.time_limit = opt.time_limit;
  const study::MethodRun run = study::run_method(ix, spec, ro);
  // A heuristic must never return what the checker rejects (SPEC §4): such an
  // allocation is a bug in coba, never written out.
  if (run.allocated()) {
    const verify::Report report = verify::check_allocation(loaded.instance, run.allocation);
    if (!report.valid()) {
      std::cerr << "coba: internal error: the " << spec.name << " allocation fails verification: "
                << report.violations.front().describe() << '\n';
      return kExitInternal;
    }
  }
  if (run.allocated() && outputs.files[0] != nullptr &&
      !finish_output(*outputs.files[0], [&](std::ostream& o) { model::write_allocation(o, run.allocation); })) {
    return kExitBadInput;
  }
  const bool exact_limit = !spec.heuristic && !run.proven;
  // The report goes where the allocation does not.
  std::FILE* const report_to = opt.output == kStdoutName ? stderr : stdout;
  if (opt.json) {
    nlohmann::json j;
    j["instance"] = io::source_name(opt.instance);
    j["method"] = spec.name;
    j["status"] = run.allocated() ? "allocated" : (exact_limit ? "limit" : "failed");
    if (!spec.heuristic) j["proven"] = run.proven;
    if (run.allocated()) {
      j["cost"] = run.cost;
      j["uses_indirect"] = run.uses_indirect;
      std::ostringstream a;
      model::write_allocation(a, run.allocation);
      j["allocation"] = nlohmann::json::parse(a.str());
    } else {
      j["reason"] = run.reason;
      j["explanation"] = run.explanation;
    }
    nlohmann::json stats = nlohmann::json::object();
    for (const heuristic::StatItem& s : run.stats) stats[s.name] = s.value;
    if (!stats.contains("seconds")) stats["seconds"] = run.seconds;
    j["stats"] = stats;
    fmt::print(report_to, "{}\n", j.dump(2));
  } else {
    if (run.allocated()) {
      fmt::print(report_to, "{}: allocated by {}{}, cost {}\n", io::source_name(opt.instance), spec.name,
                 spec.heuristic ? "" : (run.proven ? " (optimal)" : " (limit reached, not proven optimal)"),
                 io::human_number(run.cost));
      for (const model::Award& a : run.allocation.awards) {
        const std::string who = a.winner == model::WinnerKind::Reserve    ? "reserve"
                                : a.winner == model::WinnerKind::Indirect ? a.robot + " via " + a.executor
                                                                          : a.robot;
        fmt::print(report_to, "  {} -> {} at {} (cost {})\n", a.node, who, io::human_number(a.start), io::human_number(a.cost.value_or(0.0)));
      }
    } else {
      // The reason once: most explanations start with it in words ("candidate absent (...): ...").
      std::string words = run.reason;
      std::replace(words.begin(), words.end(), '-', ' ');
      if (run.explanation.rfind(words, 0) == 0) {
        fmt::print(report_to, "{}: {} found no allocation: {}\n", io::source_name(opt.instance), spec.name, run.explanation);
      } else {
        fmt::print(report_to, "{}: {} found no allocation ({}): {}\n", io::source_name(opt.instance), spec.name, run.reason,
                   run.explanation);
      }
    }
    if (opt.stats) {
      bool timed = false;
      for (const heuristic::StatItem& s : run.stats) {
        fmt::print(report_to, "{}: {}\n", s.name, io::human_number(s.value));
        timed |= s.name == "seconds";
      }
      if (!timed) fmt::print(report_to, "seconds: {}\n", io::human_number(run.seconds));
    }
  }
  if (run.allocated()) return kExitOk;
  return exact_limit ? kExitUnknown : kExitNegative;
}

}  // namespace

void add_allocate_commands(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<AllocateCommandOptions>();
  CLI::App* cmd = app.add_subcommand(
      "allocate", "Clear one auction with a heuristic (coba, greedy, traderbots, cobos) or exactly; exit 0 allocated, "
                  "1 no allocation found, 2 bad input, 3 exact search stopped by --time-limit without one");
  cmd->add_option("instance", opt->instance, "Instance file (JSON, docs/instance-format.md; -: standard input)")->required();
  cmd->add_option("--method", opt->method, "coba, greedy, traderbots, cobos (docs/baselines.md) or exact (branch-and-bound)")
      ->capture_default_str();
  cmd->add_option("-o,--output", opt->output, "Write the allocation (docs/allocation-format.md; -: standard output)");
  cmd->add_option("--time-limit", opt->time_limit, "Seconds for --method exact (0: none)")->check(at_least(0));
  cmd->add_flag("--json", opt->json, "Print the result as JSON");
  cmd->add_flag("--stats", opt->stats, "Print the method's counters, name: value");
  cmd->callback([opt, &exit_code] { exit_code = run_allocate(*opt); });
}

}  // namespace coba::apps
