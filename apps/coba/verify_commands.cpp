// coba verify | coba gantt
#include <fmt/format.h>

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "coba/atomic_file.hpp"
#include "coba/commands.hpp"
#include "coba/io/input.hpp"
#include "coba/io/number.hpp"
#include "coba/options.hpp"
#include "coba/model/load.hpp"
#include "coba/verify/check.hpp"
#include "coba/verify/gantt.hpp"
#include "coba/verify/json.hpp"

namespace coba::apps {
namespace {

/// Invariant (checked by run_verify before any work): exactly one of `files`
/// (an instance, then at least one allocation) and `pairs` is given; at most
/// one of `json` and `jsonl`.
struct VerifyOptions {
  std::vector<std::string> files;  ///< INSTANCE ALLOCATION...
  std::string pairs;               ///< --pairs LIST (meaningful when pairs_given)
  bool pairs_given = false;
  double epsilon = verify::CheckOptions{}.epsilon;
  bool json = false;
  bool jsonl = false;
};

struct GanttOptions {
  std::string instance;
  std::string allocation;
  std::string output;
  double epsilon = verify::CheckOptions{}.epsilon;
};

/// Prints `message` on standard error after what standard output holds so
/// far, so that the two stay in order when they go to one place.
void complain(const std::string& message) {
  std::fflush(stdout);
  std::cerr << "coba: " << message << '\n';
}

/// Loads an instance; when it cannot be used, reports why on standard error
/// (every problem of a meaningless one) and returns the reason in one line.
std::string load_usable_instance(const std::string& path, model::Instance& instance) {
  model::LoadResult loaded = model::load_instance(path);
  if (!loaded.error.message.empty()) {
    complain(loaded.error.describe());
    return loaded.error.describe();
  }
  if (!loaded.problems.empty()) {
    std::string headline = fmt::format("{}: instance is not meaningful: {} problem{}", io::source_name(path), loaded.problems.size(),
                                       loaded.problems.size() == 1 ? "" : "s");
    complain(headline);
    for (const model::Problem& p : loaded.problems) std::cerr << "  " << p.describe() << '\n';
    for (std::size_t k = 0; k < loaded.problems.size(); ++k) headline += (k == 0 ? ": " : "; ") + loaded.problems[k].describe();
    return headline;
  }
  instance = std::move(loaded.instance);
  return {};
}

/// The instance and allocation, both readable and the instance meaningful.
struct Inputs {
  model::Instance instance;
  model::Allocation allocation;
};

/// Loads both files; on failure reports why (exit 2) and returns nothing.
std::optional<Inputs> load_inputs(const std::string& instance_path, const std::string& allocation_path) {
  Inputs inputs;
  if (!load_usable_instance(instance_path, inputs.instance).empty()) return std::nullopt;
  model::AllocationRead read = model::read_allocation_file(allocation_path);
  if (!read.ok()) {
    complain(read.error.describe());
    return std::nullopt;
  }
  inputs.allocation = std::move(read.allocation);
  return inputs;
}

// --- the pairs list (--pairs LIST) ---

/// One allocation to check against one instance.
struct Pair {
  std::string instance;
  std::string allocation;
};

/// What a pairs list holds. Invariant: each error names the list (and the
/// line, for a malformed one); a malformed line gives an error and no pair.
struct PairsList {
  std::vector<Pair> pairs;
  std::vector<std::string> errors;
};

bool blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }

/// Splits one line into paths: white space separates them; a path in double
/// quotes may hold white space (inside the quotes, \" is a quote and \\ a
/// backslash). An error text, or empty.
std::string split_paths(std::string_view line, std::vector<std::string>& paths) {
  std::size_t k = 0;
  while (true) {
    while (k < line.size() && blank(line[k])) ++k;
    if (k == line.size()) return {};
    std::string path;
    if (line[k] == '"') {
      for (++k; k < line.size() && line[k] != '"'; ++k) {
        if (line[k] == '\\' && k + 1 < line.size() && (line[k + 1] == '"' || line[k + 1] == '\\')) ++k;
        path += line[k];
      }
      if (k == line.size()) return "expected a closing \" after the quoted path";
      if (++k < line.size() && !blank(line[k])) return "expected white space after the quoted path";
      if (path.empty()) return "expected a path, got \"\"";
    } else {
      for (; k < line.size() && !blank(line[k]); ++k) {
        if (line[k] == '"') return "expected a path without \" inside it (quote the whole path)";
        path += line[k];
      }
    }
    paths.push_back(std::move(path));
  }
}

/// Reads the pairs of `list` (`-`: standard input). Blank lines and lines
/// whose first non-blank character is `#` are skipped; paths are taken as
/// written (relative ones from the current directory).
PairsList read_pairs(const std::string& list) {
  PairsList out;
  const io::InputText text = io::read_input(list, io::Expect::Text);
  if (!text.ok()) {
    out.errors.push_back(text.error.describe());
    return out;
  }
  const std::string_view all(text.text);
  int number = 0;
  for (std::size_t begin = 0; begin < all.size();) {
    const std::size_t end = std::min(all.find('\n', begin), all.size());
    const std::string_view line = all.substr(begin, end - begin);
    begin = end + 1;
    ++number;
    const std::size_t first = line.find_first_not_of(" \t\r\f\v");
    if (first == std::string_view::npos || line[first] == '#') continue;
    std::vector<std::string> paths;
    std::string error = split_paths(line, paths);
    if (error.empty() && paths.size() != 2) error = fmt::format("expected two paths: INSTANCE ALLOCATION, got {}", paths.size());
    if (!error.empty()) {
      out.errors.push_back(io::InputError{io::source_name(list), number, "", error}.describe());
      continue;
    }
    out.pairs.push_back({std::move(paths[0]), std::move(paths[1])});
  }
  return out;
}

// --- checking many allocations ---

/// The counts of a batch. Invariant: valid + invalid + unreadable is the
/// number of allocations named; list_errors counts what the pairs list could
/// not say (a malformed line, the list itself unreadable).
struct Tally {
  std::size_t valid = 0;
  std::size_t invalid = 0;
  std::size_t unreadable = 0;
  std::size_t list_errors = 0;
  [[nodiscard]] std::size_t allocations() const { return valid + invalid + unreadable; }
  [[nodiscard]] int exit_code() const {
    if (unreadable > 0 || list_errors > 0) return kExitBadInput;
    return invalid > 0 ? kExitNegative : kExitOk;
  }
  [[nodiscard]] nlohmann::ordered_json json() const {
    return {{"allocations", allocations()}, {"valid", valid}, {"invalid", invalid}, {"unreadable", unreadable}};
  }
};

/// Instances read once each, kept while a later pair still names them.
class InstanceCache {
 public:
  explicit InstanceCache(const std::vector<Pair>& pairs) {
    for (const Pair& p : pairs) ++uses_[p.instance];
  }
  /// The instance at `path`, or (`error` set) why it cannot be used.
  struct Entry {
    model::Instance instance;
    std::string error;
  };
  const Entry& get(const std::string& path) {
    auto found = loaded_.find(path);
    if (found == loaded_.end()) {
      found = loaded_.emplace(path, Entry{}).first;
      found->second.error = load_usable_instance(path, found->second.instance);
    }
    return found->second;
  }
  /// Forgets the instance at `path` after its last pair.
  void done(const std::string& path) {
    if (--uses_[path] == 0) loaded_.erase(path);
  }

