// What the binding files of coba._coba share (docs/python.md): the instance
// as Python holds it, the exceptions of coba/_errors.py raised with the CLI's
// messages, and run_interruptible(), which runs a long call off the Python
// thread so that Ctrl-C (KeyboardInterrupt) ends it.
#pragma once

#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <future>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "coba/io/input.hpp"
#include "coba/model/generate.hpp"
#include "coba/model/instance.hpp"
#include "coba/model/load.hpp"
#include "coba/model/validate.hpp"

namespace coba::python {

namespace py = pybind11;

/// An instance as Python sees it: immutable, with the problems found when it
/// was read (the reader's and validate()'s), so validate() needs no re-read.
/// Invariant: problems empty ⇒ bids and reserves are complete.
struct PyInstance {
  model::Instance instance;
  std::vector<model::Problem> problems;
  bool bids_from_model = false;
  bool reserves_from_model = false;
};

/// Raises coba.<name>(value) (a class of coba/_errors.py).
[[noreturn]] void raise_python(const char* name, const py::object& value);
[[noreturn]] void raise_parse_error(const io::InputError& error);
/// coba.InvalidInstance with every problem of `instance`.
[[noreturn]] void raise_invalid(const PyInstance& instance);

py::object json_loads(const std::string& text);
std::string json_dumps(const py::object& value);

/// `instance` if it has no problems; raises coba.InvalidInstance otherwise.
const PyInstance& usable(const PyInstance& instance);

PyInstance instance_from_text(const std::string& text, const std::string& source);
PyInstance instance_from_path(const std::string& path);

/// Generator options (model::GenerateOptions) from Python keywords, checked;
/// ValueError naming `who` ("generate()") for an unknown or bad one.
model::GenerateOptions generate_options_from(std::uint64_t seed, const py::dict& options, const std::string& who);
/// The keyword names generate_options_from() accepts.
std::vector<std::string> generate_option_names();

/// The binding files' registration functions, called by PYBIND11_MODULE.
/// coba._coba's gap study (python/src/study.cpp).
void register_study(py::module_& m);
/// coba._coba.temporal (python/src/temporal.cpp): networks, pc, solve, proofs.
void register_temporal(py::module_& m);
/// coba._coba.sim (python/src/sim.cpp): the simulation and the sweep's runs.
void register_sim(py::module_& m);

/// Runs work(stop) on a thread of its own, the GIL released, and returns what
/// it returns (rethrowing what it throws). Meanwhile the calling thread, which
/// must hold the GIL, runs Python's signal handlers every 50 ms: when one
/// raises (KeyboardInterrupt on Ctrl-C) it sets `stop`, waits for work to
/// end — work must watch `stop` (a temporal::Deadline::or_when, a study's
/// StudyOptions::stop) — and raises that error instead.
template <class Work>
auto run_interruptible(Work&& work) -> decltype(work(std::declval<const std::atomic<bool>&>())) {
  using Result = decltype(work(std::declval<const std::atomic<bool>&>()));
  std::atomic<bool> stop{false};
  std::packaged_task<Result()> task([&work, &stop] { return work(stop); });
  std::future<Result> done = task.get_future();
  std::thread thread;
  {
    const py::gil_scoped_release release;
    thread = std::thread(std::move(task));
  }
  for (;;) {
    bool finished = false;
    {
      const py::gil_scoped_release release;
      finished = done.wait_for(std::chrono::milliseconds(50)) == std::future_status::ready;
    }
    if (finished) break;
    if (PyErr_CheckSignals() != 0) {
      stop = true;
      {
        const py::gil_scoped_release release;
        thread.join();
      }
      throw py::error_already_set();
    }
  }
  {
    const py::gil_scoped_release release;
    thread.join();
  }
  return done.get();
}

}  // namespace coba::python
