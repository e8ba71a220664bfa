// The extension module coba._coba (docs/python.md): thin bindings over
// model/, verify/ and study/. Every call that can take long releases the GIL;
// errors on user input raise coba.ParseError / coba.InvalidInstance (defined
// in coba/_errors.py) with the messages the CLI prints.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <cstdint>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "bindings.hpp"
#include "coba/io/input.hpp"
#include "coba/model/generate.hpp"
#include "coba/model/indexed.hpp"
#include "coba/model/json_io.hpp"
#include "coba/model/load.hpp"
#include "coba/model/validate.hpp"
#include "coba/study/method.hpp"
#include "coba/verify/check.hpp"
#include "coba/verify/json.hpp"

namespace py = pybind11;
using namespace coba;

namespace coba::python {

[[noreturn]] void raise_python(const char* name, const py::object& value) {
  const py::object type = py::module_::import("coba._errors").attr(name);
  PyErr_SetObject(type.ptr(), value.ptr());
  throw py::error_already_set();
}

[[noreturn]] void raise_parse_error(const io::InputError& error) {
  const py::object type = py::module_::import("coba._errors").attr("ParseError");
  raise_python("ParseError", type(error.describe(), error.source, error.line, error.path, error.message));
}

py::object json_loads(const std::string& text) { return py::module_::import("json").attr("loads")(text); }
std::string json_dumps(const py::object& value) { return py::str(py::module_::import("json").attr("dumps")(value)); }

}  // namespace coba::python

namespace {

using python::json_dumps;
using python::json_loads;
using python::raise_parse_error;
using python::raise_python;

/// An instance as Python sees it: immutable, with the problems found when it
/// was read (the reader's and validate()'s), so validate() needs no re-read.
/// Invariant: problems empty ⇒ bids and reserves are complete.
struct PyInstance {
  model::Instance instance;
  std::vector<model::Problem> problems;
  bool bids_from_model = false;
  bool reserves_from_model = false;
};

/// How one run of a method ended, for solve() and allocate().
struct PyResult {
  std::string method;
  std::string status;
  std::optional<model::Allocation> allocation;
  std::optional<double> cost;
  double lower_bound = 0.0;
  bool proven = false;
  std::string reason;
  double seconds = 0.0;
};

[[noreturn]] void raise_invalid(const PyInstance& instance) {
  const py::object type = py::module_::import("coba._errors").attr("InvalidInstance");
  raise_python("InvalidInstance", type(py::cast(instance.problems)));
}

PyInstance instance_from_load(model::LoadResult loaded) {
  if (!loaded.error.empty()) raise_parse_error(loaded.error);
  return PyInstance{std::move(loaded.instance), std::move(loaded.problems), loaded.bids_from_model, loaded.reserves_from_model};
}

PyInstance instance_from_text(const std::string& text, const std::string& source) {
  model::LoadResult loaded;
  {
    py::gil_scoped_release release;
    loaded = model::load_instance_text(text, source);
  }
  return instance_from_load(std::move(loaded));
}

PyInstance instance_from_path(const std::string& path) {
  model::LoadResult loaded;
  {
    py::gil_scoped_release release;
    loaded = model::load_instance(path);
  }
  return instance_from_load(std::move(loaded));
}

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

const PyInstance& usable(const PyInstance& instance) {
  if (!instance.problems.empty()) raise_invalid(instance);
  return instance;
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
    if (spec.kind == study::MethodKind::Exact) {
      result.status = r.proven ? "infeasible" : "limit";
    } else {
      result.status = "no-allocation";
    }
  }
  return result;
}

