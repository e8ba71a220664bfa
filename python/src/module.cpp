// The extension module coba._coba (docs/python.md): thin bindings over
// model/, verify/ and study/. Every call that can take long releases the GIL;
// errors on user input raise coba.ParseError / coba.InvalidInstance (defined
// in coba/_errors.py) with the messages the CLI prints.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <chrono>
#include <cmath>
#include <stdexcept>
#include <cstdint>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "core.hpp"
#include "coba/io/input.hpp"
#include "coba/model/generate.hpp"
#include "coba/model/indexed.hpp"
#include "coba/model/json_io.hpp"
#include "coba/model/load.hpp"
#include "coba/model/validate.hpp"
#include "coba/model/tree_network.hpp"
#include "coba/proofs/clearing_checker.hpp"
#include "coba/solver/branch_and_bound.hpp"
#include "coba/solver/certificate.hpp"
#include "coba/solver/milp.hpp"
#include "coba/study/method.hpp"
#include "coba/verify/check.hpp"
#include "coba/verify/json.hpp"

using namespace coba;
using namespace coba::python;


namespace {

/// How one run of a method ended, for solve() and allocate().
struct PyResult {
  std::string method;
  std::string status;
  std::optional<model::Allocation> allocation;
  std::optional<double> cost;
  double lower_bound = 0.0;
  bool proven = false;
  std::string reason;
  std::string explanation;
  std::optional<std::string> certificate;  ///< the clearing certificate, when asked for and something was proven
  double seconds = 0.0;
};

/// What check() found (the report of `coba check`).
struct PyTreeCheck {
  std::string status;  ///< consistent | inconsistent | unknown
  std::vector<std::pair<std::string, std::string>> choice;
  std::vector<model::Refutation> refutations;
  std::string reason;
  model::TreeCheckStats stats;
  std::optional<std::string> proof;  ///< the qcn-proof refutations, when asked for and inconsistent
};

model::Allocation allocation_from_read(model::AllocationRead read) {
  if (!read.ok()) raise_parse_error(read.error);
  return std::move(read.allocation);
}

std::string instance_json(const PyInstance& self) {
  std::ostringstream out;
  model::write_instance(out, self.instance);
  return out.str();
}

std::string allocation_json(const model::Allocation& allocation) {
  std::ostringstream out;
  model::write_allocation(out, allocation);
  return out.str();
}


double checked_epsilon(double epsilon) {
  if (!std::isfinite(epsilon) || epsilon < 0.0) throw py::value_error("epsilon must be a finite number >= 0");
  return epsilon;
}

PyResult run(const PyInstance& instance, const study::MethodSpec& spec, std::optional<double> time_limit) {
  usable(instance);
  study::RunOptions options;
  if (time_limit) {
    if (!std::isfinite(*time_limit) || *time_limit <= 0.0) throw py::value_error("time_limit must be a finite number > 0 (or None)");
    options.time_limit = *time_limit;
  }
  study::MethodRun r;
  {
    py::gil_scoped_release release;
    const model::IndexedInstance ix = model::index_instance(instance.instance);
    r = study::run_method(ix, spec, options);
  }
  PyResult result;
  result.method = spec.name;
  result.proven = r.proven;
  result.lower_bound = r.lower_bound;
  result.seconds = r.seconds;
  if (r.allocated()) {
    result.allocation = std::move(r.allocation);
    result.cost = r.cost;
    result.reason = "";
    if (spec.kind == study::MethodKind::Exact) {
      result.status = r.proven ? "optimal" : "feasible";
    } else {
      result.status = "allocated";
    }
  } else {
    result.reason = r.reason;
    result.explanation = r.explanation;
    if (spec.kind == study::MethodKind::Exact) {
      result.status = r.proven ? "infeasible" : "limit";
    } else {
      result.status = "no-allocation";
    }
  }
  return result;
}

PyInstance generate(std::uint64_t seed, const py::kwargs& kwargs) {
  const model::GenerateOptions options = generate_options_from(seed, kwargs, "generate()");
  PyInstance result;
  {
    const py::gil_scoped_release release;
    result.instance = model::generate_instance(options);
  }
  return result;
}

double checked_time_limit(std::optional<double> time_limit) {
  if (!time_limit) return 0.0;
  if (!std::isfinite(*time_limit) || *time_limit <= 0.0) throw py::value_error("time_limit must be a finite number > 0 (or None)");
  return *time_limit;
}

PyResult solve(const PyInstance& instance, const std::string& backend, std::optional<double> time_limit,
               std::optional<std::uint64_t> node_limit, bool certificate) {
  usable(instance);
  if (backend != "bb" && backend != "cbc") throw py::value_error("solve(): backend must be \"bb\" or \"cbc\", got \"" + backend + "\"");
  if (certificate && backend == "cbc") {
    throw py::value_error("solve(): a proof needs backend=\"bb\" (the certificate is the branch-and-bound tree)");
  }
  solver::ClearingOptions co;
  co.time_limit_s = checked_time_limit(time_limit);
  co.node_limit = node_limit.value_or(0);
  struct Solved {
    solver::ClearingResult clearing;
    std::optional<std::string> certificate;
    std::string error;
    double seconds = 0.0;
  };
  const Solved solved = run_interruptible([&](const std::atomic<bool>& stop) {
    Solved out;
    const auto begin = std::chrono::steady_clock::now();
    const model::IndexedInstance ix = model::index_instance(instance.instance);
    solver::ClearingOptions limits = co;
    limits.stop = &stop;
    if (backend == "cbc") {
      solver::MilpOptions mo;
      mo.limits = limits;
      solver::MilpResult m = solver::solve_milp(ix, mo);
      out.error = std::move(m.error);
      out.clearing = std::move(m.clearing);
    } else {
      solver::CertificateWriter writer(ix);
      out.clearing = solver::solve_branch_and_bound(ix, limits, nullptr, certificate ? &writer : nullptr);
      if (certificate && out.clearing.status != solver::ClearingStatus::Limit) {
        std::ostringstream text;
        writer.write(text, out.clearing, co.tolerance);
        out.certificate = text.str();
      }
    }
    out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
    return out;
  });
  if (!solved.error.empty()) throw std::runtime_error("solve(): CBC failed: " + solved.error);
  const solver::ClearingResult& r = solved.clearing;
  PyResult result;
  result.method = backend == "cbc" ? "exact-cbc" : "exact";
  result.proven = r.status != solver::ClearingStatus::Limit;
  result.lower_bound = r.lower_bound;
  result.seconds = solved.seconds;
  result.explanation = r.explanation;
  result.certificate = solved.certificate;
  if (r.has_allocation) {
    result.allocation = r.allocation;
    result.cost = r.cost;
    result.status = result.proven ? "optimal" : "feasible";
  } else {
    result.status = result.proven ? "infeasible" : "limit";
    result.reason = result.proven ? solver::to_string(r.reason) : "limit";
  }
  return result;
}

PyTreeCheck check_instance(const PyInstance& instance, std::uint64_t choice_limit, bool proof) {
  usable(instance);
  if (choice_limit == 0) throw py::value_error("check(): choice_limit must be >= 1");
  PyTreeCheck out;
  model::TreeCheck tree;
  std::ostringstream text;
  {
    const py::gil_scoped_release release;
    const model::IndexedInstance ix = model::index_instance(instance.instance);
    model::TreeCheckOptions options;
    options.choice_limit = choice_limit;
    tree = model::check_tree(ix, options, proof ? &text : nullptr);
  }
  out.status = temporal::to_string(tree.status);
  out.choice = std::move(tree.choice);
  out.refutations = std::move(tree.refutations);
  out.reason = std::move(tree.reason);
  out.stats = tree.stats;
  if (proof && tree.status == temporal::SolveStatus::Inconsistent) out.proof = text.str();
  return out;
}

proofs::ClearingCheckReport check_certificate(const PyInstance& instance, const std::string& text, const std::string& source,
                                              double epsilon) {
  usable(instance);
  const double e = checked_epsilon(epsilon);
  const py::gil_scoped_release release;
  std::istringstream in(text);
  return proofs::check_clearing_certificate(in, source, instance.instance, e);
}

verify::Report check(const PyInstance& instance, const model::Allocation& allocation, double epsilon) {
  usable(instance);
  const verify::CheckOptions options{checked_epsilon(epsilon)};
  py::gil_scoped_release release;
  return verify::check_allocation(instance.instance, allocation, options);
}

}  // namespace