 private:
  std::map<std::string, std::size_t> uses_;
  std::map<std::string, Entry> loaded_;
};

/// The lines `coba verify` has always printed for one checked allocation.
void print_report(const std::string& allocation, const model::Allocation& a, const verify::Report& report, double epsilon) {
  for (const verify::Violation& v : report.violations) fmt::print("{}\n", v.describe());
  const std::string cost = report.computed_total_cost ? fmt::format("total cost {}", io::human_number(*report.computed_total_cost, epsilon))
                                                      : std::string("total cost unknown");
  const std::string awards = io::count_of(static_cast<long long>(a.awards.size()), "award", "awards");
  if (report.valid()) {
    fmt::print("{}: valid ({}, {})\n", io::source_name(allocation), awards, cost);
  } else {
    fmt::print("{}: INVALID: {} ({}, {})\n", io::source_name(allocation),
               io::count_of(static_cast<long long>(report.violations.size()), "violation", "violations"), awards, cost);
  }
}

/// A usage error (exit 2) in the options' combination, or empty.
std::string usage_error(const VerifyOptions& opt) {
  if (opt.json && opt.jsonl) return "--json and --jsonl cannot be used together: choose one";
  if (opt.pairs_given && !opt.files.empty()) return "give either INSTANCE ALLOCATION... or --pairs LIST, not both";
  if (!opt.pairs_given && opt.files.size() < 2) {
    return fmt::format("expected INSTANCE ALLOCATION... (an instance and at least one allocation) or --pairs LIST, got {} file{}",
                       opt.files.size(), opt.files.size() == 1 ? "" : "s");
  }
  return {};
}

int run_verify(const VerifyOptions& opt) {
  if (const std::string usage = usage_error(opt); !usage.empty()) {
    std::cerr << "coba verify: " << usage << " (coba verify --help)\n";
    return kExitBadInput;
  }
  PairsList list;
  std::vector<std::string> inputs;  // each read once: the list, each instance, each allocation
  if (opt.pairs_given) {
    list = read_pairs(opt.pairs);
    inputs.push_back(opt.pairs);
  } else {
    for (std::size_t k = 1; k < opt.files.size(); ++k) list.pairs.push_back({opt.files[0], opt.files[k]});
  }
  std::set<std::string> instances;
  for (const Pair& p : list.pairs) {
    if (instances.insert(p.instance).second) inputs.push_back(p.instance);
    inputs.push_back(p.allocation);
  }
  if (const std::string conflict = output_conflict(inputs, {}); !conflict.empty()) {
    complain(conflict);
    return kExitBadInput;
  }
  for (const std::string& e : list.errors) complain(e);

  Tally tally;
  tally.list_errors = list.errors.size();
  nlohmann::ordered_json results = nlohmann::ordered_json::array();
  InstanceCache cache(list.pairs);
  for (const Pair& p : list.pairs) {
    nlohmann::ordered_json result = {{"instance", io::source_name(p.instance)}, {"allocation", io::source_name(p.allocation)}};
    const InstanceCache::Entry& instance = cache.get(p.instance);
    std::string error = instance.error;
    if (!error.empty()) {
      complain(fmt::format("{}: not checked: its instance {} cannot be used", io::source_name(p.allocation), io::source_name(p.instance)));
    }
    model::AllocationRead read;
    if (error.empty()) {
      read = model::read_allocation_file(p.allocation);
      if (!read.ok()) {
        error = read.error.describe();
        complain(error);
      }
    }
    if (!error.empty()) {
      ++tally.unreadable;
      result["status"] = "unreadable";
      result["error"] = error;
    } else {
      const verify::Report report = verify::check_allocation(instance.instance, read.allocation, {opt.epsilon});
      ++(report.valid() ? tally.valid : tally.invalid);
      if (!opt.json && !opt.jsonl) print_report(p.allocation, read.allocation, report, opt.epsilon);
      result["status"] = report.valid() ? "valid" : "invalid";
      nlohmann::ordered_json fields = verify::report_json(report);
      for (auto it = fields.begin(); it != fields.end(); ++it) result[it.key()] = std::move(it.value());
    }
    cache.done(p.instance);
    if (opt.jsonl) {
      fmt::print("{}\n", result.dump());
      std::fflush(stdout);
    } else if (opt.json) {
      results.push_back(std::move(result));
    }
  }

  nlohmann::ordered_json errors = nlohmann::ordered_json::array();
  for (const std::string& e : list.errors) errors.push_back(e);
  if (opt.json) {
    const nlohmann::ordered_json doc = {{"format", "coba-verify-report 1"},
                                        {"epsilon", opt.epsilon},
                                        {"results", std::move(results)},
                                        {"errors", std::move(errors)},
                                        {"summary", tally.json()}};
    fmt::print("{}\n", doc.dump(2));
  } else if (opt.jsonl) {
    fmt::print("{}\n", nlohmann::ordered_json{{"summary", tally.json()}, {"errors", std::move(errors)}}.dump());
  } else if (tally.allocations() != 1) {  // several, or none (an empty or unreadable list)
    fmt::print("coba verify: {} allocations: {} valid, {} invalid, {} unreadable\n", tally.allocations(), tally.valid, tally.invalid,
               tally.unreadable);
  }
  return tally.exit_code();
}

int run_gantt(const GanttOptions& opt) {
  OpenedOutputs outputs = open_outputs({opt.instance, opt.allocation}, {opt.output});
  if (!outputs.ok()) {
    std::cerr << "coba: " << outputs.error << '\n';
    return kExitBadInput;
  }
  const std::optional<Inputs> inputs = load_inputs(opt.instance, opt.allocation);
  if (!inputs) return kExitBadInput;
  const verify::Report report = verify::check_allocation(inputs->instance, inputs->allocation, {opt.epsilon});
  if (!finish_output(*outputs.files[0], [&](std::ostream& o) {
        o << verify::render_gantt_svg(inputs->instance, inputs->allocation, report);
      })) {
    return kExitBadInput;
  }
  // The chart shows an invalid allocation as well: that is not a failure of this command.
  fmt::print("{}: {} ({})\n", opt.output, report.valid() ? "valid" : "INVALID",
             report.valid() ? "no violations" : fmt::format("{} violations drawn", report.violations.size()));
  return kExitOk;
}

CLI::Option* add_epsilon(CLI::App* cmd, double& epsilon) {
  return cmd->add_option("--epsilon", epsilon,
                         "Tolerance of every comparison (a <= b means a <= b + epsilon): a number from 0 to 1, for "
                         "rounding, not a slack")
      ->check(between(0, 1))
      ->capture_default_str();
}

}  // namespace

