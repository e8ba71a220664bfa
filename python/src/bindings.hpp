// What the parts of the extension coba._coba share (docs/python.md): the
// registration of each submodule and the helpers that raise coba's Python
// exceptions (coba/_errors.py) with the CLI's messages. Defined in module.cpp.
#pragma once

#include <pybind11/pybind11.h>

#include <string>

#include "coba/io/input_error.hpp"

namespace coba::python {

/// Raises coba._errors.<name>, whose value is `value` (an instance of it).
[[noreturn]] void raise_python(const char* name, const pybind11::object& value);
/// Raises coba.ParseError from a reader's error (message, source, line, pointer).
[[noreturn]] void raise_parse_error(const io::InputError& error);
pybind11::object json_loads(const std::string& text);
std::string json_dumps(const pybind11::object& value);

/// coba._coba.temporal (python/src/temporal.cpp): networks, pc, solve, proofs.
void register_temporal(pybind11::module_& m);
/// coba._coba.sim (python/src/sim.cpp): the simulation and the sweep's runs.
void register_sim(pybind11::module_& m);

}  // namespace coba::python
