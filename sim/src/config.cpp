#include "coba/sim/config.hpp"

#include <algorithm>
#include <fmt/format.h>
#include <type_traits>
#include <fstream>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <sstream>

#include "coba/io/input.hpp"
#include "coba/io/json.hpp"

namespace coba::sim {
namespace {

using nlohmann::json;
using ordered_json = nlohmann::ordered_json;

constexpr const char* kFormat = "coba-sim-config 1";

/// A shape error at a JSON pointer; thrown inside the reader only.
struct ShapeError {
  std::string path;
  std::string message;
};

std::string at(const std::string& path, const std::string& key) { return path + "/" + key; }

/// "a number", "an object", ... (nlohmann's name with its article).
std::string kind_of(const json& v) {
  const std::string name = v.type_name();
  if (v.is_null()) return name;
  return (name.front() == 'a' || name.front() == 'o' ? "an " : "a ") + name;
}

/// An object member by member: each read records its key, and finish()
/// rejects the rest (usually typos).
class ObjectReader {
 public:
  ObjectReader(const json& obj, std::string path, std::initializer_list<const char*> allowed) : obj_(obj), path_(std::move(path)) {
    if (!obj.is_object()) throw ShapeError{path_.empty() ? "/" : path_, std::string("expected an object, found ") + kind_of(obj)};
    for (auto it = obj.begin(); it != obj.end(); ++it) {
      bool known = it.key() == "meta";
      for (const char* a : allowed) known = known || it.key() == a;
      if (known) continue;
      std::string list;
      for (const char* a : allowed) list += std::string(list.empty() ? "" : ", ") + a;
      throw ShapeError{at(path_, it.key()), "unknown member \"" + it.key() + "\" (expected one of: " + list + ", meta)"};
    }
  }

  [[nodiscard]] const json* find(const char* key) const {
    const auto it = obj_.find(key);
    return it == obj_.end() ? nullptr : &*it;
  }
  [[nodiscard]] std::string path(const char* key) const { return at(path_, key); }

  void number(const char* key, double& out) const {
    if (const json* v = find(key)) out = as_number(*v, path(key));
  }
  /// A whole number: any integer for a signed T, a non-negative one for an unsigned T.
  template <typename T>
  void whole(const char* key, T& out) const {
    const json* v = find(key);
    if (v == nullptr) return;
    constexpr bool kSigned = std::is_signed_v<T>;
    if (!(kSigned ? v->is_number_integer() : v->is_number_unsigned())) {
      throw ShapeError{path(key), std::string(kSigned ? "expected an integer" : "expected a non-negative integer") + ", found " + kind_of(*v)};
    }
    out = v->get<T>();
  }
  void count(const char* key, int& out) const {
    std::int64_t value = out;
    whole(key, value);
    if (value < 0 || value > 100000) throw ShapeError{path(key), "expected an integer in [0, 100000]"};
    out = static_cast<int>(value);
  }
  void boolean(const char* key, bool& out) const {
    const json* v = find(key);
    if (v == nullptr) return;
    if (!v->is_boolean()) throw ShapeError{path(key), std::string("expected true or false, found ") + kind_of(*v)};
    out = v->get<bool>();
  }
  /// A pair [columns, rows] of whole numbers in [1, kMaxSections] (validate()
  /// checks the same range for configs built in code).
  void pair(const char* key, std::array<int, 2>& out) const {
    const json* v = find(key);
    if (v == nullptr) return;
    if (!v->is_array() || v->size() != 2) throw ShapeError{path(key), "expected a pair [columns, rows] of integers"};
    for (std::size_t k = 0; k < 2; ++k) {
      const json& e = (*v)[k];
      const std::string p = path(key) + "/" + std::to_string(k);
      if (!e.is_number_integer()) throw ShapeError{p, "expected an integer, found " + kind_of(e)};
      const auto value = e.get<std::int64_t>();
      if (value < 1 || value > kMaxSections) throw ShapeError{p, "expected an integer in [1, " + std::to_string(kMaxSections) + "]"};
      out[k] = static_cast<int>(value);
    }
  }
  void string(const char* key, std::string& out) const {
    const json* v = find(key);
    if (v == nullptr) return;
    if (!v->is_string()) throw ShapeError{path(key), std::string("expected a string, found ") + kind_of(*v)};
    out = v->get<std::string>();
  }
  void range(const char* key, DurationRange& out) const {
    const json* v = find(key);
    if (v == nullptr) return;
    if (!v->is_array() || v->size() != 2) throw ShapeError{path(key), "expected a range [min, max]"};
    out.min = as_number((*v)[0], path(key) + "/0");
    out.max = as_number((*v)[1], path(key) + "/1");
  }