PYBIND11_MODULE(_coba, m) {
  m.doc() = "coba's C++ core: instances, allocations, the checker, the solver and the heuristics";

  py::class_<model::Problem>(m, "Problem", "Why a well-formed instance means nothing: a JSON pointer and a message.")
      .def_readonly("pointer", &model::Problem::path)
      .def_readonly("message", &model::Problem::message)
      .def("describe", &model::Problem::describe)
      .def("__str__", &model::Problem::describe)
      .def("__repr__", [](const model::Problem& p) { return "<coba.Problem " + p.describe() + ">"; });

  py::class_<PyInstance>(m, "Instance", "A task-allocation instance (docs/instance-format.md).")
      .def_static("load", &instance_from_path, py::arg("path"), "Reads an instance file ('-': standard input).")
      .def_static("from_json", [](const std::string& text, const std::string& source) { return instance_from_text(text, source); },
                  py::arg("text"), py::arg("source") = "<string>")
      .def_static("from_dict", [](const py::object& d) { return instance_from_text(json_dumps(d), "<dict>"); }, py::arg("d"))
      .def("to_json", &instance_json)
      .def("to_dict", [](const PyInstance& self) { return json_loads(instance_json(self)); })
      .def("validate", [](const PyInstance& self) { return self.problems; },
           "Every problem that makes the instance meaningless (empty: it is usable).")
      .def_property_readonly("name", [](const PyInstance& self) { return self.instance.name; })
      .def_readonly("bids_from_model", &PyInstance::bids_from_model)
      .def_readonly("reserves_from_model", &PyInstance::reserves_from_model)
      .def("__repr__", [](const PyInstance& self) { return "<coba.Instance " + self.instance.name + ">"; });

  py::class_<model::Allocation>(m, "Allocation", "An allocation of an instance (docs/allocation-format.md).")
      .def_static("load", [](const std::string& path) {
            model::AllocationRead read;
            {
              py::gil_scoped_release release;
              read = model::read_allocation_file(path);
            }
            return allocation_from_read(std::move(read));
          }, py::arg("path"))
      .def_static("from_json", [](const std::string& text, const std::string& source) {
            return allocation_from_read(model::parse_allocation(text, source));
          }, py::arg("text"), py::arg("source") = "<string>")
      .def_static("from_dict", [](const py::object& d) {
            return allocation_from_read(model::parse_allocation(json_dumps(d), "<dict>"));
          }, py::arg("d"))
      .def("to_json", &allocation_json)
      .def("to_dict", [](const model::Allocation& self) { return json_loads(allocation_json(self)); })
      .def_readonly("total_cost", &model::Allocation::total_cost)
      .def_readonly("method", &model::Allocation::method)
      .def("__len__", [](const model::Allocation& self) { return self.awards.size(); })
      .def("__repr__", [](const model::Allocation& self) {
        return "<coba.Allocation " + std::to_string(self.awards.size()) + " awards>";
      });

  py::class_<verify::Violation>(m, "Violation", "One broken rule (docs/allocation-format.md).")
      .def_readonly("rule", &verify::Violation::rule)
      .def_readonly("nodes", &verify::Violation::nodes)
      .def_readonly("robots", &verify::Violation::robots)
      .def_readonly("awards", &verify::Violation::awards)
      .def_readonly("points", &verify::Violation::points)
      .def_readonly("message", &verify::Violation::message)
      .def_readonly("hint", &verify::Violation::hint)
      .def("describe", &verify::Violation::describe)
      .def("__str__", &verify::Violation::describe)
      .def("__repr__", [](const verify::Violation& v) { return "<coba.Violation " + v.describe() + ">"; });

  py::class_<verify::Report>(m, "Report", "What verify() found.")
      .def_property_readonly("valid", &verify::Report::valid)
      .def_readonly("violations", &verify::Report::violations)
      .def_readonly("computed_total_cost", &verify::Report::computed_total_cost)
      .def_readonly("epsilon", &verify::Report::epsilon)
      .def("to_dict", [](const verify::Report& self) { return json_loads(verify::report_json(self).dump()); })
      .def("__bool__", &verify::Report::valid)
      .def("__repr__", [](const verify::Report& self) {
        return std::string("<coba.Report ") + (self.valid() ? "valid" : std::to_string(self.violations.size()) + " violations") + ">";
      });

  py::class_<model::Refutation>(m, "Refutation", "A refuted choice of OR branches with a minimal core of constraints.")
      .def_readonly("choices", &model::Refutation::choices)
      .def_readonly("core", &model::Refutation::core)
      .def_readonly("explanation", &model::Refutation::explanation)
      .def("__repr__", [](const model::Refutation& r) { return "<coba.Refutation " + r.explanation + ">"; });

  py::class_<PyTreeCheck>(m, "TreeCheck", "What check() found: the task tree's temporal consistency.")
      .def_readonly("status", &PyTreeCheck::status)
      .def_property_readonly("choice", [](const PyTreeCheck& c) {
        py::dict d;
        for (const auto& [o, child] : c.choice) d[py::str(o)] = child;
        return d;
      })
      .def_readonly("refutations", &PyTreeCheck::refutations)
      .def_readonly("reason", &PyTreeCheck::reason)
      .def_readonly("proof", &PyTreeCheck::proof)
      .def_property_readonly("stats", [](const PyTreeCheck& c) {
        py::dict d;
        d["choices"] = c.stats.choices;
        d["refuted"] = c.stats.refuted;
        d["solves"] = c.stats.solves;
        d["seconds"] = c.stats.seconds;
        return d;
      })
      .def("__bool__", [](const PyTreeCheck& c) { return c.status == "consistent"; })
      .def("__repr__", [](const PyTreeCheck& c) { return "<coba.TreeCheck " + c.status + ">"; });

  py::class_<proofs::ClearingCheckReport>(m, "CertificateReport", "What the independent checker found in a certificate.")
      .def_readonly("readable", &proofs::ClearingCheckReport::readable)
      .def_readonly("error", &proofs::ClearingCheckReport::error)
      .def_readonly("valid", &proofs::ClearingCheckReport::valid)
      .def_readonly("claim", &proofs::ClearingCheckReport::claim)
      .def_readonly("cost", &proofs::ClearingCheckReport::cost)
      .def_readonly("failure", &proofs::ClearingCheckReport::failure)
      .def_readonly("failure_line", &proofs::ClearingCheckReport::failure_line)
      .def_readonly("nodes", &proofs::ClearingCheckReport::nodes)
      .def("__bool__", [](const proofs::ClearingCheckReport& r) { return r.valid; })
      .def("__repr__", [](const proofs::ClearingCheckReport& r) {
        return std::string("<coba.CertificateReport ") + (r.valid ? "valid " + r.claim : "invalid: " + r.failure + r.error) + ">";
      });

  py::class_<PyResult>(m, "Result", "How a run of solve() or allocate() ended.")
      .def_readonly("method", &PyResult::method)
      .def_readonly("status", &PyResult::status)
      .def_readonly("allocation", &PyResult::allocation)
      .def_readonly("cost", &PyResult::cost)
      .def_readonly("lower_bound", &PyResult::lower_bound)
      .def_readonly("proven", &PyResult::proven)
      .def_readonly("reason", &PyResult::reason)
      .def_readonly("explanation", &PyResult::explanation)
      .def_readonly("certificate", &PyResult::certificate)
      .def_readonly("seconds", &PyResult::seconds)
      .def("__repr__", [](const PyResult& self) {
        return "<coba.Result " + self.method + " " + self.status +
               (self.cost ? " cost " + py::repr(py::float_(*self.cost)).cast<std::string>() : std::string()) + ">";
      });

  m.def("verify", &check, py::arg("instance"), py::arg("allocation"), py::arg("epsilon") = verify::CheckOptions{}.epsilon,
        "Checks the allocation against the instance, every rule.");
  m.def("solve", &solve, py::arg("instance"), py::arg("backend") = "bb", py::arg("time_limit") = py::none(),
        py::arg("node_limit") = py::none(), py::arg("certificate") = false,
        "The exact solver: status optimal | feasible | infeasible | limit; certificate=True keeps the proof (bb only).");
  m.def("check", &check_instance, py::arg("instance"), py::arg("choice_limit") = model::TreeCheckOptions{}.choice_limit,
        py::arg("proof") = false, "The task tree's temporal check (`coba check`): consistent | inconsistent | unknown.");
  m.def("check_certificate", &check_certificate, py::arg("instance"), py::arg("text"), py::arg("source") = "<certificate>",
        py::arg("epsilon") = verify::CheckOptions{}.epsilon,
        "The independent checker of proofs/ on a clearing certificate (`coba proof check`).");
  register_study(m);
  m.def("allocate", [](const PyInstance& instance, const std::string& method) {
          const std::optional<study::MethodSpec> spec = study::parse_builtin_method(method);
          if (!spec || spec->kind != study::MethodKind::Heuristic) {
            throw py::value_error("allocate(): unknown method " + method + " (coba, greedy, traderbots or cobos)");
          }
          return run(instance, *spec, std::nullopt);
        }, py::arg("instance"), py::arg("method") = "coba",
        "A heuristic allocator: status allocated | no-allocation (reason says why).");
  m.def("generate", &generate, py::arg("seed"), "A random valid instance (docs/gap-study.md's generator options).");
  m.def("generate_options", &generate_option_names, "The names generate() accepts as keyword options.");

  py::module_ temporal = m.def_submodule("temporal", "Qualitative temporal networks: path consistency, search, proofs");
  python::register_temporal(temporal);
  py::module_ sim = m.def_submodule("sim", "The disaster-response simulation and the runs of the paper's sweeps");
  python::register_sim(sim);
}