/// generate()'s keyword options: each a member of GenerateOptions by its name.
struct IntField {
  const char* name;
  int model::GenerateOptions::*member;
};
struct DoubleField {
  const char* name;
  double model::GenerateOptions::*member;
};
constexpr IntField kIntFields[] = {
    {"robots", &model::GenerateOptions::robots},           {"types", &model::GenerateOptions::types},
    {"subnetworks", &model::GenerateOptions::subnetworks}, {"depth", &model::GenerateOptions::depth},
    {"min_branching", &model::GenerateOptions::min_branching}, {"max_branching", &model::GenerateOptions::max_branching},
    {"max_nodes", &model::GenerateOptions::max_nodes},
};
constexpr DoubleField kDoubleFields[] = {
    {"or_share", &model::GenerateOptions::or_share},
    {"constraint_density", &model::GenerateOptions::constraint_density},
    {"tightness", &model::GenerateOptions::tightness},
    {"point_constraint_share", &model::GenerateOptions::point_constraint_share},
    {"window_share", &model::GenerateOptions::window_share},
    {"window_slack", &model::GenerateOptions::window_slack},
    {"acquaintance_density", &model::GenerateOptions::acquaintance_density},
    {"bid_density", &model::GenerateOptions::bid_density},
    {"absent_share", &model::GenerateOptions::absent_share},
    {"indirect_share", &model::GenerateOptions::indirect_share},
    {"inner_bid_share", &model::GenerateOptions::inner_bid_share},
    {"reserve_share", &model::GenerateOptions::reserve_share},
    {"reserve_markup", &model::GenerateOptions::reserve_markup},
    {"cost_noise", &model::GenerateOptions::cost_noise},
    {"arena", &model::GenerateOptions::arena},
    {"horizon", &model::GenerateOptions::horizon},
};

/// Sets the option `name` from `value`; false if there is no such option.
bool set_option(model::GenerateOptions& options, const std::string& name, const py::handle& value) {
  for (const IntField& f : kIntFields) {
    if (name != f.name) continue;
    if (!py::isinstance<py::int_>(value) || py::isinstance<py::bool_>(value)) {
      throw py::value_error("generate(): option " + name + " must be an integer");
    }
    const long long v = value.cast<long long>();
    if (v < -1000000000LL || v > 1000000000LL) throw py::value_error("generate(): option " + name + " is out of range");
    options.*f.member = static_cast<int>(v);
    return true;
  }
  for (const DoubleField& f : kDoubleFields) {
    if (name != f.name) continue;
    if (!(py::isinstance<py::int_>(value) || py::isinstance<py::float_>(value)) || py::isinstance<py::bool_>(value)) {
      throw py::value_error("generate(): option " + name + " must be a number");
    }
    const double v = value.cast<double>();
    if (!std::isfinite(v)) throw py::value_error("generate(): option " + name + " must be finite");
    options.*f.member = v;
    return true;
  }
  return false;
}

PyInstance generate(std::uint64_t seed, const py::kwargs& kwargs) {
  model::GenerateOptions options;
  options.seed = seed;
  for (const auto& [key, value] : kwargs) {
    const std::string name = py::str(key);
    if (!set_option(options, name, value)) throw py::value_error("generate(): unknown option " + name);
  }
  const std::string problem = model::check_options(options);
  if (!problem.empty()) throw py::value_error("generate(): " + problem);
  PyInstance result;
  {
    py::gil_scoped_release release;
    result.instance = model::generate_instance(options);
  }
  return result;
}

std::vector<std::string> generate_option_names() {
  std::vector<std::string> names;
  for (const IntField& f : kIntFields) names.emplace_back(f.name);
  for (const DoubleField& f : kDoubleFields) names.emplace_back(f.name);
  return names;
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

  py::class_<PyResult>(m, "Result", "How a run of solve() or allocate() ended.")
      .def_readonly("method", &PyResult::method)
      .def_readonly("status", &PyResult::status)
      .def_readonly("allocation", &PyResult::allocation)
      .def_readonly("cost", &PyResult::cost)
      .def_readonly("lower_bound", &PyResult::lower_bound)
      .def_readonly("proven", &PyResult::proven)
      .def_readonly("reason", &PyResult::reason)
      .def_readonly("seconds", &PyResult::seconds)
      .def("__repr__", [](const PyResult& self) {
        return "<coba.Result " + self.method + " " + self.status +
               (self.cost ? " cost " + py::repr(py::float_(*self.cost)).cast<std::string>() : std::string()) + ">";
      });

  m.def("verify", &check, py::arg("instance"), py::arg("allocation"), py::arg("epsilon") = verify::CheckOptions{}.epsilon,
        "Checks the allocation against the instance, every rule.");
  m.def("solve", [](const PyInstance& instance, std::optional<double> time_limit) {
          return run(instance, study::exact_method(), time_limit);
        }, py::arg("instance"), py::arg("time_limit") = py::none(),
        "The exact branch-and-bound: status optimal | feasible | infeasible | limit.");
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