  /// Finite: the JSON parser already rejects numbers too large for a double.
  static double as_number(const json& v, const std::string& p) {
    if (!v.is_number()) throw ShapeError{p, "expected a number, found " + kind_of(v)};
    return v.get<double>();
  }

 private:
  const json& obj_;
  std::string path_;
};

void read_doc(const json& doc, SimConfig& c) {
  const ObjectReader root(doc, "", {"format", "arena", "robot_types", "arrivals", "communication", "acquaintance", "site", "coordination", "run"});
  if (const json* f = root.find("format"); f == nullptr || !f->is_string() || f->get<std::string>() != kFormat) {
    throw ShapeError{f == nullptr ? "/" : "/format", f == nullptr ? std::string("missing member \"format\" (\"") + kFormat + "\")"
                                                                  : std::string("expected \"") + kFormat + "\""};
  }
  if (const json* a = root.find("arena")) {
    const ObjectReader r(*a, "/arena", {"width", "height"});
    r.number("width", c.width);
    r.number("height", c.height);
  }
  if (const json* t = root.find("robot_types")) {
    const ObjectReader types(*t, "/robot_types", {kTypeIds[0], kTypeIds[1], kTypeIds[2]});
    for (int k = 0; k < kTypeCount; ++k) {
      const json* one = types.find(kTypeIds[k]);
      if (one == nullptr) continue;
      const ObjectReader r(*one, types.path(kTypeIds[k]), {"count", "speed", "sensing_range", "work_factor"});
      RobotTypeConfig& type = c.types[static_cast<std::size_t>(k)];
      r.count("count", type.count);
      r.number("speed", type.speed);
      r.number("sensing_range", type.sensing_range);
      r.number("work_factor", type.work_factor);
    }
  }
  if (const json* a = root.find("arrivals")) {
    const ObjectReader r(*a, "/arrivals", {"lambda", "period"});
    r.number("lambda", c.arrivals.lambda);
    r.number("period", c.arrivals.period);
  }
  if (const json* m = root.find("communication")) {
    const ObjectReader r(*m, "/communication", {"mu2", "sigma2_squared", "sections"});
    r.number("mu2", c.comm.mu2);
    r.number("sigma2_squared", c.comm.sigma2_squared);
    r.pair("sections", c.comm.sections);
  }
  if (const json* q = root.find("acquaintance")) {
    const ObjectReader r(*q, "/acquaintance", {"mu1", "sigma1", "tau"});
    r.number("mu1", c.acquaintance.mu1);
    r.number("sigma1", c.acquaintance.sigma1);
    r.number("tau", c.acquaintance.tau);
  }
  if (const json* s = root.find("site")) {
    const ObjectReader r(*s, "/site", {"deadline", "scatter", "urgent_fraction", "urgent_wait", "durations"});
    r.number("deadline", c.site.deadline);
    r.number("scatter", c.site.scatter);
    r.number("urgent_fraction", c.site.urgent_fraction);
    r.whole("urgent_wait", c.site.urgent_wait);
    if (const json* d = r.find("durations")) {
      const ObjectReader dr(*d, "/site/durations", {"find", "garbage", "obstacles", "push", "transport"});
      dr.range("find", c.site.find);
      dr.range("garbage", c.site.garbage);
      dr.range("obstacles", c.site.obstacles);
      dr.range("push", c.site.push);
      dr.range("transport", c.site.transport);
    }
  }
  if (const json* k = root.find("coordination")) {
    const ObjectReader r(*k, "/coordination", {"reauction_interval", "busy_bidders", "busy_relays", "auctioneer_relays", "inner_bids"});
    r.whole("reauction_interval", c.coordination.reauction_interval);
    r.boolean("busy_bidders", c.coordination.busy_bidders);
    r.boolean("busy_relays", c.coordination.busy_relays);
    r.boolean("auctioneer_relays", c.coordination.auctioneer_relays);
    r.boolean("inner_bids", c.coordination.inner_bids);
  }
  if (const json* run = root.find("run")) {
    const ObjectReader r(*run, "/run", {"steps", "seed", "approach"});
    r.whole("steps", c.steps);
    r.whole("seed", c.seed);
    std::string approach = to_string(c.approach);
    r.string("approach", approach);
    if (!parse_approach(approach, c.approach)) throw ShapeError{r.path("approach"), "expected \"coba\", \"traderbots\" or \"cobos\""};
  }
}

void positive(std::vector<model::Problem>& out, double v, const std::string& path) {
  if (!(v > 0.0)) out.push_back({path, "must be > 0"});
}

void check_range(std::vector<model::Problem>& out, const DurationRange& r, const std::string& path) {
  positive(out, r.min, path + "/0");
  if (r.max < r.min) out.push_back({path + "/1", "must be >= the minimum"});
}

}  // namespace

const char* to_string(Approach approach) {
  switch (approach) {
    case Approach::Coba: return "coba";
    case Approach::TraderBots: return "traderbots";
    case Approach::Cobos: return "cobos";
  }
  return "?";
}

bool parse_approach(const std::string& text, Approach& approach) {
  for (const Approach a : {Approach::Coba, Approach::TraderBots, Approach::Cobos}) {
    if (text == to_string(a)) {
      approach = a;
      return true;
    }
  }
  return false;
}

int SimConfig::robot_count() const {
  int n = 0;
  for (const RobotTypeConfig& t : types) n += t.count;
  return n;
}

SimConfig before_readings(SimConfig base) {
  base.site.urgent_fraction = 0.0;
  base.coordination.busy_bidders = false;
  base.coordination.busy_relays = false;
  base.coordination.auctioneer_relays = false;
  base.coordination.inner_bids = false;
  base.comm.sections = {1, 1};
  return base;
}

std::vector<model::Problem> validate(const SimConfig& c) {
  std::vector<model::Problem> out;
  for (const auto& [side, path] : {std::pair{c.width, "/arena/width"}, std::pair{c.height, "/arena/height"}}) {
    positive(out, side, path);
    if (side > kMaxArenaSide) out.push_back({path, fmt::format("{} is too large: at most {:g} (the limit of docs/sim.md)", side, kMaxArenaSide)});
  }
  for (int k = 0; k < kTypeCount; ++k) {
    const RobotTypeConfig& t = c.types[static_cast<std::size_t>(k)];
    const std::string p = std::string("/robot_types/") + kTypeIds[k];
    if (t.count < 0) out.push_back({p + "/count", "must be >= 0"});
    positive(out, t.speed, p + "/speed");
    positive(out, t.sensing_range, p + "/sensing_range");
    positive(out, t.work_factor, p + "/work_factor");
  }
  std::int64_t robots = 0;  // wide: counts set in code are not bounded by the reader
  for (const RobotTypeConfig& t : c.types) robots += t.count;
  if (robots <= 0) out.push_back({"/robot_types", "the team needs at least one robot"});
  if (robots > kMaxRobots) {
    out.push_back({"/robot_types", fmt::format("{} robots are too many: at most {} in all (the limit of docs/sim.md)", robots, kMaxRobots)});
  }
  if (c.arrivals.lambda < 0.0) out.push_back({"/arrivals/lambda", "must be >= 0"});
  positive(out, c.arrivals.period, "/arrivals/period");
  if (c.arrivals.lambda >= 0.0 && c.arrivals.period > 0.0) {
    // Both tests are written so that an overflow to infinity fails them.
    const double per_step = c.arrivals.lambda / c.arrivals.period;
    const double expected = per_step * static_cast<double>(std::max<std::int64_t>(c.steps, 0));
    if (!(per_step <= kMaxSitesPerStep)) {
      out.push_back({"/arrivals/lambda", fmt::format("lambda {} per {} steps is too high: at most {:g} sites a step (the limit of docs/sim.md)",
                                                     c.arrivals.lambda, c.arrivals.period, kMaxSitesPerStep)});
    } else if (!(expected <= kMaxExpectedSites)) {
      out.push_back({"/arrivals/lambda", fmt::format("lambda {} per {} steps over {} steps is about {:.0f} sites, too many: at most {:g} a run "
                                                     "(the limit of docs/sim.md; lower lambda or the steps)",
                                                     c.arrivals.lambda, c.arrivals.period, c.steps, expected, kMaxExpectedSites)});
    }
  }
  positive(out, c.comm.mu2, "/communication/mu2");
  positive(out, c.comm.sigma2_squared, "/communication/sigma2_squared");
  for (std::size_t k = 0; k < 2; ++k) {
    if (c.comm.sections[k] < 1 || c.comm.sections[k] > kMaxSections) {
      out.push_back({"/communication/sections/" + std::to_string(k), "must lie in [1, " + std::to_string(kMaxSections) + "]"});
    }
  }
  positive(out, c.acquaintance.mu1, "/acquaintance/mu1");
  positive(out, c.acquaintance.sigma1, "/acquaintance/sigma1");
  if (!(c.acquaintance.tau > 0.0 && c.acquaintance.tau < 1.0)) out.push_back({"/acquaintance/tau", "must lie in (0, 1)"});
  positive(out, c.site.deadline, "/site/deadline");
  if (c.site.scatter < 0.0) out.push_back({"/site/scatter", "must be >= 0"});
  if (!(c.site.urgent_fraction >= 0.0 && c.site.urgent_fraction <= 1.0)) out.push_back({"/site/urgent_fraction", "must lie in [0, 1]"});
  if (c.site.urgent_wait < 0) out.push_back({"/site/urgent_wait", "must be >= 0"});
  check_range(out, c.site.find, "/site/durations/find");
  check_range(out, c.site.garbage, "/site/durations/garbage");
  check_range(out, c.site.obstacles, "/site/durations/obstacles");
  check_range(out, c.site.push, "/site/durations/push");
  check_range(out, c.site.transport, "/site/durations/transport");
  if (c.coordination.reauction_interval < 1) out.push_back({"/coordination/reauction_interval", "must be >= 1"});
  if (c.steps < 0) out.push_back({"/run/steps", "must be >= 0"});
  if (c.steps > kMaxSteps) out.push_back({"/run/steps", fmt::format("{} is too large: at most {} (the limit of docs/sim.md)", c.steps, kMaxSteps)});
  return out;
}

std::string ConfigRead::describe() const {
  if (!error.message.empty()) return error.describe();
  std::string text;
  for (const model::Problem& p : problems) text += (text.empty() ? "" : "\n") + error.source + ": at " + p.describe();
  return text;
}

ConfigRead parse_config(std::string_view text, std::string_view source) {
  ConfigRead result;
  result.error.source = source;
  json doc;
  if (!io::parse_json(text, doc, result.error)) return result;
  try {
    read_doc(doc, result.config);
  } catch (const ShapeError& e) {
    result.config = {};
    result.error.path = e.path.empty() ? "/" : e.path;
    result.error.message = e.message;
    return result;
  }
  result.problems = validate(result.config);
  return result;
}

ConfigRead read_config_file(const std::string& path) {
  io::InputText input = io::read_input(path, io::Expect::Json);
  if (!input.ok()) {
    ConfigRead result;
    result.error = std::move(input.error);
    return result;
  }
  return parse_config(input.text, io::source_name(path));
}

std::string write_config(const SimConfig& c) {
  const auto range = [](const DurationRange& r) { return ordered_json::array({r.min, r.max}); };
  ordered_json doc;
  doc["format"] = kFormat;
  doc["arena"] = {{"width", c.width}, {"height", c.height}};
  ordered_json types = ordered_json::object();
  for (int k = 0; k < kTypeCount; ++k) {
    const RobotTypeConfig& t = c.types[static_cast<std::size_t>(k)];
    types[kTypeIds[k]] = {{"count", t.count}, {"speed", t.speed}, {"sensing_range", t.sensing_range}, {"work_factor", t.work_factor}};
  }
  doc["robot_types"] = types;
  doc["arrivals"] = {{"lambda", c.arrivals.lambda}, {"period", c.arrivals.period}};
  doc["communication"] = {{"mu2", c.comm.mu2}, {"sigma2_squared", c.comm.sigma2_squared}, {"sections", c.comm.sections}};
  doc["acquaintance"] = {{"mu1", c.acquaintance.mu1}, {"sigma1", c.acquaintance.sigma1}, {"tau", c.acquaintance.tau}};
  doc["site"] = {{"deadline", c.site.deadline},
                 {"scatter", c.site.scatter},
                 {"urgent_fraction", c.site.urgent_fraction},
                 {"urgent_wait", c.site.urgent_wait},
                 {"durations",
                  {{"find", range(c.site.find)},
                   {"garbage", range(c.site.garbage)},
                   {"obstacles", range(c.site.obstacles)},
                   {"push", range(c.site.push)},
                   {"transport", range(c.site.transport)}}}};
  doc["coordination"] = {{"reauction_interval", c.coordination.reauction_interval},
                         {"busy_bidders", c.coordination.busy_bidders},
                         {"busy_relays", c.coordination.busy_relays},
                         {"auctioneer_relays", c.coordination.auctioneer_relays},
                         {"inner_bids", c.coordination.inner_bids}};
  doc["run"] = {{"steps", c.steps}, {"seed", c.seed}, {"approach", to_string(c.approach)}};
  return doc.dump(2) + "\n";
}

}  // namespace coba::sim
