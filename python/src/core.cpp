#include "core.hpp"

#include <cmath>
#include <utility>

namespace coba::python {
namespace {

PyInstance instance_from_load(model::LoadResult loaded) {
  if (!loaded.error.empty()) raise_parse_error(loaded.error);
  return PyInstance{std::move(loaded.instance), std::move(loaded.problems), loaded.bids_from_model, loaded.reserves_from_model};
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
    {"auctioneer_relay_share", &model::GenerateOptions::auctioneer_relay_share},
    {"reserve_share", &model::GenerateOptions::reserve_share},
    {"reserve_markup", &model::GenerateOptions::reserve_markup},
    {"cost_noise", &model::GenerateOptions::cost_noise},
    {"arena", &model::GenerateOptions::arena},
    {"horizon", &model::GenerateOptions::horizon},
};

/// Sets the option `name` from `value`; false if there is no such option.
bool set_option(model::GenerateOptions& options, const std::string& name, const py::handle& value, const std::string& who) {
  for (const IntField& f : kIntFields) {
    if (name != f.name) continue;
    if (!py::isinstance<py::int_>(value) || py::isinstance<py::bool_>(value)) {
      throw py::value_error(who + ": option " + name + " must be an integer");
    }
    const long long v = value.cast<long long>();
    if (v < -1000000000LL || v > 1000000000LL) throw py::value_error(who + ": option " + name + " is out of range");
    options.*f.member = static_cast<int>(v);
    return true;
  }
  for (const DoubleField& f : kDoubleFields) {
    if (name != f.name) continue;
    if (!(py::isinstance<py::int_>(value) || py::isinstance<py::float_>(value)) || py::isinstance<py::bool_>(value)) {
      throw py::value_error(who + ": option " + name + " must be a number");
    }
    const double v = value.cast<double>();
    if (!std::isfinite(v)) throw py::value_error(who + ": option " + name + " must be finite");
    options.*f.member = v;
    return true;
  }
  return false;
}

}  // namespace

model::GenerateOptions generate_options_from(std::uint64_t seed, const py::dict& options, const std::string& who) {
  model::GenerateOptions out;
  out.seed = seed;
  for (const auto& [key, value] : options) {
    const std::string name = py::str(key);
    if (!set_option(out, name, value, who)) throw py::value_error(who + ": unknown option " + name);
  }
  const std::string problem = model::check_options(out);
  if (!problem.empty()) throw py::value_error(who + ": " + problem);
  return out;
}

std::vector<std::string> generate_option_names() {
  std::vector<std::string> names;
  for (const IntField& f : kIntFields) names.emplace_back(f.name);
  for (const DoubleField& f : kDoubleFields) names.emplace_back(f.name);
  return names;
}


void raise_python(const char* name, const py::object& value) {
  const py::object type = py::module_::import("coba._errors").attr(name);
  PyErr_SetObject(type.ptr(), value.ptr());
  throw py::error_already_set();
}

void raise_parse_error(const io::InputError& error) {
  const py::object type = py::module_::import("coba._errors").attr("ParseError");
  raise_python("ParseError", type(error.describe(), error.source, error.line, error.path, error.message));
}

void raise_invalid(const PyInstance& instance) {
  const py::object type = py::module_::import("coba._errors").attr("InvalidInstance");
  raise_python("InvalidInstance", type(py::cast(instance.problems)));
}

py::object json_loads(const std::string& text) { return py::module_::import("json").attr("loads")(text); }
std::string json_dumps(const py::object& value) { return py::str(py::module_::import("json").attr("dumps")(value)); }

const PyInstance& usable(const PyInstance& instance) {
  if (!instance.problems.empty()) raise_invalid(instance);
  return instance;
}

PyInstance instance_from_text(const std::string& text, const std::string& source) {
  model::LoadResult loaded;
  {
    const py::gil_scoped_release release;
    loaded = model::load_instance_text(text, source);
  }
  return instance_from_load(std::move(loaded));
}

PyInstance instance_from_path(const std::string& path) {
  model::LoadResult loaded;
  {
    const py::gil_scoped_release release;
    loaded = model::load_instance(path);
  }
  return instance_from_load(std::move(loaded));
}

}  // namespace coba::python
