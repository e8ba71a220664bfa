// coba.gap_study (docs/python.md "Gap studies"): the engine of `coba gap`
// (study/) called from Python, its methods the built-in ones, a user's
// command, or a Python callable. The study runs off the Python thread
// (run_interruptible) so that Ctrl-C ends it; a callable is called with the
// GIL taken, so `jobs` > 1 runs the C++ methods in parallel and the
// callables one at a time.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "core.hpp"
#include "coba/io/number.hpp"
#include "coba/model/json_io.hpp"
#include "coba/study/report.hpp"
#include "coba/study/shard.hpp"
#include "coba/study/shrink.hpp"
#include "coba/study/study.hpp"

namespace coba::python {
namespace {

/// A study's result as Python holds it. Invariants: summaries ==
/// study::summarise(result.rows, methods); shrunk empty or one per
/// misbehaviour.
struct PyGapStudy {
  std::vector<study::MethodSpec> methods;
  study::StudySpec spec;
  study::StudyResult result;
  std::vector<study::MethodSummary> summaries;
  std::vector<study::Shrunk> shrunk;
};

/// One misbehaviour as Python sees it (study::Misbehaviour with its shrunk instance).
struct PyMisbehaviour {
  std::string key;
  std::uint64_t seed = 0;
  std::string method;
  std::string outcome;
  std::string what;
  PyInstance instance;
  std::optional<PyInstance> shrunk;
};

std::string describe_exception(const py::error_already_set& error) {
  const py::object type = error.type();
  const std::string name = type ? py::str(type.attr("__name__")).cast<std::string>() : "exception";
  const std::string text = error.value() ? py::str(error.value()).cast<std::string>() : "";
  return text.empty() ? "raised " + name : "raised " + name + ": " + text;
}

/// A Python callable as a study::Allocator. The callable is held by a
/// shared_ptr whose deleter takes the GIL: a copy of the method may die on
/// any of the study's threads.
study::Allocator python_allocator(py::object function) {
  const std::shared_ptr<py::object> held(new py::object(std::move(function)), [](py::object* p) {
    const py::gil_scoped_acquire gil;
    delete p;
  });
  return [held](const model::Instance& instance, const study::RunOptions&) {
    const py::gil_scoped_acquire gil;
    study::CallbackRun out;
    try {
      const py::object value = (*held)(PyInstance{instance, {}, false, false});
      if (value.is_none()) {
        out.end = study::RunEnd::NoAllocation;
        out.explanation = "returned None";
      } else if (py::isinstance<model::Allocation>(value)) {
        out.end = study::RunEnd::Allocated;
        out.allocation = value.cast<model::Allocation>();
      } else if (py::isinstance<py::dict>(value)) {
        model::AllocationRead read = model::parse_allocation(json_dumps(value), "the returned dict");
        if (read.ok()) {
          out.end = study::RunEnd::Allocated;
          out.allocation = std::move(read.allocation);
        } else {
          out.end = study::RunEnd::Malformed;
          out.explanation = read.error.describe();
        }
      } else {
        out.end = study::RunEnd::Malformed;
        out.explanation = "returned " + py::str(py::type::of(value).attr("__name__")).cast<std::string>() +
                          ", expected a coba.Allocation, an allocation dict or None";
      }
    } catch (py::error_already_set& error) {
      // An interrupt or an exit is the caller's, not the method's: it ends the study.
      if (error.matches(PyExc_KeyboardInterrupt) || error.matches(PyExc_SystemExit) || error.matches(PyExc_MemoryError)) throw;
      if (error.matches(py::module_::import("coba._errors").attr("NoAllocation"))) {
        out.end = study::RunEnd::NoAllocation;
        const std::string reason = py::str(error.value());
        out.reason = reason.empty() ? "none" : reason;
      } else {
        out.end = study::RunEnd::Crashed;
        out.explanation = describe_exception(error);
      }
    }
    return out;
  };
}

study::MethodSpec builtin_or_throw(const std::string& name) {
  const std::optional<study::MethodSpec> spec = study::parse_builtin_method(name);
  if (!spec || spec->kind != study::MethodKind::Heuristic) {
    throw py::value_error("gap_study(): unknown method " + name + " (coba, greedy, traderbots, cobos, NAME=cmd:COMMAND, or a callable in a dict)");
  }
  return *spec;
}

study::MethodSpec method_from_string(const std::string& text) {
  if (text.find('=') == std::string::npos) return builtin_or_throw(text);
  const study::ExternalParse parsed = study::parse_external_method(text);
  if (!parsed.ok()) throw py::value_error("gap_study(): " + parsed.error);
  return parsed.spec;
}

/// `methods`: a list of names ("coba", "NAME=cmd:COMMAND"), or a dict of
/// name → a callable, "cmd:COMMAND", or None (the built-in of that name).
/// The exact solver is appended.
std::vector<study::MethodSpec> parse_methods(const py::object& methods) {
  std::vector<study::MethodSpec> out;
  if (py::isinstance<py::dict>(methods)) {
    for (const auto& [key, value] : methods.cast<py::dict>()) {
      if (!py::isinstance<py::str>(key)) throw py::type_error("gap_study(): method names must be strings");
      const std::string name = py::str(key);
      if (value.is_none()) {
        out.push_back(builtin_or_throw(name));
      } else if (py::isinstance<py::str>(value)) {
        out.push_back(method_from_string(name + "=" + value.cast<std::string>()));
      } else if (PyCallable_Check(value.ptr()) != 0) {
        study::CallbackMethod made = study::callback_method(name, python_allocator(py::reinterpret_borrow<py::object>(value)));
        if (!made.ok()) throw py::value_error("gap_study(): " + made.error);
        out.push_back(std::move(made.spec));
      } else {
        throw py::type_error("gap_study(): method " + name + ": expected a callable, \"cmd:COMMAND\" or None");
      }
    }
  } else if (py::isinstance<py::str>(methods)) {
    throw py::type_error("gap_study(): methods must be a list of names or a dict, not a string");
  } else {
    for (const py::handle item : methods) {
      if (!py::isinstance<py::str>(item)) throw py::type_error("gap_study(): a list of methods holds names; give callables in a dict");
      out.push_back(method_from_string(item.cast<std::string>()));
    }
  }
  if (out.empty()) throw py::value_error("gap_study(): no method given");
  std::set<std::string> names;
  for (const study::MethodSpec& m : out) {
    if (!names.insert(m.name).second) throw py::value_error("gap_study(): method " + m.name + " is given twice");
  }
  out.push_back(study::exact_method());
  return out;
}

double checked_limit(const char* name, double value) {
  if (!std::isfinite(value) || value < 0.0) throw py::value_error(std::string("gap_study(): ") + name + " must be a finite number >= 0");
  return value;
}

/// The instances of a study: generated from seed + k, or the user's.
struct Sources {
  std::optional<model::GenerateOptions> generate;
  std::vector<std::string> files;                  ///< with generate unset: by path ...
  std::vector<std::optional<PyInstance>> objects;  ///< ... or given as coba.Instance (same index)
  std::uint64_t seed = 0;
  std::size_t count = 0;  ///< instances of the study
};

study::InstanceSource source_of(const Sources& s) {
  return [&s](std::size_t k) {
    const std::size_t index = k;
    const std::uint64_t seed = s.seed + static_cast<std::uint64_t>(index);
    study::InstanceLoad load;
    if (s.generate) {
      model::GenerateOptions g = *s.generate;
      g.seed = seed;
      load.instance = study::StudyInstance{std::to_string(seed), seed, model::generate_instance(g)};
    } else if (s.objects[index]) {
      load.instance = study::StudyInstance{s.files[index], seed, s.objects[index]->instance};
    } else {
      model::LoadResult loaded = model::load_instance(s.files[index]);
      if (!loaded.error.message.empty()) {
        load.error = loaded.error.describe();
      } else if (!loaded.problems.empty()) {
        load.error = s.files[index] + ": not a meaningful instance: " + loaded.problems.front().describe();
      } else {
        load.instance = study::StudyInstance{s.files[index], seed, std::move(loaded.instance)};
      }
    }
    return load;
  };
}

/// A study as the caller described it, checked: its methods, options,
/// instances and spec (shard.hpp).
struct PreparedStudy {
  study::StudyOptions options;
  Sources sources;
  study::StudySpec spec;
};

/// The keywords gap_study() and gap_shard() share.
struct StudyArguments {
  std::size_t count = 100;
  std::uint64_t seed = 1;
  py::object methods;
  py::object instances;
  py::dict generator;
  double time_limit = 0.0;
  double method_time_limit = 60.0;
  std::string method_memory;
  int jobs = 1;
};

PreparedStudy prepare(const StudyArguments& a) {
  PreparedStudy out;
  study::StudyOptions& so = out.options;
  so.methods = parse_methods(a.methods);
  so.time_limit = checked_limit("time_limit", a.time_limit);
  so.external.wall_seconds = checked_limit("method_time_limit", a.method_time_limit);
  if (!a.method_memory.empty()) {
    const std::optional<std::uint64_t> bytes = io::parse_byte_size(a.method_memory);
    if (!bytes) throw py::value_error("gap_study(): method_memory: expected a size in bytes with an optional K, M or G (512M), got " + a.method_memory);
    so.external.memory_bytes = *bytes;
  }
  if (a.jobs < 1 || a.jobs > 256) throw py::value_error("gap_study(): jobs must be in 1..256");
  so.jobs = a.jobs;

  Sources& sources = out.sources;
  sources.seed = a.seed;
  std::size_t total = a.count;
  if (a.instances.is_none()) {
    sources.generate = generate_options_from(a.seed, a.generator, "gap_study()");
  } else {
    if (!a.generator.empty()) throw py::value_error("gap_study(): generator options are for generated instances; with instances= the instances are given");
    for (const py::handle item : a.instances) {
      if (py::isinstance<PyInstance>(item)) {
        const PyInstance& given = usable(item.cast<const PyInstance&>());
        const std::string index = std::to_string(sources.files.size());
        sources.files.push_back(given.instance.name.empty() ? "instance#" + index : given.instance.name + "#" + index);
        sources.objects.emplace_back(given);
      } else {
        sources.files.push_back(py::str(py::module_::import("os").attr("fspath")(item)));
        sources.objects.emplace_back();
      }
    }
    total = sources.files.size();
  }
  if (total == 0 || total > static_cast<std::size_t>(study::kMaxStudyInstances)) {
    throw py::value_error("gap_study(): between 1 and " + std::to_string(study::kMaxStudyInstances) + " instances");
  }
  sources.count = total;

  study::StudySpec& spec = out.spec;
  spec.methods = so.methods;
  spec.time_limit = so.time_limit;
  spec.external = so.external;
  spec.generate = sources.generate;
  spec.seed = a.seed;
  spec.count = total;
  if (!sources.generate) spec.files = sources.files;
  return out;
}

PyGapStudy finish(std::vector<study::MethodSpec> methods, study::StudySpec spec, study::StudyResult result) {
  PyGapStudy out;
  out.methods = std::move(methods);
  out.spec = std::move(spec);
  out.result = std::move(result);
  out.summaries = study::summarise(out.result.rows, out.methods);
  return out;
}

/// Shrinks the study's misbehaviours (shrink.hpp), their instances made
/// again from the spec where the study came from shards (which keep keys).
void shrink(PyGapStudy& s, int runs, double seconds, double method_time_limit) {
  if (runs < 1 || runs > 1000000) throw py::value_error("gap_study(): shrink_runs must be in 1..1000000");
  checked_limit("shrink_seconds", seconds);
  for (study::Misbehaviour& m : s.result.misbehaviours) {
    if (!m.instance.instance.tree.nodes.empty()) continue;
    if (s.spec.generate) {
      model::GenerateOptions g = *s.spec.generate;
      g.seed = m.instance.seed;
      m.instance.instance = model::generate_instance(g);
    } else {
      m.instance.instance = instance_from_path(m.instance.key).instance;
    }
  }
  for (study::Misbehaviour& m : s.result.misbehaviours) {
    for (const study::MethodSpec& spec : s.methods) {
      if (spec.name == m.method.name) m.method = spec;  // with its callable
    }
  }
  study::StudyOptions so;
  so.methods = s.methods;
  so.time_limit = s.spec.time_limit;
  so.external = s.spec.external;
  so.external.wall_seconds = method_time_limit;
  s.shrunk = run_interruptible([&](const std::atomic<bool>& stop) {
    study::StudyOptions run = so;
    run.stop = &stop;
    return study::shrink_all(s.result.misbehaviours, run, {runs, seconds});
  });
}

PyGapStudy gap_study(const StudyArguments& arguments, bool do_shrink, int shrink_runs, double shrink_seconds) {
  PreparedStudy p = prepare(arguments);
  const study::InstanceSource source = source_of(p.sources);
  study::StudyResult result = run_interruptible([&](const std::atomic<bool>& stop) {
    study::StudyOptions run = p.options;
    run.stop = &stop;
    return study::run_study(p.sources.count, source, run);
  });
  PyGapStudy out = finish(p.options.methods, p.spec, std::move(result));
  if (do_shrink && !out.result.misbehaviours.empty()) shrink(out, shrink_runs, shrink_seconds, arguments.method_time_limit);
  return out;
}

/// Shard `index` of `of` of the study: the text of a coba-gap-shard
/// document (docs/distributed.md), or with `packed` its packed bytes
/// (shard_to_packed: what a Dask task returns); "" when only checking the
/// arguments.
py::object gap_shard(int index, int of, const StudyArguments& arguments, bool check_only, bool packed) {
  PreparedStudy p = prepare(arguments);
  for (const std::optional<PyInstance>& given : p.sources.objects) {
    if (given) throw py::value_error("gap_study(): a sharded study reads its instances from files: give paths, not coba.Instance objects");
  }
  if (of < 1 || index < 1 || index > of) throw py::value_error("gap_shard(): need 1 <= index <= of");
  if (check_only) return py::str("");
  const study::InstanceSource source = source_of(p.sources);
  const study::StudyShard shard = run_interruptible([&](const std::atomic<bool>& stop) {
    study::StudyOptions run = p.options;
    run.stop = &stop;
    return study::run_shard(p.spec, index, of, source, run);
  });
  if (shard.result.stopped) throw py::value_error("gap_shard(): stopped");
  if (packed) return py::bytes(study::shard_to_packed(shard));
  return py::str(study::shard_to_json(shard).dump());
}

/// A shard read from its text (a str) or its packed bytes; ValueError
/// naming `source` and the place for anything else.
study::StudyShard read_gap_shard(const py::object& data, const std::string& source) {
  study::ShardRead read;
  if (py::isinstance<py::bytes>(data)) {
    const std::string bytes = data.cast<std::string>();
    const py::gil_scoped_release release;
    read = study::parse_packed_shard(bytes, source);
  } else if (py::isinstance<py::str>(data)) {
    const std::string text = data.cast<std::string>();
    const py::gil_scoped_release release;
    read = study::parse_shard(text, source);
  } else {
    throw py::type_error("a shard is a str (its document), bytes (packed) or a coba GapShard");
  }
  if (!read.shard) throw py::value_error(read.error);
  return std::move(*read.shard);
}

/// The study of the shards (read ones, their texts or packed bytes), its
/// methods `methods` (those the shards ran: Python callables for shrinking).
PyGapStudy merge_gap_shards(const std::vector<py::object>& texts, const py::object& methods) {
  std::vector<study::StudyShard> shards;
  std::vector<std::string> sources;
  for (std::size_t k = 0; k < texts.size(); ++k) {
    sources.push_back("shard " + std::to_string(k + 1));
    if (py::isinstance<study::StudyShard>(texts[k])) {
      shards.push_back(texts[k].cast<const study::StudyShard&>());
      continue;
    }
    try {
      shards.push_back(read_gap_shard(texts[k], sources.back()));
    } catch (const py::value_error& e) {
      throw py::value_error(std::string("merge_gap_shards(): ") + e.what());
    }
  }
  study::MergedStudy merged = study::merge_shards(std::move(shards), sources);
  if (!merged.error.empty()) throw py::value_error("merge_gap_shards(): " + merged.error);
  std::vector<study::MethodSpec> given = parse_methods(methods);
  std::vector<std::string> names, shard_names;
  for (const study::MethodSpec& m : given) names.push_back(m.name);
  for (const study::MethodSpec& m : merged.spec.methods) shard_names.push_back(m.name);
  if (names != shard_names) throw py::value_error("merge_gap_shards(): the shards ran other methods than those given");
  return finish(std::move(given), std::move(merged.spec), std::move(merged.result));
}

template <class Write>
std::string text_of(const Write& write) {
  std::ostringstream out;
  write(out);
  return out.str();
}

std::optional<double> costed(const study::StudyRow& r) {
  const bool has = r.outcome == study::Outcome::Valid || r.outcome == study::Outcome::Below ||
                   (r.outcome == study::Outcome::Invalid && std::isfinite(r.run.cost));
  return has ? std::optional<double>(r.run.cost) : std::nullopt;
}

py::dict row_dict(const study::StudyRow& r) {
  py::dict d;
  d["instance"] = r.instance;
  d["seed"] = r.seed;
  d["method"] = r.method;
  d["outcome"] = study::to_string(r.outcome);
  d["cost"] = costed(r);
  d["optimum"] = r.optimum;
  d["lower_bound"] = r.lower_bound;
  d["gap"] = r.gap;
  d["gap_at_most"] = r.gap_at_most;
  d["tie"] = r.tie;
  d["reason"] = r.outcome == study::Outcome::NoAllocation ? py::object(py::str(r.run.reason)) : py::object(py::none());
  d["uses_indirect"] = r.run.uses_indirect;
  d["rescued_by_indirect"] = r.rescued;
  d["detail"] = r.detail;
  d["seconds"] = r.run.seconds;
  return d;
}

}  // namespace

void register_study(py::module_& m) {
  py::class_<study::StudyRow>(m, "GapRow", "One method on one instance of a gap study (a row of `coba gap --csv`).")
      .def_readonly("instance", &study::StudyRow::instance)
      .def_readonly("seed", &study::StudyRow::seed)
      .def_readonly("method", &study::StudyRow::method)
      .def_property_readonly("outcome", [](const study::StudyRow& r) { return study::to_string(r.outcome); })
      .def_property_readonly("cost", &costed)
      .def_readonly("optimum", &study::StudyRow::optimum)
      .def_readonly("lower_bound", &study::StudyRow::lower_bound)
      .def_readonly("gap", &study::StudyRow::gap)
      .def_readonly("gap_at_most", &study::StudyRow::gap_at_most)
      .def_readonly("tie", &study::StudyRow::tie)
      .def_property_readonly("reason", [](const study::StudyRow& r) {
        return r.outcome == study::Outcome::NoAllocation ? std::optional<std::string>(r.run.reason) : std::nullopt;
      })
      .def_property_readonly("uses_indirect", [](const study::StudyRow& r) { return r.run.uses_indirect; })
      .def_readonly("rescued_by_indirect", &study::StudyRow::rescued)
      .def_readonly("detail", &study::StudyRow::detail)
      .def_property_readonly("seconds", [](const study::StudyRow& r) { return r.run.seconds; })
      .def_property_readonly("allocation", [](const study::StudyRow& r) {
        return r.run.allocated() ? std::optional<model::Allocation>(r.run.allocation) : std::nullopt;
      })
      .def("to_dict", &row_dict)
      .def("__repr__", [](const study::StudyRow& r) {
        return "<coba.GapRow " + r.instance + " " + r.method + " " + study::to_string(r.outcome) + ">";
      });

  py::class_<study::MethodSummary>(m, "GapSummary", "One method's figures over a gap study (a line of the table).")
      .def_readonly("method", &study::MethodSummary::method)
      .def_readonly("instances", &study::MethodSummary::instances)
      .def_readonly("with_optimum", &study::MethodSummary::with_optimum)
      .def_readonly("allocated_with_optimum", &study::MethodSummary::allocated_with_optimum)
      .def_readonly("ties", &study::MethodSummary::ties)
      .def_readonly("gaps", &study::MethodSummary::gaps)
      .def_readonly("gaps_at_most", &study::MethodSummary::gaps_at_most)
      .def_readonly("seconds", &study::MethodSummary::seconds)
      .def_readonly("valid", &study::MethodSummary::valid)
      .def_readonly("candidate_absent", &study::MethodSummary::candidate_absent)
      .def_readonly("robot_conflict", &study::MethodSummary::robot_conflict)
      .def_readonly("temporal", &study::MethodSummary::temporal)
      .def_readonly("limit", &study::MethodSummary::limit)
      .def_readonly("other_reason", &study::MethodSummary::other_reason)
      .def_readonly("invalid", &study::MethodSummary::invalid)
      .def_readonly("below", &study::MethodSummary::below)
      .def_readonly("malformed", &study::MethodSummary::malformed)
      .def_readonly("crashed", &study::MethodSummary::crashed)
      .def_readonly("timed_out", &study::MethodSummary::timed_out)
      .def_readonly("out_of_memory", &study::MethodSummary::out_of_memory)
      .def_readonly("rescued", &study::MethodSummary::rescued)
      .def("gap_quantile", [](const study::MethodSummary& s, double q) {
             if (!(q >= 0.0 && q <= 1.0)) throw py::value_error("gap_quantile(): q must be in [0, 1]");
             return s.gaps.empty() ? std::optional<double>() : std::optional<double>(study::quantile(s.gaps, q));
           }, py::arg("q"), "The q-quantile (nearest rank) of the gaps to the proven optimum; None if there is none.")
      .def("__repr__", [](const study::MethodSummary& s) {
        return "<coba.GapSummary " + s.method + ": " + std::to_string(s.valid) + "/" + std::to_string(s.instances) + " valid>";
      });

  py::class_<PyMisbehaviour>(m, "Misbehaviour", "A method that misbehaved on an instance (invalid, below, malformed, crash).")
      .def_readonly("key", &PyMisbehaviour::key)
      .def_readonly("seed", &PyMisbehaviour::seed)
      .def_readonly("method", &PyMisbehaviour::method)
      .def_readonly("outcome", &PyMisbehaviour::outcome)
      .def_readonly("what", &PyMisbehaviour::what)
      .def_readonly("instance", &PyMisbehaviour::instance)
      .def_readonly("shrunk", &PyMisbehaviour::shrunk)
      .def("__repr__", [](const PyMisbehaviour& b) { return "<coba.Misbehaviour " + b.method + " on " + b.key + ": " + b.what + ">"; });

  py::class_<PyGapStudy>(m, "GapStudy", "What gap_study() found: rows, per-method summaries, misbehaviours.")
      .def_property_readonly("rows", [](const PyGapStudy& s) { return s.result.rows; })
      .def_readonly("summary", &PyGapStudy::summaries)
      .def_property_readonly("methods", [](const PyGapStudy& s) {
        std::vector<std::string> names;
        for (const study::MethodSpec& method : s.methods) names.push_back(method.name);
        return names;
      })
      .def_property_readonly("unreadable", [](const PyGapStudy& s) { return s.result.unreadable; })
      .def_property_readonly("instances", [](const PyGapStudy& s) { return s.result.instances; })
      .def_property_readonly("exact_optimal", [](const PyGapStudy& s) { return s.result.exact_optimal; })
      .def_property_readonly("exact_unallocatable", [](const PyGapStudy& s) { return s.result.exact_unallocatable; })
      .def_property_readonly("exact_limit", [](const PyGapStudy& s) { return s.result.exact_limit; })
      .def_property_readonly("misbehaviours", [](const PyGapStudy& s) {
        std::vector<PyMisbehaviour> out;
        for (std::size_t k = 0; k < s.result.misbehaviours.size(); ++k) {
          const study::Misbehaviour& b = s.result.misbehaviours[k];
          PyMisbehaviour p{b.instance.key, b.instance.seed, b.method.name, study::to_string(b.outcome), b.what,
                           PyInstance{b.instance.instance, {}, false, false}, std::nullopt};
          if (k < s.shrunk.size()) p.shrunk = PyInstance{s.shrunk[k].instance, {}, false, false};
          out.push_back(std::move(p));
        }
        return out;
      })
      .def("table", [](const PyGapStudy& s) { return text_of([&](std::ostream& o) { study::write_table(o, s.summaries); }); },
           "The table `coba gap` prints.")
      .def("csv", [](const PyGapStudy& s) { return text_of([&](std::ostream& o) { study::write_csv(o, s.result.rows); }); },
           "The CSV `coba gap --csv` writes.")
      .def("svg", [](const PyGapStudy& s, const std::string& title) {
             return text_of([&](std::ostream& o) { study::write_gap_svg(o, s.summaries, title); });
           }, py::arg("title") = "Optimality gap", "The plot `coba gap --plot` writes (SVG text).")
      .def("__repr__", [](const PyGapStudy& s) {
        return "<coba.GapStudy " + std::to_string(s.result.instances) + " instances, " +
               std::to_string(s.result.misbehaviours.size()) + " misbehaviours>";
      });

  // The keywords of a study, for gap_study() and gap_shard() alike.
  const auto arguments = [](std::size_t count, std::uint64_t seed, py::object methods, py::object instances, py::dict options,
                            double time_limit, double method_time_limit, std::string method_memory, int jobs) {
    return StudyArguments{count, seed, std::move(methods), std::move(instances), std::move(options), time_limit,
                          method_time_limit, std::move(method_memory), jobs};
  };
  m.def("gap_study", [arguments](std::size_t count, std::uint64_t seed, py::object methods, py::object instances, py::dict options,
                                 double time_limit, double method_time_limit, std::string method_memory, int jobs, bool do_shrink,
                                 int shrink_runs, double shrink_seconds) {
          return gap_study(arguments(count, seed, std::move(methods), std::move(instances), std::move(options), time_limit,
                                     method_time_limit, std::move(method_memory), jobs),
                           do_shrink, shrink_runs, shrink_seconds);
        },
        py::arg("count") = 100, py::arg("seed") = 1,
        py::arg("methods") = std::vector<std::string>{"coba", "greedy", "traderbots", "cobos"}, py::kw_only(),
        py::arg("instances") = py::none(), py::arg("options") = py::dict(), py::arg("time_limit") = 0.0,
        py::arg("method_time_limit") = 60.0, py::arg("method_memory") = "", py::arg("jobs") = 1, py::arg("shrink") = false,
        py::arg("shrink_runs") = 500, py::arg("shrink_seconds") = 60.0, "The gap study of `coba gap` (docs/python.md).");
  m.def("gap_shard", [arguments](int index, int of, std::size_t count, std::uint64_t seed, py::object methods, py::object instances,
                                 py::dict options, double time_limit, double method_time_limit, std::string method_memory, int jobs,
                                 bool check_only, bool packed) {
          return gap_shard(index, of,
                           arguments(count, seed, std::move(methods), std::move(instances), std::move(options), time_limit,
                                     method_time_limit, std::move(method_memory), jobs),
                           check_only, packed);
        },
        py::arg("index"), py::arg("of"), py::arg("count") = 100, py::arg("seed") = 1,
        py::arg("methods") = std::vector<std::string>{"coba", "greedy", "traderbots", "cobos"}, py::kw_only(),
        py::arg("instances") = py::none(), py::arg("options") = py::dict(), py::arg("time_limit") = 0.0,
        py::arg("method_time_limit") = 60.0, py::arg("method_memory") = "", py::arg("jobs") = 1, py::arg("check_only") = false,
        py::arg("packed") = false,
        "Shard index/of of a gap study, as coba-gap-shard text (coba gap --shard; docs/distributed.md).");
  py::class_<study::StudyShard>(m, "GapShard", "A shard of a gap study, read (parse_gap_shard), to be merged.")
      .def_readonly("index", &study::StudyShard::index)
      .def_readonly("of", &study::StudyShard::of)
      .def_property_readonly("rows", [](const study::StudyShard& s) { return s.result.rows.size(); })
      .def("__repr__", [](const study::StudyShard& s) {
        return "<coba.GapShard " + std::to_string(s.index) + "/" + std::to_string(s.of) + ">";
      });
  m.def("parse_gap_shard", &read_gap_shard, py::arg("data"), py::arg("source") = "<shard>",
        "A shard from its text or packed bytes, read as coba merge reads it.");
  m.def("merge_gap_shards", &merge_gap_shards, py::arg("shards"),
        py::arg("methods") = std::vector<std::string>{"coba", "greedy", "traderbots", "cobos"},
        "The study of shards 1..N (their texts), as coba merge merges them.");
  m.def("shrink_gap_study", [](PyGapStudy s, int shrink_runs, double shrink_seconds, double method_time_limit) {
          shrink(s, shrink_runs, shrink_seconds, method_time_limit);
          return s;
        }, py::arg("study"), py::arg("shrink_runs") = 500, py::arg("shrink_seconds") = 60.0, py::arg("method_time_limit") = 60.0,
        "The study with its misbehaviours shrunk.");
  m.def("shard_range", [](std::size_t count, int index, int of) {
          if (of < 1 || index < 1 || index > of) throw py::value_error("shard_range(): need 1 <= index <= of");
          const study::ShardRange r = study::shard_range(count, index, of);
          return std::make_pair(r.first, r.last);
        }, py::arg("count"), py::arg("index"), py::arg("of"), "Instances [first, last) of shard index of `of`.");
}

}  // namespace coba::python
