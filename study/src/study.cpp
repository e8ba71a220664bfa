#include "coba/study/study.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "coba/io/number.hpp"
#include "coba/model/indexed.hpp"
#include "coba/verify/check.hpp"
#include "parallel.hpp"

namespace coba::study {
namespace {

double tolerance(double reference) { return kTieTolerance * std::max(1.0, std::abs(reference)); }

/// What one instance contributes to the study.
struct InstanceWork {
  std::vector<StudyRow> rows;
  std::vector<Misbehaviour> misbehaviours;
  std::string unreadable;
  bool loaded = false;
  bool optimal = false, unallocatable = false, limit = false;
};

/// "Candidate-absent without indirect bids, allocated with them."
bool rescued_by_indirect(const model::IndexedInstance& ix, const MethodSpec& method, const MethodRun& run,
                         const RunOptions& options) {
  if (!run.allocated() || !run.uses_indirect) return false;
  RunOptions direct = options;
  direct.direct_only = true;
  const MethodRun again = run_method(ix, method, direct);
  return again.end == RunEnd::NoAllocation && again.reason == "candidate-absent";
}

InstanceWork work_on(const StudyInstance& si, const StudyOptions& options) {
  InstanceWork work;
  work.loaded = true;
  const model::IndexedInstance ix = model::index_instance(si.instance);
  const RunOptions ro = run_options(options, si);
  std::vector<MethodRun> runs;
  runs.reserve(options.methods.size());
  for (const MethodSpec& m : options.methods) runs.push_back(run_method(ix, m, ro));

  // The reference first: the exact solver's own allocation is checked like any other.
  MethodRun& exact = runs.back();
  std::string exact_detail;
  const Outcome exact_outcome = judge(si.instance, exact, nullptr, exact_detail);
  const bool reference_ok = exact_outcome == Outcome::Valid || exact_outcome == Outcome::NoAllocation;
  const MethodRun* reference = reference_ok ? &exact : nullptr;
  std::optional<double> optimum, lower_bound;
  if (reference_ok && exact.proven && exact.allocated()) optimum = exact.cost;
  if (reference_ok && !exact.proven && std::isfinite(exact.lower_bound)) lower_bound = exact.lower_bound;
  work.optimal = optimum.has_value();
  work.unallocatable = exact.proven && !exact.allocated();
  work.limit = !exact.proven;

  for (std::size_t k = 0; k < options.methods.size(); ++k) {
    const MethodSpec& m = options.methods[k];
    StudyRow row;
    row.instance = si.key;
    row.seed = si.seed;
    row.method = m.name;
    row.run = std::move(runs[k]);
    if (k + 1 == options.methods.size()) {  // the exact solver, judged above
      row.outcome = exact_outcome;
      row.detail = exact_detail;
    } else {
      row.outcome = judge(si.instance, row.run, reference, row.detail);
    }
    row.optimum = optimum;
    row.lower_bound = lower_bound;
    if (row.outcome == Outcome::Valid) {
      const double cost = row.run.cost;
      if (optimum) {
        const double opt = *optimum;
        row.gap = opt > 0.0 ? cost / opt - 1.0 : (cost <= tolerance(0.0) ? 0.0 : cost);
        row.tie = std::abs(cost - opt) <= tolerance(opt);
      } else if (lower_bound && *lower_bound > 0.0) {
        row.gap_at_most = std::max(0.0, cost / *lower_bound - 1.0);
      }
      row.rescued = rescued_by_indirect(ix, m, row.run, ro);
    }
    if (is_misbehaviour(row.outcome)) work.misbehaviours.push_back({si, m, row.outcome, row.detail});
    work.rows.push_back(std::move(row));
  }
  return work;
}

InstanceWork work_on_source(const InstanceSource& source, std::size_t k, const StudyOptions& options) {
  InstanceLoad load = source(k);
  if (!load.instance) {
    InstanceWork work;
    work.unreadable = std::move(load.error);
    return work;
  }
  return work_on(*load.instance, options);
}

}  // namespace

std::string to_string(Outcome outcome) {
  switch (outcome) {
    case Outcome::Valid: return "valid";
    case Outcome::NoAllocation: return "no-allocation";
    case Outcome::Invalid: return "invalid";
    case Outcome::Below: return "below";
    case Outcome::Malformed: return "malformed";
    case Outcome::Crashed: return "crash";
    case Outcome::TimedOut: return "timeout";
    case Outcome::OutOfMemory: return "oom";
  }
  return "?";
}

bool is_misbehaviour(Outcome outcome) {
  return outcome == Outcome::Invalid || outcome == Outcome::Below || outcome == Outcome::Malformed ||
         outcome == Outcome::Crashed;
}

RunOptions run_options(const StudyOptions& options, const StudyInstance& instance) {
  RunOptions ro;
  ro.time_limit = options.time_limit;
  ro.external = options.external;
  ro.seed = instance.seed;
  ro.instance_key = instance.key;
  ro.stop = options.stop;
  return ro;
}

bool below_reference(double cost, const MethodRun& exact) {
  if (exact.proven) return !exact.allocated() || cost < exact.cost - tolerance(exact.cost);
  return std::isfinite(exact.lower_bound) && cost < exact.lower_bound - tolerance(exact.lower_bound);
}

Outcome judge(const model::Instance& instance, MethodRun& run, const MethodRun* reference, std::string& detail) {
  switch (run.end) {
    case RunEnd::NoAllocation:
      detail = run.explanation;
      return Outcome::NoAllocation;
    case RunEnd::Malformed: detail = "malformed output: " + run.explanation; return Outcome::Malformed;
    case RunEnd::Crashed: detail = run.explanation; return Outcome::Crashed;
    case RunEnd::TimedOut: detail = run.explanation; return Outcome::TimedOut;
    case RunEnd::OutOfMemory: detail = run.explanation; return Outcome::OutOfMemory;
    case RunEnd::Allocated: break;
  }
  const verify::Report report = verify::check_allocation(instance, run.allocation);
  // An external allocation's cost is what its winners' bids cost (its own
  // total_cost, if any, is one of the checked claims).
  if (!std::isfinite(run.cost) && report.computed_total_cost) run.cost = *report.computed_total_cost;
  if (!report.valid()) {
    detail = "fails verification: " + report.violations.front().describe();
    return Outcome::Invalid;
  }
  if (!std::isfinite(run.cost)) {
    detail = "valid but its cost cannot be computed";
    return Outcome::Invalid;
  }
  if (reference != nullptr && below_reference(run.cost, *reference)) {
    if (reference->proven && !reference->allocated()) {
      detail = fmt::format("allocated (cost {}) an instance the exact solver proved unallocatable", io::human_number(run.cost));
    } else if (reference->proven) {
      detail = fmt::format("cost {} is below the proven optimum {}", io::human_number(run.cost), io::human_number(reference->cost));
    } else {
      detail = fmt::format("cost {} is below the proven lower bound {}", io::human_number(run.cost),
                           io::human_number(reference->lower_bound));
    }
    return Outcome::Below;
  }
  return Outcome::Valid;
}

StudyResult run_study(std::size_t count, const InstanceSource& source, const StudyOptions& options) {
  std::vector<InstanceWork> done(count);
  std::size_t finished = 0;
  detail::parallel_for(
      count, options.jobs,
      [&](std::size_t k) {
        if (options.stop == nullptr || !options.stop->load()) done[k] = work_on_source(source, k, options);
      },
      [&](std::size_t) {
        ++finished;
        if (options.progress) options.progress(finished, count);
      });

  StudyResult result;
  result.stopped = options.stop != nullptr && options.stop->load();
  for (InstanceWork& w : done) {
    if (!w.loaded) {
      if (!w.unreadable.empty()) result.unreadable.push_back(std::move(w.unreadable));  // empty: not started (stopped)
      continue;
    }
    ++result.instances;
    result.exact_optimal += w.optimal;
    result.exact_unallocatable += w.unallocatable;
    result.exact_limit += w.limit;
    for (StudyRow& r : w.rows) result.rows.push_back(std::move(r));
    for (Misbehaviour& m : w.misbehaviours) result.misbehaviours.push_back(std::move(m));
  }
  return result;
}

}  // namespace coba::study
