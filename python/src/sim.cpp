// coba._coba.sim (docs/python.md "coba.sim"): thin bindings over sim/ — one
// run of the simulation (`coba sim --json`'s numbers) and the building blocks
// of a sweep (`coba sweep`): a figure's points, its runs, one run's result as
// its result file holds it. Configs cross as dicts (the JSON of docs/sim.md),
// so that everything here pickles for a distributed runner.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core.hpp"
#include "coba/sim/config.hpp"
#include "coba/sim/report.hpp"
#include "coba/sim/simulation.hpp"
#include "coba/sim/sweep.hpp"
#include "coba/sim/sweep_report.hpp"

namespace py = pybind11;

namespace coba::python {
namespace {

[[noreturn]] void raise_invalid_config(const std::string& source, const std::vector<model::Problem>& problems,
                                       const std::string& context = "") {
  const py::object type = py::module_::import("coba._errors").attr("InvalidConfig");
  raise_python("InvalidConfig", type(source, py::cast(problems), context));
}

/// A config given from Python: None (Table 1's defaults) or a dict of the
/// config format, read by `coba sim --config`'s reader. `source` names it in
/// messages as the CLI does.
sim::SimConfig config_from(const py::object& config, std::string& source) {
  if (config.is_none()) {
    source = "the default config";
    return sim::SimConfig{};
  }
  if (!py::isinstance<py::dict>(config)) {
    throw py::type_error("a config is a dict (docs/sim.md) or None (Table 1), not " +
                         std::string(py::str(py::type::of(config).attr("__name__"))));
  }
  source = "<dict>";
  const std::string text = json_dumps(config);
  sim::ConfigRead read;
  {
    py::gil_scoped_release release;
    read = sim::parse_config(text, source);
  }
  if (!read.error.empty()) raise_parse_error(read.error);
  if (!read.problems.empty()) raise_invalid_config(source, read.problems);
  return read.config;
}

py::object config_dict(const sim::SimConfig& config) { return json_loads(sim::write_config(config)); }

std::int64_t checked_steps(long long steps) {
  if (steps < 0 || steps > sim::kMaxSteps) {
    throw py::value_error("steps must be between 0 and " + std::to_string(sim::kMaxSteps) + ", found " + std::to_string(steps));
  }
  return steps;
}

sim::Approach checked_approach(const std::string& text) {
  sim::Approach approach = sim::Approach::Coba;
  if (!sim::parse_approach(text, approach)) throw py::value_error("approach: expected coba, traderbots or cobos, not \"" + text + "\"");
  return approach;
}

py::dict run(const py::object& config_arg, std::optional<std::uint64_t> seed, std::optional<long long> steps,
             std::optional<std::string> approach) {
  std::string source;
  sim::SimConfig config = config_from(config_arg, source);
  // The overrides of `coba sim --seed --steps --approach`, then its check.
  if (seed) config.seed = *seed;
  if (steps) config.steps = checked_steps(*steps);
  if (approach) config.approach = checked_approach(*approach);
  if (const auto problems = sim::validate(config); !problems.empty()) raise_invalid_config(source, problems);
  // Off the Python thread, so that Ctrl-C ends the run (after its step).
  const sim::RunResult result = run_interruptible([&](const std::atomic<bool>& stop) {
    return sim::run_simulation(config, {.seed = config.seed, .steps = config.steps, .trace = false, .stop = &stop});
  });
  // The very text `coba sim --json` prints, read by Python's json: the same
  // object by construction (tests/python/test_sim.py compares them).
  return py::module_::import("json").attr("loads")(sim::run_json(result, config.approach)).cast<py::dict>();
}

/// A sweep's base: the config with the steps that will run (`coba sweep`
/// validates the points with them: λ × steps bounds the sites).
struct SweepBase {
  sim::SimConfig config;
  std::string source;
  std::int64_t steps = 0;
  std::uint64_t seed = 0;
};

SweepBase sweep_base(const py::object& config, std::optional<long long> steps, std::optional<std::uint64_t> seed) {
  SweepBase base;
  base.config = config_from(config, base.source);
  base.steps = steps ? checked_steps(*steps) : base.config.steps;
  base.seed = seed.value_or(base.config.seed);
  base.config.steps = base.steps;
  return base;
}

/// A figure as Python names it: a number of the paper (5, ..., 9) or the
/// name "ablation"; "" for anything else.
std::string figure_name(const py::object& which) {
  if (py::isinstance<py::bool_>(which)) return "";
  if (py::isinstance<py::int_>(which)) {
    try {
      return std::to_string(which.cast<long long>());
    } catch (const py::cast_error&) {
      return "";  // beyond a long long: no figure
    }
  }
  if (py::isinstance<py::str>(which)) {
    const std::string name = which.cast<std::string>();
    return name == sim::kAblationFigure ? name : "";
  }
  return "";
}

/// How Python names a figure (figure_name's inverse): the paper's by number, the ablation by name.
py::object figure_key(const sim::Figure& f) {
  if (f.number != 0) return py::int_(f.number);
  return py::str(f.name);
}

/// make_figure, every point validated as `coba sweep` does.
sim::Figure figure_of(const py::object& which, const SweepBase& base) {
  const std::string name = figure_name(which);
  std::optional<sim::Figure> f;
  {
    py::gil_scoped_release release;
    f = sim::make_figure(name, base.config);
  }
  if (!f) {
    throw py::value_error("figure: expected 5, 6, 7, 8, 9 or '" + std::string(sim::kAblationFigure) + "', not " +
                          std::string(py::repr(which)));
  }
  for (const sim::SweepPoint& p : f->points) {
    if (const auto problems = sim::validate(p.config); !problems.empty()) {
      raise_invalid_config(base.source, problems, "figure " + name + ", point " + p.label + ": ");
    }
  }
  return std::move(*f);
}

py::list approach_names(const sim::Figure& f) {
  py::list out;
  for (const sim::Approach a : f.approaches) out.append(sim::to_string(a));
  return out;
}

py::dict figure(const py::object& number, const py::object& config) {
  const SweepBase base = sweep_base(config, std::nullopt, std::nullopt);
  const sim::Figure f = figure_of(number, base);
  py::list points;
  for (const sim::SweepPoint& p : f.points) {
    py::dict d;
    d["label"] = p.label;
    d["x"] = p.x;
    d["social_entropy"] = p.social_entropy;
    d["config"] = config_dict(p.config);
    points.append(d);
  }
  py::dict out;
  out["number"] = f.number;
  out["name"] = f.name;
  out["parameter"] = f.parameter;
  out["title"] = f.title;
  out["points"] = points;
  out["approaches"] = approach_names(f);
  return out;
}

int checked_runs(long long runs) {
  if (runs < 1 || runs > sim::kMaxSweepRuns) {
    throw py::value_error("runs must be between 1 and " + std::to_string(sim::kMaxSweepRuns) + ", found " + std::to_string(runs));
  }
  return static_cast<int>(runs);
}

py::list sweep_runs(const py::object& number, long long runs, const py::object& config) {
  const int count = checked_runs(runs);
  const sim::Figure f = figure_of(number, sweep_base(config, std::nullopt, std::nullopt));
  py::list out;
  for (const sim::SweepRun& r : sim::sweep_runs(f, count)) {
    py::dict d;
    d["point"] = r.point;
    d["run"] = r.run;
    d["approach"] = sim::to_string(r.approach);
    out.append(d);
  }
  return out;
}

py::dict sweep_run(const py::object& number, long long point, long long run_index, const std::string& approach_name,
                   std::optional<long long> steps, std::optional<std::uint64_t> seed, const py::object& config) {
  const SweepBase base = sweep_base(config, steps, seed);
  const sim::Figure f = figure_of(number, base);
  if (point < 0 || point >= static_cast<long long>(f.points.size())) {
    throw py::index_error("point " + std::to_string(point) + " is out of range: figure " + f.name + " has points 0.." +
                          std::to_string(f.points.size() - 1));
  }
  if (run_index < 0 || run_index >= sim::kMaxSweepRuns) {
    throw py::index_error("run " + std::to_string(run_index) + " is out of range: 0.." + std::to_string(sim::kMaxSweepRuns - 1));
  }
  const sim::Approach approach = checked_approach(approach_name);
  bool compared = false;
  for (const sim::Approach a : f.approaches) compared |= a == approach;
  if (!compared) {
    throw py::value_error("figure " + f.name + " does not run " + approach_name + " (its approaches: " +
                          std::string(py::str(py::str(", ").attr("join")(approach_names(f)))) + ")");
  }
  const sim::SweepRun r{static_cast<std::size_t>(point), static_cast<int>(run_index), approach};
  sim::SweepRunResult result;
  std::string fingerprint;
  {
    py::gil_scoped_release release;
    result = sim::run_sweep_point(f, r, base.steps, base.seed);
    fingerprint = sim::run_fingerprint(f, r, base.steps, base.seed);
  }
  // The members of the run's result file (`coba sweep`'s figN/runs/*.json).
  py::dict out;
  out["format"] = sim::kSweepRunFormat;
  out["fingerprint"] = fingerprint;
  for (const auto& [name, field] : sim::kSweepRunCounts) out[name] = result.*field;
  out[sim::kSweepRunMean] = result.mean_subnetworks;
  return out;
}

/// The figures of a sweep, validated as `coba sweep` validates them.
std::vector<sim::Figure> figures_of(const std::vector<py::object>& numbers, const SweepBase& base) {
  if (numbers.empty()) throw py::value_error("figures: give at least one figure");
  std::vector<sim::Figure> out;
  for (const py::object& n : numbers) {
    sim::Figure f = figure_of(n, base);
    for (const sim::Figure& other : out) {
      if (other.name == f.name) throw py::value_error("figures: figure " + f.name + " is given twice");
    }
    out.push_back(std::move(f));
  }
  return out;
}

/// Every run of a sweep of several figures, in the order `coba sweep` keeps
/// (and shards) them: figure, point, approach, run.
py::list sweep_plan(const std::vector<py::object>& numbers, long long runs, std::optional<long long> steps,
                    std::optional<std::uint64_t> seed, const py::object& config) {
  const SweepBase base = sweep_base(config, steps, seed);
  const std::vector<sim::Figure> figs = figures_of(numbers, base);
  const std::vector<sim::PlannedRun> plan = sim::plan_sweep(figs, checked_runs(runs), base.steps, base.seed);
  py::list out;
  for (const sim::PlannedRun& p : plan) {
    py::dict d;
    d["figure"] = figure_key(figs[p.figure]);
    d["point"] = p.run.point;
    d["run"] = p.run.run;
    d["approach"] = sim::to_string(p.run.approach);
    d["fingerprint"] = p.fingerprint;
    out.append(d);
  }
  return out;
}

std::int64_t result_integer(const py::dict& d, const char* name, std::size_t k) {
  if (!d.contains(name) || !py::isinstance<py::int_>(d[name])) {
    throw py::value_error("results[" + std::to_string(k) + "]: expected an integer " + name);
  }
  return d[name].cast<std::int64_t>();
}

/// The files of each figure (CSV, gnuplot script) from the results of every
/// run of sweep_plan(), in its order: what `coba sweep --out FOLDER` writes
/// as FOLDER/figN.csv and FOLDER/figN.gp.
py::dict sweep_figures(const std::vector<py::object>& numbers, long long runs, const std::vector<py::dict>& results,
                       std::optional<long long> steps, std::optional<std::uint64_t> seed, const py::object& config,
                       const std::string& folder) {
  const SweepBase base = sweep_base(config, steps, seed);
  const std::vector<sim::Figure> figs = figures_of(numbers, base);
  const std::vector<sim::PlannedRun> plan = sim::plan_sweep(figs, checked_runs(runs), base.steps, base.seed);
  if (results.size() != plan.size()) {
    throw py::value_error("results: expected " + std::to_string(plan.size()) + " (one per run of the plan), got " +
                          std::to_string(results.size()));
  }
  std::vector<sim::SweepRunResult> values;
  for (std::size_t k = 0; k < results.size(); ++k) {
    const py::dict& d = results[k];
    if (!d.contains("fingerprint") || py::str(d["fingerprint"]).cast<std::string>() != plan[k].fingerprint) {
      throw py::value_error("results[" + std::to_string(k) + "]: not the result of run " + std::to_string(k) +
                            " of this sweep (its fingerprint differs)");
    }
    sim::SweepRunResult r;
    for (const auto& [name, field] : sim::kSweepRunCounts) r.*field = result_integer(d, name, k);
    if (!d.contains(sim::kSweepRunMean)) throw py::value_error("results[" + std::to_string(k) + "]: expected " + sim::kSweepRunMean);
    r.mean_subnetworks = d[sim::kSweepRunMean].cast<double>();
    values.push_back(r);
  }
  py::dict out;
  for (std::size_t i = 0; i < figs.size(); ++i) {
    const std::string stem = (folder.empty() ? std::string() : folder + "/") + sim::figure_stem(figs[i]);
    const sim::FigureFiles files = sim::figure_files(figs[i], i, plan, values, stem + ".csv", stem + ".png");
    py::dict f;
    f["csv"] = files.csv;
    f["gnuplot"] = files.script;
    if (!files.markdown.empty()) f["markdown"] = files.markdown;  // the ablation's table
    out[figure_key(figs[i])] = f;
  }
  return out;
}

py::object load_config(const std::string& path) {
  sim::ConfigRead read;
  {
    py::gil_scoped_release release;
    read = sim::read_config_file(path);
  }
  if (!read.error.empty()) raise_parse_error(read.error);
  if (!read.problems.empty()) raise_invalid_config(read.error.source, read.problems);
  return config_dict(read.config);
}

}  // namespace

void register_sim(py::module_& m) {
  m.def("run", &run, py::arg("config") = py::none(), py::arg("seed") = py::none(), py::kw_only(), py::arg("steps") = py::none(),
        py::arg("approach") = py::none(),
        "One run: the object `coba sim --json` prints (docs/sim.md \"Output\"): type, approach, seed, steps, sites_issued, nct, nft, open, "
        "success_pct, mean_subnetworks, auctions, candidate_absent, indirect_awards, busy_bids, stats; seed, steps and approach override "
        "the config's run.");
  m.def("table1", [] { return config_dict(sim::SimConfig{}); }, "Table 1's config (the defaults) as a dict, every member.");
  m.def("load_config", &load_config, py::arg("path"), "A config file over Table 1's defaults, as a dict (every member).");
  m.def("figures", [] { return std::vector<int>(sim::kFigureNumbers.begin(), sim::kFigureNumbers.end()); },
        "The paper's figures a sweep knows (and the ablation, named \"ablation\", which every figure argument also takes).");
  m.def("figure", &figure, py::arg("number"), py::arg("config") = py::none(),
        "A figure of the paper's §5.1 over a base config: its parameter, points (each with its config) and approaches.");
  m.def("sweep_plan", &sweep_plan, py::arg("figures"), py::arg("runs"), py::kw_only(), py::arg("steps") = py::none(),
        py::arg("seed") = py::none(), py::arg("config") = py::none(),
        "Every run of a sweep of several figures, in coba sweep's order, with its fingerprint.");
  m.def("sweep_figures", &sweep_figures, py::arg("figures"), py::arg("runs"), py::arg("results"), py::kw_only(),
        py::arg("steps") = py::none(), py::arg("seed") = py::none(), py::arg("config") = py::none(), py::arg("folder") = "",
        "Each figure's CSV and gnuplot script from the results of sweep_plan()'s runs (coba sweep's files).");
  m.def("sweep_runs", &sweep_runs, py::arg("figure"), py::arg("runs"), py::arg("config") = py::none(),
        "Every run of a figure, point-major, then approach, then run index: {'point', 'run', 'approach'}.");
  m.def("sweep_run", &sweep_run, py::arg("figure"), py::arg("point"), py::arg("run"), py::arg("approach"),
        py::arg("steps") = py::none(), py::arg("seed") = py::none(), py::arg("config") = py::none(),
        "One run of a sweep (seed + run): the members of its `coba sweep` result file, fingerprint included.");
}

}  // namespace coba::python
