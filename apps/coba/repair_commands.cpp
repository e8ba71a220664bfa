// coba repair INSTANCE ALLOCATION: the nearest schedule for the same cut and
// winners (solver/repair.hpp).
#include <fmt/format.h>
#include <fmt/ostream.h>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "coba/atomic_file.hpp"
#include "coba/commands.hpp"
#include "coba/io/number.hpp"
#include "coba/options.hpp"
#include "coba/model/json_io.hpp"
#include "coba/model/load.hpp"
#include "coba/solver/repair.hpp"

namespace coba::apps {
namespace {

struct RepairCommandOptions {
  std::string instance;
  std::string allocation;
  std::string output;  ///< empty or "-": standard output
  std::string proof;
  double margin = solver::RepairOptions{}.margin;
  std::uint64_t qp_limit = solver::RepairOptions{}.qp_limit;
  bool stats = false;
  bool json = false;
};

nlohmann::json report_json(const solver::RepairResult& r, const RepairCommandOptions& opt) {
  nlohmann::json out;
  out["instance"] = opt.instance;
  out["allocation"] = opt.allocation;
  out["status"] = solver::to_string(r.status);
  out["has_schedule"] = r.has_schedule;
  if (r.has_schedule) {
    out["shifts"] = nlohmann::json::array();
    for (const solver::NodeShift& s : r.shifts) {
      out["shifts"].push_back({{"node", s.node}, {"old", s.old_start}, {"new", s.new_start}, {"shift", s.shift}});
    }
    out["squared_shift"] = r.squared_distance;
    out["gap"] = r.gap;
  }
  if (!r.problems.empty()) out["problems"] = r.problems;
  if (!r.explanation.empty()) out["explanation"] = r.explanation;
  out["proof"] = !r.proof.empty();
  const solver::RepairStats& s = r.stats;
  out["stats"] = {{"nodes", s.nodes},
                  {"qps", s.qps},
                  {"pc_prunes", s.pc_prunes},
                  {"stn_prunes", s.stn_prunes},
                  {"bound_prunes", s.bound_prunes},
                  {"pair_branches", s.pair_branches},
                  {"hull_branches", s.hull_branches},
                  {"candidates", s.candidates},
                  {"polished", s.polished},
                  {"qp_failures", s.qp_failures},
                  {"numeric_rejects", s.numeric_rejects},
                  {"seconds", s.seconds}};
  return out;
}

void print_report(std::ostream& out, const solver::RepairResult& r, const RepairCommandOptions& opt) {
  switch (r.status) {
    case solver::RepairStatus::InvalidAllocation:
      fmt::print(out, "{}: the cut or the winners are wrong ({} problem{}); repair only moves start times:\n",
                 opt.allocation, r.problems.size(), r.problems.size() == 1 ? "" : "s");
      for (const std::string& p : r.problems) fmt::print(out, "  {}\n", p);
      return;
    case solver::RepairStatus::Infeasible:
      fmt::print(out, "{}\n", r.explanation);
      return;
    case solver::RepairStatus::Limit:
    case solver::RepairStatus::Repaired: break;
  }
  if (!r.has_schedule) {
    fmt::print(out, "{}\n", r.explanation);
    return;
  }
  for (const solver::NodeShift& s : r.shifts) {
    const std::string shift = io::human_number(s.shift);
    fmt::print(out, "{}: start {} -> {} (shift {}{})\n", s.node, io::human_number(s.old_start),
               io::human_number(s.new_start), shift.front() == '-' ? "" : "+", shift);
  }
  fmt::print(out, "squared shift: {}\n", io::human_number(r.squared_distance));
  if (r.squared_distance == 0.0) fmt::print(out, "the given schedule already meets every constraint\n");
  if (r.status == solver::RepairStatus::Limit) fmt::print(out, "{}\n", r.explanation);
}

int run_repair(const RepairCommandOptions& opt) {
  // Files are opened before the work, so that a path that cannot be written
  // fails at once.
  const std::string output = opt.output.empty() ? std::string(kStdoutName) : opt.output;
  const bool to_stdout = output == kStdoutName;
  OpenedOutputs outputs = open_outputs({opt.instance, opt.allocation}, {output, opt.proof});
  if (!outputs.ok()) {
    std::cerr << "coba: " << outputs.error << '\n';
    return kExitBadInput;
  }
  AtomicFile& out_file = *outputs.files[0];
  AtomicFile* const proof_file = outputs.files[1].get();
  const model::LoadResult loaded = model::load_instance(opt.instance);
  if (!loaded.error.message.empty()) {
    std::cerr << "coba: " << loaded.error.describe() << '\n';
    return kExitBadInput;
  }
  if (!loaded.problems.empty()) {
    std::cerr << fmt::format("coba: {}: not a meaningful instance ({} problem{}):\n", opt.instance,
                             loaded.problems.size(), loaded.problems.size() == 1 ? "" : "s");
    for (const model::Problem& p : loaded.problems) std::cerr << "  " << p.describe() << '\n';
    return kExitBadInput;
  }
  const model::AllocationRead read = model::read_allocation_file(opt.allocation);
  if (!read.ok()) {
    std::cerr << "coba: " << read.error.describe() << '\n';
    return kExitBadInput;
  }
  solver::RepairOptions options;
  options.margin = opt.margin;
  options.qp_limit = opt.qp_limit;
  const solver::RepairResult r = solver::repair_schedule(loaded.instance, read.allocation, options);

  // The report goes where the allocation does not.
  std::ostream& report = to_stdout ? std::cerr : std::cout;
  if (opt.json) {
    report << report_json(r, opt).dump(2) << '\n';
  } else {
    print_report(report, r, opt);
  }
  if (opt.stats) std::cerr << solver::format_stats(r.stats);

  std::string error;
  if (proof_file != nullptr) {
    if (r.proof.empty()) {
      std::cerr << "coba: no proof written to " << opt.proof
                << (r.status == solver::RepairStatus::Infeasible
                        ? ": the reason is metric, not qualitative (see the explanation)\n"
                        : ": a schedule exists or was not refuted\n");
    } else {
      proof_file->stream() << r.proof;
      if (!proof_file->commit(error)) {
        std::cerr << "coba: " << error << '\n';
        return kExitBadInput;
      }
    }
  }
  if (!r.has_schedule) return kExitNegative;
  if (!finish_output(out_file, [&](std::ostream& o) { model::write_allocation(o, r.allocation); })) return kExitBadInput;
  return kExitOk;
}

}  // namespace

void add_repair_commands(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<RepairCommandOptions>();
  CLI::App* repair = app.add_subcommand(
      "repair",
      "Keep an allocation's cut and winners and move its start times as little as possible (least squares) so "
      "that every temporal constraint, window and earliest start holds. The repaired allocation goes to -o OUT, "
      "or to standard output (the report then goes to standard error). Exit 0 repaired, 1 no schedule exists for "
      "these winners (or none was found within --qp-limit; the message says which) or the cut or winners are "
      "wrong, 2 unreadable input");
  repair->add_option("instance", opt->instance, "Instance file (coba-instance 1; -: standard input)")->required();
  repair->add_option("allocation", opt->allocation, "Allocation file (coba-allocation 1)")->required();
  repair->add_option("-o,--output", opt->output,
                     "Write the repaired allocation here (default '-': standard output, the report to standard error)");
  repair->add_option("--margin", opt->margin,
                     "Separation of strict comparisons: margin x min(1, shortest awarded duration), at least 1e-5")
      ->check(above(0))
      ->capture_default_str();
  repair->add_option("--qp-limit", opt->qp_limit, "Most QPs (Ipopt solves) the search may use (0: no limit)")
      ->capture_default_str();
  repair->add_option("--proof", opt->proof,
                     "When the temporal relations themselves are inconsistent, write their refutation (qcn-proof 1, "
                     "checked by 'coba proof check') here");
  repair->add_flag("--stats", opt->stats, "Print search statistics (name: value) to standard error");
  repair->add_flag("--json", opt->json, "Print the report as JSON");
  repair->callback([opt, &exit_code] { exit_code = run_repair(*opt); });
}

}  // namespace coba::apps