void add_verify_commands(CLI::App& app, int& exit_code) {
  auto vopt = std::make_shared<VerifyOptions>();
  CLI::App* verify_cmd = app.add_subcommand(
      "verify",
      "Check allocations against their instances, every rule; exit 0 all valid, 1 some invalid, 2 some unreadable "
      "(docs/command-line.md)");
  verify_cmd->add_option("files", vopt->files,
                         "INSTANCE ALLOCATION...: an instance file (coba-instance 1) and the allocation files "
                         "(coba-allocation 1) to check against it, each in turn (-: standard input)");
  CLI::Option* pairs = verify_cmd->add_option(
      "--pairs", vopt->pairs,
      "Instead of files: a text file (-: standard input) of INSTANCE ALLOCATION pairs, one pair a line, paths "
      "separated by white space (\"quoted\" when they hold spaces; relative to the current directory); blank "
      "lines and lines starting with # are skipped");
  add_epsilon(verify_cmd, vopt->epsilon);
  verify_cmd->add_flag("--json", vopt->json, "Print one JSON document, coba-verify-report 1, of every result");
  verify_cmd->add_flag("--jsonl", vopt->jsonl, "Print one JSON object a line per allocation, then a summary line");
  verify_cmd->callback([vopt, pairs, &exit_code] {
    vopt->pairs_given = pairs->count() > 0;
    exit_code = run_verify(*vopt);
  });

  auto gopt = std::make_shared<GanttOptions>();
  CLI::App* gantt = app.add_subcommand(
      "gantt", "Draw an allocation as a Gantt chart (SVG), violations in red; exit 0 written, 2 unreadable");
  gantt->add_option("instance", gopt->instance, "Instance file (coba-instance 1; -: standard input)")->required();
  gantt->add_option("allocation", gopt->allocation, "Allocation file (coba-allocation 1; -: standard input)")->required();
  gantt->add_option("-o,--output", gopt->output, "SVG file to write (-: standard output)")->required();
  add_epsilon(gantt, gopt->epsilon);
  gantt->callback([gopt, &exit_code] { exit_code = run_gantt(*gopt); });
}

}  // namespace coba::apps
