#include "coba/study/shard.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fmt/format.h>
#include <initializer_list>
#include <limits>
#include <map>
#include <string_view>
#include <utility>

#include "coba/io/input_error.hpp"
#include "coba/io/json.hpp"
#include "packed_rows.hpp"

namespace coba::study {
namespace {

using nlohmann::json;
using G = model::GenerateOptions;

constexpr const char* kFormat = "coba-gap-shard";
constexpr std::string_view kPackedMagic = "coba-gap-shard-packed 1\n";
constexpr int kVersion = 1;
/// The most shards of one study (--shard K/N): far beyond any cluster, and
/// small enough that no index arithmetic overflows.
constexpr int kMaxShards = 1000000;

// Every generator option but the seed (StudySpec::seed), by its JSON name.
constexpr std::pair<const char*, int G::*> kIntOptions[] = {
    {"robots", &G::robots},           {"types", &G::types},       {"subnetworks", &G::subnetworks},
    {"depth", &G::depth},             {"min_branching", &G::min_branching}, {"max_branching", &G::max_branching},
    {"max_nodes", &G::max_nodes}};
constexpr std::pair<const char*, double G::*> kDoubleOptions[] = {
    {"or_share", &G::or_share},
    {"constraint_density", &G::constraint_density},
    {"tightness", &G::tightness},
    {"point_constraint_share", &G::point_constraint_share},
    {"window_share", &G::window_share},
    {"window_slack", &G::window_slack},
    {"acquaintance_density", &G::acquaintance_density},
    {"bid_density", &G::bid_density},
    {"absent_share", &G::absent_share},
    {"indirect_share", &G::indirect_share},
    {"inner_bid_share", &G::inner_bid_share},
    {"auctioneer_relay_share", &G::auctioneer_relay_share},
    {"reserve_share", &G::reserve_share},
    {"reserve_markup", &G::reserve_markup},
    {"cost_noise", &G::cost_noise},
    {"arena", &G::arena},
    {"horizon", &G::horizon}};

constexpr Outcome kOutcomes[] = {Outcome::Valid,   Outcome::NoAllocation, Outcome::Invalid,  Outcome::Below,
                                 Outcome::Malformed, Outcome::Crashed,    Outcome::TimedOut, Outcome::OutOfMemory};
constexpr RunEnd kRunEnds[] = {RunEnd::Allocated, RunEnd::NoAllocation, RunEnd::Malformed,
                               RunEnd::Crashed,   RunEnd::TimedOut,     RunEnd::OutOfMemory};

// ---- writing ----

/// A double as JSON: a number, or "inf", "-inf", "nan" (JSON has none of them).
json number(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return v;
}

json optional_number(const std::optional<double>& v) { return v ? number(*v) : json(nullptr); }

json spec_to_json(const StudySpec& spec) {
  json methods = json::array();
  for (const MethodSpec& m : spec.methods) methods.push_back({{"name", m.name}, {"kind", to_string(m.kind)}, {"command", m.command}});
  json generate = nullptr;
  if (spec.generate) {
    generate = json::object();
    for (const auto& [name, member] : kIntOptions) generate[name] = (*spec.generate).*member;
    for (const auto& [name, member] : kDoubleOptions) generate[name] = number((*spec.generate).*member);
  }
  return {{"methods", methods},
          {"time_limit", number(spec.time_limit)},
          {"external", {{"wall_seconds", number(spec.external.wall_seconds)}, {"memory_bytes", spec.external.memory_bytes}}},
          {"seed", spec.seed},
          {"count", spec.count},
          {"generate", generate},
          {"files", spec.files}};
}

json row_to_json(const StudyRow& r) {
  const MethodRun& run = r.run;
  return {{"instance", r.instance},
          {"seed", r.seed},
          {"method", r.method},
          {"outcome", to_string(r.outcome)},
          {"optimum", optional_number(r.optimum)},
          {"lower_bound", optional_number(r.lower_bound)},
          {"gap", optional_number(r.gap)},
          {"gap_at_most", optional_number(r.gap_at_most)},
          {"tie", r.tie},
          {"rescued", r.rescued},
          {"detail", r.detail},
          {"run",
           {{"end", to_string(run.end)},
            {"proven", run.proven},
            {"cost", number(run.cost)},
            {"lower_bound", number(run.lower_bound)},
            {"reason", run.reason},
            {"explanation", run.explanation},
            {"uses_indirect", run.uses_indirect},
            {"seconds", number(run.seconds)}}}};
}

// ---- reading: strict, by JSON pointer; a Bad is caught in parse_shard ----

struct Bad {
  std::string pointer;
  std::string message;
};

std::string type_name(const json& j) { return j.type_name(); }

/// `j` is an object with exactly `keys`.
void expect_object(const json& j, const std::string& ptr, std::initializer_list<const char*> keys) {
  if (!j.is_object()) throw Bad{ptr, "expected an object, got " + type_name(j)};
  for (const char* key : keys) {
    if (!j.contains(key)) throw Bad{ptr + "/" + key, "missing"};
  }
  for (const auto& [key, value] : j.items()) {
    if (std::find_if(keys.begin(), keys.end(), [&](const char* k) { return key == k; }) == keys.end()) {
      throw Bad{ptr + "/" + io::pointer_token(key), "unknown field"};
    }
  }
}

std::string get_string(const json& j, const std::string& ptr) {
  if (!j.is_string()) throw Bad{ptr, "expected a string, got " + type_name(j)};
  return j.get<std::string>();
}

bool get_bool(const json& j, const std::string& ptr) {
  if (!j.is_boolean()) throw Bad{ptr, "expected true or false, got " + type_name(j)};
  return j.get<bool>();
}

std::uint64_t get_unsigned(const json& j, const std::string& ptr, std::uint64_t max = std::numeric_limits<std::uint64_t>::max()) {
  if (!j.is_number_unsigned() || j.get<std::uint64_t>() > max) {
    throw Bad{ptr, fmt::format("expected an integer in [0, {}], got {}", max, j.dump())};
  }
  return j.get<std::uint64_t>();
}

int get_int(const json& j, const std::string& ptr, int min, int max) {
  if (!j.is_number_integer() || j.get<std::int64_t>() < min || j.get<std::int64_t>() > max) {
    throw Bad{ptr, fmt::format("expected an integer in [{}, {}], got {}", min, max, j.dump())};
  }
  return j.get<int>();
}

double get_double(const json& j, const std::string& ptr) {
  if (j.is_number()) return j.get<double>();
  if (j == "inf") return std::numeric_limits<double>::infinity();
  if (j == "-inf") return -std::numeric_limits<double>::infinity();
  if (j == "nan") return std::numeric_limits<double>::quiet_NaN();
  throw Bad{ptr, "expected a number, \"inf\", \"-inf\" or \"nan\", got " + j.dump()};
}

std::optional<double> get_optional_double(const json& j, const std::string& ptr) {
  if (j.is_null()) return std::nullopt;
  return get_double(j, ptr);
}

const json& get_array(const json& j, const std::string& ptr) {
  if (!j.is_array()) throw Bad{ptr, "expected an array, got " + type_name(j)};
  return j;
}

template <typename Enum, std::size_t N>
Enum get_enum(const json& j, const std::string& ptr, const Enum (&values)[N]) {
  const std::string text = get_string(j, ptr);
  std::string names;
  for (const Enum v : values) {
    if (to_string(v) == text) return v;
    names += (names.empty() ? "" : ", ") + to_string(v);
  }
  throw Bad{ptr, fmt::format("expected one of {}, got \"{}\"", names, text)};
}

MethodSpec read_method(const json& j, const std::string& ptr) {
  expect_object(j, ptr, {"name", "kind", "command"});
  const std::string name = get_string(j["name"], ptr + "/name");
  const std::string kind = get_string(j["kind"], ptr + "/kind");
  const std::string command = get_string(j["command"], ptr + "/command");
  if (kind == "heuristic" || kind == "exact") {
    const std::optional<MethodSpec> spec = parse_builtin_method(name);
    if (!spec || to_string(spec->kind) != kind) throw Bad{ptr + "/name", fmt::format("\"{}\" is no {} method", name, kind)};
    if (!command.empty()) throw Bad{ptr + "/command", "a built-in method has no command"};
    return *spec;
  }
  if (kind == "external") {
    const ExternalParse parsed = parse_external_method(name + "=cmd:" + command);
    if (!parsed.ok()) throw Bad{ptr, parsed.error};
    return parsed.spec;
  }
  if (kind == "callback") {
    // A function of the process that ran the shard (a Python callable): kept
    // by name, to be compared and named; it cannot be run from here.
    if (!command.empty()) throw Bad{ptr + "/command", "a callback method has no command"};
    CallbackMethod made = callback_method(name, [](const model::Instance&, const RunOptions&) { return CallbackRun{}; });
    if (!made.ok()) throw Bad{ptr + "/name", made.error};
    made.spec.allocator = nullptr;
    return made.spec;
  }
  throw Bad{ptr + "/kind", fmt::format("expected heuristic, exact, external or callback, got \"{}\"", kind)};
}

StudySpec read_spec(const json& j, const std::string& ptr) {
  expect_object(j, ptr, {"methods", "time_limit", "external", "seed", "count", "generate", "files"});
  StudySpec spec;
  const json& methods = get_array(j["methods"], ptr + "/methods");
  for (std::size_t k = 0; k < methods.size(); ++k) spec.methods.push_back(read_method(methods[k], fmt::format("{}/methods/{}", ptr, k)));
  if (spec.methods.empty() || spec.methods.back().kind != MethodKind::Exact) {
    throw Bad{ptr + "/methods", "expected the study's methods, the exact solver last"};
  }
  for (std::size_t k = 0; k < spec.methods.size(); ++k) {
    for (std::size_t i = 0; i < k; ++i) {
      if (spec.methods[i].name == spec.methods[k].name) {
        throw Bad{fmt::format("{}/methods/{}/name", ptr, k), fmt::format("method \"{}\" is given twice", spec.methods[k].name)};
      }
    }
  }
  spec.time_limit = get_double(j["time_limit"], ptr + "/time_limit");
  if (!(spec.time_limit >= 0.0) || !std::isfinite(spec.time_limit)) throw Bad{ptr + "/time_limit", "expected a number >= 0"};
  expect_object(j["external"], ptr + "/external", {"wall_seconds", "memory_bytes"});
  spec.external.wall_seconds = get_double(j["external"]["wall_seconds"], ptr + "/external/wall_seconds");
  if (!(spec.external.wall_seconds >= 0.0) || !std::isfinite(spec.external.wall_seconds)) {
    throw Bad{ptr + "/external/wall_seconds", "expected a number >= 0"};
  }
  spec.external.memory_bytes = get_unsigned(j["external"]["memory_bytes"], ptr + "/external/memory_bytes");
  spec.seed = get_unsigned(j["seed"], ptr + "/seed");
  spec.count = get_unsigned(j["count"], ptr + "/count", static_cast<std::uint64_t>(kMaxStudyInstances));
  const json& files = get_array(j["files"], ptr + "/files");
  for (std::size_t k = 0; k < files.size(); ++k) spec.files.push_back(get_string(files[k], fmt::format("{}/files/{}", ptr, k)));
  const json& generate = j["generate"];
  if (!generate.is_null()) {
    std::vector<const char*> keys;
    for (const auto& [name, member] : kIntOptions) keys.push_back(name);
    for (const auto& [name, member] : kDoubleOptions) keys.push_back(name);
    if (!generate.is_object()) throw Bad{ptr + "/generate", "expected an object or null, got " + type_name(generate)};
    G g;
    g.seed = spec.seed;
    for (const auto& [name, member] : kIntOptions) {
      const std::string at = ptr + "/generate/" + name;
      if (!generate.contains(name)) throw Bad{at, "missing"};
      g.*member = get_int(generate[name], at, std::numeric_limits<int>::min(), std::numeric_limits<int>::max());
    }
    for (const auto& [name, member] : kDoubleOptions) {
      const std::string at = ptr + "/generate/" + name;
      if (!generate.contains(name)) throw Bad{at, "missing"};
      g.*member = get_double(generate[name], at);
    }
    for (const auto& [key, value] : generate.items()) {
      if (std::find_if(keys.begin(), keys.end(), [&](const char* k) { return key == k; }) == keys.end()) {
        throw Bad{ptr + "/generate/" + io::pointer_token(key), "unknown field"};
      }
    }
    if (const std::string bad = model::check_options(g); !bad.empty()) throw Bad{ptr + "/generate", bad};
    if (!spec.files.empty()) throw Bad{ptr + "/files", "a generated study has no files"};
    spec.generate = g;
  } else if (spec.files.size() != spec.count) {
    throw Bad{ptr + "/count", fmt::format("expected the number of files, {}", spec.files.size())};
  }
  return spec;
}

StudyRow read_row(const json& j, const std::string& ptr) {
  expect_object(j, ptr,
                {"instance", "seed", "method", "outcome", "optimum", "lower_bound", "gap", "gap_at_most", "tie", "rescued", "detail", "run"});
  StudyRow r;
  r.instance = get_string(j["instance"], ptr + "/instance");
  r.seed = get_unsigned(j["seed"], ptr + "/seed");
  r.method = get_string(j["method"], ptr + "/method");
  r.outcome = get_enum(j["outcome"], ptr + "/outcome", kOutcomes);
  r.optimum = get_optional_double(j["optimum"], ptr + "/optimum");
  r.lower_bound = get_optional_double(j["lower_bound"], ptr + "/lower_bound");
  r.gap = get_optional_double(j["gap"], ptr + "/gap");
  r.gap_at_most = get_optional_double(j["gap_at_most"], ptr + "/gap_at_most");
  r.tie = get_bool(j["tie"], ptr + "/tie");
  r.rescued = get_bool(j["rescued"], ptr + "/rescued");
  r.detail = get_string(j["detail"], ptr + "/detail");
  const std::string rp = ptr + "/run";
  const json& run = j["run"];
  expect_object(run, rp, {"end", "proven", "cost", "lower_bound", "reason", "explanation", "uses_indirect", "seconds"});
  r.run.end = get_enum(run["end"], rp + "/end", kRunEnds);
  r.run.proven = get_bool(run["proven"], rp + "/proven");
  r.run.cost = get_double(run["cost"], rp + "/cost");
  r.run.lower_bound = get_double(run["lower_bound"], rp + "/lower_bound");
  r.run.reason = get_string(run["reason"], rp + "/reason");
  r.run.explanation = get_string(run["explanation"], rp + "/explanation");
  r.run.uses_indirect = get_bool(run["uses_indirect"], rp + "/uses_indirect");
  r.run.seconds = get_double(run["seconds"], rp + "/seconds");
  return r;
}

/// The shard of `doc`; its rows are `packed` when given (then the
/// document's own rows must be empty: parse_packed_shard).
StudyShard read_shard(const json& doc, std::vector<StudyRow>* packed = nullptr) {
  expect_object(doc, "", {"format", "version", "shard", "spec", "result"});
  if (get_string(doc["format"], "/format") != kFormat) {
    throw Bad{"/format", fmt::format("expected \"{}\", got {}", kFormat, doc["format"].dump())};
  }
  if (!doc["version"].is_number_integer() || doc["version"].get<std::int64_t>() != kVersion) {
    throw Bad{"/version", fmt::format("expected {} (this coba reads version {} only), got {}", kVersion, kVersion, doc["version"].dump())};
  }
  StudyShard s;
  const json& place = doc["shard"];
  expect_object(place, "/shard", {"index", "of", "first", "last"});
  s.of = get_int(place["of"], "/shard/of", 1, kMaxShards);
  s.index = get_int(place["index"], "/shard/index", 1, s.of);
  s.spec = read_spec(doc["spec"], "/spec");
  s.range.first = get_unsigned(place["first"], "/shard/first");
  s.range.last = get_unsigned(place["last"], "/shard/last");
  const ShardRange expected = shard_range(s.spec.count, s.index, s.of);
  if (s.range != expected) {
    throw Bad{"/shard", fmt::format("shard {} of {} of {} instances is [{}, {}), not [{}, {})", s.index, s.of, s.spec.count,
                                    expected.first, expected.last, s.range.first, s.range.last)};
  }

  const json& result = doc["result"];
  expect_object(result, "/result", {"instances", "exact_optimal", "exact_unallocatable", "exact_limit", "unreadable", "rows"});
  StudyResult& out = s.result;
  const int size = static_cast<int>(s.range.last - s.range.first);
  out.instances = get_int(result["instances"], "/result/instances", 0, size);
  out.exact_optimal = get_int(result["exact_optimal"], "/result/exact_optimal", 0, out.instances);
  out.exact_unallocatable = get_int(result["exact_unallocatable"], "/result/exact_unallocatable", 0, out.instances);
  out.exact_limit = get_int(result["exact_limit"], "/result/exact_limit", 0, out.instances);
  const json& unreadable = get_array(result["unreadable"], "/result/unreadable");
  for (std::size_t k = 0; k < unreadable.size(); ++k) out.unreadable.push_back(get_string(unreadable[k], fmt::format("/result/unreadable/{}", k)));
  if (static_cast<std::size_t>(out.instances) + out.unreadable.size() != static_cast<std::size_t>(size)) {
    throw Bad{"/result", fmt::format("{} instances and {} unreadable, but the shard has {} instances", out.instances,
                                     out.unreadable.size(), size)};
  }
  const json& rows = get_array(result["rows"], "/result/rows");
  if (packed != nullptr && !rows.empty()) throw Bad{"/result/rows", "a packed shard keeps its rows apart"};
  const std::size_t count = packed != nullptr ? packed->size() : rows.size();
  const std::size_t methods = s.spec.methods.size();
  if (count != static_cast<std::size_t>(out.instances) * methods) {
    throw Bad{"/result/rows", fmt::format("expected {} rows ({} instances × {} methods), got {}", out.instances * methods,
                                          out.instances, methods, count)};
  }
  for (std::size_t k = 0; k < count; ++k) {
    const std::string ptr = fmt::format("/result/rows/{}", k);
    StudyRow row = packed != nullptr ? std::move((*packed)[k]) : read_row(rows[k], ptr);
    const MethodSpec& method = s.spec.methods[k % methods];
    if (row.method != method.name) throw Bad{ptr + "/method", fmt::format("expected \"{}\" (rows go by instance, then method)", method.name)};
    if (is_misbehaviour(row.outcome)) out.misbehaviours.push_back({StudyInstance{row.instance, row.seed, {}}, method, row.outcome, row.detail});
    out.rows.push_back(std::move(row));
  }
  return s;
}

}  // namespace

ShardRange shard_range(std::size_t count, int index, int of) {
  const auto n = static_cast<std::size_t>(std::max(of, 1));
  const auto k = static_cast<std::size_t>(std::clamp(index, 1, std::max(of, 1)) - 1);
  const std::size_t base = count / n, extra = count % n;
  const std::size_t first = k * base + std::min(k, extra);
  return {first, first + base + (k < extra ? 1 : 0)};
}

ShardArgument parse_shard_argument(const std::string& text) {
  ShardArgument out;
  const std::size_t slash = text.find('/');
  const auto number = [](std::string_view digits, int& value) {
    if (digits.empty() || digits.size() > 7 || digits.find_first_not_of("0123456789") != std::string_view::npos) return false;
    std::from_chars(digits.data(), digits.data() + digits.size(), value);
    return true;
  };
  const std::string_view all(text);
  if (slash == std::string::npos || !number(all.substr(0, slash), out.index) || !number(all.substr(slash + 1), out.of) ||
      out.index < 1 || out.index > out.of || out.of > kMaxShards) {
    out.error = fmt::format("expected K/N, shard K of N with 1 <= K <= N <= {} (3/8), got \"{}\"", kMaxShards, text);
  }
  return out;
}

bool same_spec(const StudySpec& a, const StudySpec& b) { return spec_to_json(a) == spec_to_json(b); }

StudyShard run_shard(const StudySpec& spec, int index, int of, const InstanceSource& source, const StudyOptions& options) {
  StudyShard shard{index, of, shard_range(spec.count, index, of), spec, {}};
  const std::size_t first = shard.range.first;
  shard.result = run_study(shard.range.last - first, [&](std::size_t k) { return source(first + k); }, options);
  return shard;
}

json shard_to_json(const StudyShard& shard) {
  json rows = json::array();
  for (const StudyRow& r : shard.result.rows) rows.push_back(row_to_json(r));
  const StudyResult& r = shard.result;
  return {{"format", kFormat},
          {"version", kVersion},
          {"shard", {{"index", shard.index}, {"of", shard.of}, {"first", shard.range.first}, {"last", shard.range.last}}},
          {"spec", spec_to_json(shard.spec)},
          {"result",
           {{"instances", r.instances},
            {"exact_optimal", r.exact_optimal},
            {"exact_unallocatable", r.exact_unallocatable},
            {"exact_limit", r.exact_limit},
            {"unreadable", r.unreadable},
            {"rows", rows}}}};
}

namespace {

/// The shard of the JSON `text` (its rows `packed` when given), or the
/// error naming `source` and the place.
ShardRead read_text(const std::string& text, const std::string& source, std::vector<StudyRow>* packed) {
  ShardRead out;
  json doc;
  io::InputError error;
  if (!io::parse_json(text, doc, error)) {
    error.source = source;
    out.error = error.describe();
    return out;
  }
  try {
    out.shard = read_shard(doc, packed);
  } catch (const Bad& bad) {
    out.error = io::InputError{source, 0, bad.pointer.empty() ? "/" : bad.pointer, bad.message}.describe();
  } catch (const json::exception& e) {  // not expected: every access above is checked first
    out.error = fmt::format("{}: {}", source, e.what());
  }
  return out;
}

}  // namespace

ShardRead parse_shard(const std::string& text, const std::string& source) { return read_text(text, source, nullptr); }

std::string shard_to_packed(const StudyShard& shard) {
  StudyShard header{shard.index, shard.of, shard.range, shard.spec, {}};
  header.result.instances = shard.result.instances;
  header.result.exact_optimal = shard.result.exact_optimal;
  header.result.exact_unallocatable = shard.result.exact_unallocatable;
  header.result.exact_limit = shard.result.exact_limit;
  header.result.unreadable = shard.result.unreadable;
  const std::string text = shard_to_json(header).dump();
  std::string out(kPackedMagic);
  out += std::to_string(text.size()) + "\n" + text;
  out += detail::pack_rows(shard.result.rows);
  return out;
}

ShardRead parse_packed_shard(std::string_view bytes, const std::string& source) {
  ShardRead out;
  const auto fail = [&](const std::string& what) {
    out.error = fmt::format("{}: not a packed coba-gap-shard: {}", source, what);
    return out;
  };
  if (!bytes.starts_with(kPackedMagic)) return fail("it does not start with \"" + std::string(kPackedMagic.substr(0, kPackedMagic.size() - 1)) + "\"");
  bytes.remove_prefix(kPackedMagic.size());
  const std::size_t end = bytes.find('\n');
  std::size_t length = 0;
  const auto [ptr, ec] = std::from_chars(bytes.data(), bytes.data() + std::min(end, bytes.size()), length);
  if (end == std::string_view::npos || ec != std::errc() || ptr != bytes.data() + end || length > bytes.size() - end - 1) {
    return fail("the header's length is missing or too large");
  }
  const std::string header(bytes.substr(end + 1, length));
  std::string error;
  std::optional<std::vector<StudyRow>> rows = detail::unpack_rows(bytes.substr(end + 1 + length), error);
  if (!rows) return fail(error);
  return read_text(header, source, &*rows);
}

MergedStudy merge_shards(std::vector<StudyShard> shards, const std::vector<std::string>& sources) {
  MergedStudy out;
  const auto name = [&](std::size_t k) { return k < sources.size() ? sources[k] : fmt::format("shard #{}", k + 1); };
  if (shards.empty()) {
    out.error = "no shard given";
    return out;
  }
  const json first_spec = spec_to_json(shards[0].spec);
  std::map<int, std::size_t> by_index;  // shard index → position in `shards`
  for (std::size_t k = 0; k < shards.size(); ++k) {
    const StudyShard& s = shards[k];
    if (s.of != shards[0].of) {
      out.error = fmt::format("{} is shard {} of {}, but {} is shard {} of {}: not shards of one split", name(k), s.index, s.of, name(0),
                              shards[0].index, shards[0].of);
      return out;
    }
    if (const json spec = spec_to_json(s.spec); spec != first_spec) {
      const json patch = json::diff(first_spec, spec);
      out.error = fmt::format("{} and {} are shards of different studies (their spec differs at {})", name(0), name(k),
                              patch.empty() ? std::string("/") : "/spec" + patch[0].value("path", std::string()));
      return out;
    }
    if (s.range != shard_range(s.spec.count, s.index, s.of)) {
      out.error = fmt::format("{}: shard {} of {} does not hold instances [{}, {})", name(k), s.index, s.of,
                              shard_range(s.spec.count, s.index, s.of).first, shard_range(s.spec.count, s.index, s.of).last);
      return out;
    }
    if (const auto [at, inserted] = by_index.emplace(s.index, k); !inserted) {
      out.error = fmt::format("shard {} of {} is given twice: {} and {}", s.index, s.of, name(at->second), name(k));
      return out;
    }
  }
  const int of = shards[0].of;
  std::string missing;
  for (int i = 1; i <= of; ++i) {
    if (!by_index.contains(i)) missing += (missing.empty() ? "" : ", ") + std::to_string(i);
  }
  if (!missing.empty()) {
    out.error = fmt::format("shards {} of {} are missing (given: {} file{})", missing, of, shards.size(), shards.size() == 1 ? "" : "s");
    if (missing.find(',') == std::string::npos) out.error = fmt::format("shard {} of {} is missing", missing, of);
    return out;
  }
  out.spec = shards[0].spec;
  StudyResult& r = out.result;
  for (const auto& [index, k] : by_index) {
    StudyResult& part = shards[k].result;
    r.instances += part.instances;
    r.exact_optimal += part.exact_optimal;
    r.exact_unallocatable += part.exact_unallocatable;
    r.exact_limit += part.exact_limit;
    std::move(part.rows.begin(), part.rows.end(), std::back_inserter(r.rows));
    std::move(part.unreadable.begin(), part.unreadable.end(), std::back_inserter(r.unreadable));
    std::move(part.misbehaviours.begin(), part.misbehaviours.end(), std::back_inserter(r.misbehaviours));
  }
  return out;
}

}  // namespace coba::study
