// coba solve INSTANCE: the exact clearing (SPEC §4) by branch-and-bound or CBC.
#include <cstdio>
#include <fmt/format.h>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "coba/atomic_file.hpp"
#include "coba/commands.hpp"
#include "coba/io/input.hpp"
#include "coba/io/number.hpp"
#include "coba/options.hpp"
#include "coba/model/indexed.hpp"
#include "coba/model/json_io.hpp"
#include "coba/model/load.hpp"
#include "coba/solver/branch_and_bound.hpp"
#include "coba/solver/certificate.hpp"
#include "coba/solver/milp.hpp"

namespace coba::apps {
namespace {

struct SolveOptions {
  std::string instance;
  std::string backend = "bb";
  double time_limit = 0.0;
  std::uint64_t node_limit = 0;
  std::string output;
  std::string proof;
  std::string write_lp;
  bool json = false;
  bool stats = false;
};

int run_solve(const SolveOptions& opt) {
  OpenedOutputs outputs = open_outputs({opt.instance}, {opt.output, opt.proof, opt.write_lp});
  if (!outputs.ok()) {
    std::cerr << "coba: " << outputs.error << '\n';
    return kExitBadInput;
  }
  AtomicFile* const allocation_file = outputs.files[0].get();
  AtomicFile* const proof_file = outputs.files[1].get();
  AtomicFile* const lp_file = outputs.files[2].get();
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
  solver::ClearingOptions co;
  co.time_limit_s = opt.time_limit;
  co.node_limit = opt.node_limit;
  if (lp_file != nullptr) {
    std::string error;
    solver::MilpOptions mo;
    mo.limits = co;
    const solver::LpExport exported = solver::write_lp(ix, mo, lp_file->stream());
    if (!exported.ok || !lp_file->commit(error)) {
      std::cerr << "coba: " << opt.write_lp << ": cannot write the LP: " << (exported.error.empty() ? error : exported.error)
                << '\n';
      return kExitBadInput;
    }
  }
  solver::BranchAndBoundStats stats;
  solver::MilpStats milp_stats;
  solver::CertificateWriter certificate(ix);
  solver::ClearingResult r;
  if (opt.backend == "cbc") {
    if (!opt.proof.empty()) {
      std::cerr << "coba: --proof needs --backend bb (the certificate is the branch-and-bound tree)\n";
      return kExitBadInput;
    }
    solver::MilpOptions mo;
    mo.limits = co;
    solver::MilpResult m = solver::solve_milp(ix, mo);
    if (!m.error.empty()) {
      std::cerr << "coba: CBC failed: " << m.error << '\n';
      return kExitInternal;
    }
    r = std::move(m.clearing);
    milp_stats = m.stats;
    stats.seconds = m.stats.seconds;
  } else {
    r = solver::solve_branch_and_bound(ix, co, &stats, opt.proof.empty() ? nullptr : &certificate);
  }
  if (proof_file != nullptr) {
    if (r.status == solver::ClearingStatus::Limit) {
      std::cerr << "coba: stopped by a limit: nothing proven, no certificate written to " << opt.proof << '\n';
    } else {
      std::string error;
      certificate.write(proof_file->stream(), r, co.tolerance);
      if (!proof_file->commit(error)) {
        std::cerr << "coba: " << error << '\n';
        return kExitBadInput;
      }
    }
  }

  if (r.has_allocation && allocation_file != nullptr) {
    std::string error;
    model::write_allocation(allocation_file->stream(), r.allocation);
    if (!allocation_file->commit(error)) {
      std::cerr << "coba: " << error << '\n';
      return kExitBadInput;
    }
  }
  // The report goes where the allocation does not.
  std::FILE* const report_to = opt.output == kStdoutName ? stderr : stdout;
  if (opt.json) {
    nlohmann::json j;
    j["instance"] = io::source_name(opt.instance);
    j["backend"] = opt.backend;
    j["status"] = solver::to_string(r.status);
    if (r.has_allocation) {
      j["cost"] = r.cost;
      std::ostringstream a;
      model::write_allocation(a, r.allocation);
      j["allocation"] = nlohmann::json::parse(a.str());
    }
    j["lower_bound"] = r.lower_bound == model::kInfinity ? nlohmann::json(nullptr) : nlohmann::json(r.lower_bound);
    if (r.status == solver::ClearingStatus::Unallocatable) {
      j["reason"] = solver::to_string(r.reason);
      j["absent_leaves"] = r.absent_leaves;
    }
    if (!r.explanation.empty()) j["explanation"] = r.explanation;
    if (opt.backend == "cbc") {
      j["stats"] = {{"variables", milp_stats.variables}, {"binaries", milp_stats.binaries},
                    {"constraints", milp_stats.constraints}, {"cbc_nodes", milp_stats.cbc_nodes},
                    {"cbc_seconds", milp_stats.cbc_seconds}, {"seconds", milp_stats.seconds}};
    } else {
      j["stats"] = {{"nodes", stats.nodes},
                  {"bound_prunes", stats.bound_prunes},
                  {"conflict_prunes", stats.conflict_prunes},
                  {"robot_prunes", stats.robot_prunes},
                  {"temporal_prunes", stats.temporal_prunes},
                  {"partial_temporal_prunes", stats.partial_temporal_prunes},
                  {"schedules", stats.schedules},
                  {"partial_schedules", stats.partial_schedules},
                  {"schedule_nodes", stats.schedule_nodes},
                  {"incumbents", stats.incumbents},
                  {"root_bound", stats.root_bound},
                  {"seconds", stats.seconds}};
    }
    fmt::print(report_to, "{}\n", j.dump(2));
  } else {
    switch (r.status) {
      case solver::ClearingStatus::Optimal:
        fmt::print(report_to, "{}: optimal, cost {}\n", io::source_name(opt.instance), io::human_number(r.cost));
        break;
      case solver::ClearingStatus::Unallocatable:
        fmt::print(report_to, "{}: unallocatable ({}): {}\n", io::source_name(opt.instance), solver::to_string(r.reason), r.explanation);
        break;
      case solver::ClearingStatus::Limit:
        if (r.has_allocation) {
          fmt::print(report_to, "{}: limit reached: best cost {}, lower bound {} (gap {:.3g}%)\n", io::source_name(opt.instance), io::human_number(r.cost),
                     io::human_number(r.lower_bound),
                     r.cost > 0 ? 100.0 * (r.cost - r.lower_bound) / r.cost : 0.0);
        } else {
          fmt::print(report_to, "{}: limit reached: no allocation found, lower bound {}\n", io::source_name(opt.instance), io::human_number(r.lower_bound));
        }
        break;
    }
    if (r.has_allocation) {
      for (const model::Award& a : r.allocation.awards) {
        std::string who = a.winner == model::WinnerKind::Reserve ? "reserve"
                          : a.winner == model::WinnerKind::Indirect ? a.robot + " via " + a.executor
                                                                     : a.robot;
        fmt::print(report_to, "  {} -> {} at {} (cost {})\n", a.node, who, io::human_number(a.start), io::human_number(a.cost.value_or(0.0)));
      }
    }
    if (opt.stats) fmt::print(report_to, "{}", opt.backend == "cbc" ? solver::format_stats(milp_stats) : solver::format_stats(stats));
  }
  switch (r.status) {
    case solver::ClearingStatus::Optimal: return kExitOk;
    case solver::ClearingStatus::Unallocatable: return kExitNegative;
    case solver::ClearingStatus::Limit: return kExitUnknown;
  }
  return kExitNegative;
}

}  // namespace

void add_solve_commands(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<SolveOptions>();
  CLI::App* solve = app.add_subcommand(
      "solve", "Clear one auction exactly: the minimum-cost allocation, or why none exists; exit 0 optimal, 1 "
               "unallocatable, 2 bad input, 3 stopped by a limit");
  solve->add_option("instance", opt->instance, "Instance file (JSON, docs/instance-format.md; -: standard input)")->required();
  solve->add_option("--backend", opt->backend, "bb (branch-and-bound, certificates) or cbc (the MILP, by COIN-OR CBC)")
      ->check(CLI::IsMember({"bb", "cbc"}))
      ->capture_default_str();
  solve->add_option("--write-lp", opt->write_lp, "Also write the MILP in CPLEX LP format, for other solvers");
  solve->add_option("--time-limit", opt->time_limit, "Seconds (0: none)")->check(at_least(0));
  solve->add_option("--node-limit", opt->node_limit, "Search nodes (0: none)");
  solve->add_option("-o,--output", opt->output, "Write the allocation (docs/allocation-format.md; -: standard output)");
  solve->add_option("--proof", opt->proof,
                    "Write an optimality (or unallocatability) certificate (docs/clearing-certificate.md)");
  solve->add_flag("--json", opt->json, "Print the result as JSON");
  solve->add_flag("--stats", opt->stats, "Print search statistics");
  solve->callback([opt, &exit_code] { exit_code = run_solve(*opt); });
}

}  // namespace coba::apps
