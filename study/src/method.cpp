#include "coba/study/method.hpp"

#include <algorithm>
#include <chrono>
#include <fmt/format.h>

#include "coba/solver/branch_and_bound.hpp"
#include "coba/study/external.hpp"

namespace coba::study {
namespace {

bool is_name_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '.' || c == '-';
}

model::Instance without_indirect_bids(const model::Instance& instance) {
  model::Instance direct = instance;
  std::erase_if(direct.bids, [](const model::Bid& b) { return b.indirect(); });
  return direct;
}

MethodRun run_heuristic(const model::IndexedInstance& ix, heuristic::Method method, const RunOptions& options) {
  MethodRun run;
  heuristic::AllocateOptions ao;
  ao.direct_only = options.direct_only;
  heuristic::HeuristicResult r = heuristic::allocate(ix, method, ao);
  run.end = r.status == heuristic::AllocationStatus::Allocated ? RunEnd::Allocated : RunEnd::NoAllocation;
  run.cost = r.cost;
  run.reason = heuristic::to_string(r.reason);
  run.explanation = std::move(r.explanation);
  run.uses_indirect = r.uses_indirect;
  run.allocation = std::move(r.allocation);
  run.stats = std::move(r.stats);
  return run;
}

MethodRun run_exact(const model::IndexedInstance& ix, const RunOptions& options) {
  MethodRun run;
  const model::IndexedInstance* target = &ix;
  model::Instance direct;
  model::IndexedInstance direct_ix;
  if (options.direct_only) {
    direct = without_indirect_bids(*ix.source);
    direct_ix = model::index_instance(direct);
    target = &direct_ix;
  }
  solver::ClearingOptions co;
  co.time_limit_s = options.time_limit;
  co.stop = options.stop;
  solver::BranchAndBoundStats s;
  solver::ClearingResult r = solver::solve_branch_and_bound(*target, co, &s);
  run.end = r.has_allocation ? RunEnd::Allocated : RunEnd::NoAllocation;
  run.proven = r.status != solver::ClearingStatus::Limit;
  run.cost = r.cost;
  run.lower_bound = r.lower_bound;
  run.reason = r.status == solver::ClearingStatus::Limit && !r.has_allocation ? "limit" : solver::to_string(r.reason);
  run.explanation = std::move(r.explanation);
  run.allocation = std::move(r.allocation);
  for (const model::Award& a : run.allocation.awards) run.uses_indirect |= a.winner == model::WinnerKind::Indirect;
  const auto add = [&](const char* name, double v) { run.stats.push_back({name, v}); };
  add("nodes", static_cast<double>(s.nodes));
  add("bound_prunes", static_cast<double>(s.bound_prunes));
  add("conflict_prunes", static_cast<double>(s.conflict_prunes));
  add("robot_prunes", static_cast<double>(s.robot_prunes));
  add("temporal_prunes", static_cast<double>(s.temporal_prunes));
  add("schedules", static_cast<double>(s.schedules));
  add("incumbents", static_cast<double>(s.incumbents));
  add("root_bound", s.root_bound);
  return run;
}

MethodRun run_callback(const model::Instance& instance, const MethodSpec& spec, const RunOptions& options) {
  CallbackRun r = spec.allocator(instance, options);
  MethodRun run;
  run.end = r.end;
  run.reason = std::move(r.reason);
  run.explanation = std::move(r.explanation);
  if (run.end == RunEnd::Allocated) {
    run.allocation = std::move(r.allocation);
    run.cost = model::kInfinity;  // what its winners' bids cost: the study's to compute (judge)
    for (const model::Award& a : run.allocation.awards) run.uses_indirect |= a.winner == model::WinnerKind::Indirect;
  }
  return run;
}

}  // namespace

MethodSpec exact_method() { return {"exact", MethodKind::Exact, std::nullopt, {}, {}}; }

std::optional<MethodSpec> parse_builtin_method(std::string_view text) {
  if (text == "exact") return exact_method();
  heuristic::Method m{};
  if (!heuristic::parse_method(std::string(text), m)) return std::nullopt;
  return MethodSpec{heuristic::to_string(m), MethodKind::Heuristic, m, {}, {}};
}

/// Why `name` cannot name a user's method ("" if it can).
std::string user_method_name_error(std::string_view name) {
  if (name.empty() || !std::all_of(name.begin(), name.end(), is_name_char)) {
    return fmt::format("expected a method name of letters, digits, '_', '.', '-', got \"{}\"", name);
  }
  if (parse_builtin_method(name)) return fmt::format("\"{}\" is a built-in method; give your allocator another name", name);
  return {};
}

ExternalParse parse_external_method(std::string_view text) {
  ExternalParse out;
  const std::size_t eq = text.find('=');
  if (eq == std::string_view::npos) {
    out.error = fmt::format("expected NAME=cmd:COMMAND, got \"{}\"", text);
    return out;
  }
  const std::string_view name = text.substr(0, eq);
  std::string_view rest = text.substr(eq + 1);
  out.error = user_method_name_error(name);
  if (!out.ok()) return out;
  constexpr std::string_view kCmd = "cmd:";
  if (!rest.starts_with(kCmd)) {
    out.error = fmt::format("expected cmd:COMMAND after \"{}=\", got \"{}\"", name, rest);
    return out;
  }
  rest.remove_prefix(kCmd.size());
  if (rest.find_first_not_of(" \t") == std::string_view::npos) {
    out.error = fmt::format("{}: the command is empty", name);
    return out;
  }
  out.spec = {std::string(name), MethodKind::External, std::nullopt, std::string(rest), {}};
  return out;
}

CallbackMethod callback_method(std::string_view name, Allocator allocator) {
  CallbackMethod out;
  out.error = user_method_name_error(name);
  if (out.ok() && !allocator) out.error = fmt::format("{}: no allocator function", name);
  if (out.ok()) out.spec = {std::string(name), MethodKind::Callback, std::nullopt, {}, std::move(allocator)};
  return out;
}

std::string to_string(MethodKind kind) {
  switch (kind) {
    case MethodKind::Heuristic: return "heuristic";
    case MethodKind::Exact: return "exact";
    case MethodKind::External: return "external";
    case MethodKind::Callback: return "callback";
  }
  return "?";
}

std::string to_string(RunEnd end) {
  switch (end) {
    case RunEnd::Allocated: return "allocated";
    case RunEnd::NoAllocation: return "no-allocation";
    case RunEnd::Malformed: return "malformed";
    case RunEnd::Crashed: return "crash";
    case RunEnd::TimedOut: return "timeout";
    case RunEnd::OutOfMemory: return "oom";
  }
  return "?";
}

MethodRun run_method(const model::IndexedInstance& ix, const MethodSpec& spec, const RunOptions& options) {
  const auto begin = std::chrono::steady_clock::now();
  MethodRun run;
  switch (spec.kind) {
    case MethodKind::Heuristic: run = run_heuristic(ix, *spec.heuristic, options); break;
    case MethodKind::Exact: run = run_exact(ix, options); break;
    case MethodKind::External:
      run = options.direct_only ? run_external(without_indirect_bids(*ix.source), spec, options)
                                : run_external(*ix.source, spec, options);
      break;
    case MethodKind::Callback:
      run = options.direct_only ? run_callback(without_indirect_bids(*ix.source), spec, options)
                                : run_callback(*ix.source, spec, options);
      break;
  }
  if (!run.allocated()) run.cost = model::kInfinity;
  // An external run times its process alone (not writing the instance).
  if (spec.kind != MethodKind::External) {
    run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  }
  return run;
}

}  // namespace coba::study
