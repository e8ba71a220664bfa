// coba gap: the gap study (docs/gap-study.md) — generated instances or the
// user's files, the built-in heuristics and the user's allocators
// (docs/external-allocators.md) against the exact solver. The engine is
// coba::study; this file parses the options and prints.
#include <fmt/format.h>
#include <glob.h>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <set>
#include <sstream>

#include "coba/atomic_file.hpp"
#include "coba/commands.hpp"
#include "coba/gap_report.hpp"
#include "coba/io/input.hpp"
#include "coba/io/number.hpp"
#include "coba/model/generate.hpp"
#include "coba/model/json_io.hpp"
#include "coba/model/load.hpp"
#include "coba/options.hpp"
#include "coba/progress.hpp"
#include "coba/shard_options.hpp"
#include "coba/study/external.hpp"
#include "coba/study/report.hpp"
#include "coba/study/shard.hpp"
#include "coba/study/shrink.hpp"
#include "coba/study/study.hpp"

namespace coba::apps {
namespace {

/// The most instances worked on at once (`--jobs`).
constexpr int kMaxJobs = 256;

struct GapCommandOptions {
  model::GenerateOptions generate;
  int count = 100;
  std::string methods = "coba,greedy,traderbots,cobos";
  std::vector<std::string> external;  ///< NAME=cmd:COMMAND
  std::vector<std::string> instances;  ///< files, folders, globs
  std::string csv;
  std::string plot;
  double time_limit = 0.0;
  double method_time_limit = 60.0;
  std::string method_memory;
  int jobs = 1;
  std::string regress_dir = "gap-failures";
  int shrink_runs = 500;
  double shrink_seconds = 60.0;
  bool progress = false;
  std::string shard;       ///< K/N: run shard K of N only (docs/distributed.md)
  std::string shard_file;  ///< where the shard's result goes, for coba merge
  std::vector<std::string> generator_option_names;  ///< refused with --instances (all but --seed)
};

void draw_progress(std::size_t done, std::size_t total) {
  constexpr std::size_t kWidth = 40;
  const std::size_t filled = total == 0 ? kWidth : done * kWidth / total;
  std::cerr << '\r' << "coba gap [" << std::string(filled, '#') << std::string(kWidth - filled, '.') << "] " << done << '/'
            << total << std::flush;
}

bool has_glob_characters(const std::string& text) { return text.find_first_of("*?[") != std::string::npos; }

/// The files `--instances` names, in order, each once: a folder gives its
/// *.json files (sorted, not recursing), a pattern its matches (sorted).
/// Returns an error text when an argument names nothing.
std::string expand_instance_paths(const std::vector<std::string>& args, std::vector<std::string>& files) {
  std::set<std::string> seen;
  const auto add = [&](const std::string& path) {
    std::error_code ec;
    const std::filesystem::path canonical = std::filesystem::weakly_canonical(path, ec);
    if (seen.insert(ec ? path : canonical.string()).second) files.push_back(path);
  };
  for (const std::string& arg : args) {
    std::error_code ec;
    if (arg == io::kStdinName) return "--instances: standard input cannot hold several instances; give files or folders";
    if (std::filesystem::is_directory(arg, ec)) {
      std::vector<std::string> inside;
      for (const auto& entry : std::filesystem::directory_iterator(arg, ec)) {
        if (entry.path().extension() == ".json" && !entry.is_directory()) inside.push_back(entry.path().string());
      }
      if (ec) return fmt::format("--instances: {}: cannot list the folder: {}", arg, ec.message());
      if (inside.empty()) return fmt::format("--instances: {}: the folder holds no .json file", arg);
      std::sort(inside.begin(), inside.end());
      for (const std::string& f : inside) add(f);
    } else if (std::filesystem::exists(arg, ec) || !has_glob_characters(arg)) {
      add(arg);  // a missing file is reported, like a malformed one, when it is read
    } else {
      glob_t matches{};
      const int rc = ::glob(arg.c_str(), 0, nullptr, &matches);
      std::vector<std::string> found;
      for (std::size_t k = 0; rc == 0 && k < matches.gl_pathc; ++k) found.emplace_back(matches.gl_pathv[k]);
      ::globfree(&matches);
      if (found.empty()) return fmt::format("--instances: {}: no file matches the pattern", arg);
      for (const std::string& f : found) add(f);
    }
  }
  return {};
}

study::InstanceLoad load_study_instance(const std::string& path, std::uint64_t seed) {
  study::InstanceLoad out;
  model::LoadResult loaded = model::load_instance(path);
  if (!loaded.error.message.empty()) {
    out.error = loaded.error.describe();
  } else if (!loaded.problems.empty()) {
    out.error = fmt::format("{}: not a meaningful instance: {}", path, loaded.problems.front().describe());
    if (loaded.problems.size() > 1) out.error += fmt::format(" (and {} more)", loaded.problems.size() - 1);
  } else {
    out.instance = study::StudyInstance{path, seed, std::move(loaded.instance)};
  }
  return out;
}

/// Only [A-Za-z0-9_.-] of `text`, for a file name.
std::string file_token(const std::string& text) {
  std::string out;
  for (const char c : text) {
    const bool keep = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '.' || c == '-';
    out += keep ? c : '_';
  }
  return out;
}

/// The rerun script of a shrunk case: the method on the instance beside it,
/// then `coba verify` on what it returns.
std::string reproduce_script(const study::Misbehaviour& m, const std::string& instance_path, const std::string& allocation_path,
                             const GapCommandOptions& opt) {
  std::string s = "#!/bin/sh\n";
  s += fmt::format("# coba gap: {} on instance {}: {}; the instance beside this script is that one shrunk.\n", m.method.name,
                   m.instance.key, m.what);
  s += "# Reruns the method on the shrunk instance beside this script and checks what it returns\n";
  s += "# (COBA names the coba executable; default: coba on PATH).\n";
  std::error_code ec;
  const std::string cwd = std::filesystem::current_path(ec).string();
  s += fmt::format("cd {} || exit 2\n", study::shell_quote(cwd));
  if (m.method.kind == study::MethodKind::External) {
    // Run as coba runs it: the whole command line by /bin/sh -c, so that a
    // redirection applies to all of it.
    std::string run = "/bin/sh -c " + study::shell_quote(study::expand_command(m.method.command, instance_path, allocation_path));
    run += " < " + (study::names_instance(m.method.command) ? std::string("/dev/null") : study::shell_quote(instance_path));
    if (!study::names_output(m.method.command)) run += " > " + study::shell_quote(allocation_path);
    s += "COBA_SCRATCH=\"$(mktemp -d)\" || exit 2\n";
    s += fmt::format("COBA_SEED={} COBA_INSTANCE={} COBA_TIME_LIMIT={} COBA_SCRATCH=\"$COBA_SCRATCH\" \\\n  {}\n", m.instance.seed,
                     study::shell_quote(m.instance.key), io::human_number(opt.method_time_limit), run);
    s += "status=$?\nrm -rf \"$COBA_SCRATCH\"\n";
    s += fmt::format("if [ $status -ne 0 ]; then echo \"{} exited with status $status\" >&2; exit $status; fi\n", m.method.name);
  } else {
    s += fmt::format("\"${{COBA:-coba}}\" allocate {} --method {} -o {} || exit $?\n", study::shell_quote(instance_path),
                     m.method.name, study::shell_quote(allocation_path));
  }
  s += fmt::format("exec \"${{COBA:-coba}}\" verify {} {}\n", study::shell_quote(instance_path), study::shell_quote(allocation_path));
  return s;
}

/// Shrinks every misbehaviour and writes it under --regress-dir.
void write_regressions(const std::vector<study::Misbehaviour>& found, const study::StudyOptions& study_options,
                       const GapCommandOptions& opt, bool generated) {
  std::error_code ec;
  std::filesystem::create_directories(opt.regress_dir, ec);
  // As the user named it: the scripts cd to the folder the study ran in first.
  const std::filesystem::path folder = opt.regress_dir;
  // Shrunk --jobs at a time: each case reruns the method many times.
  const std::vector<study::Shrunk> shrunk = study::shrink_all(found, study_options, {opt.shrink_runs, opt.shrink_seconds});
  // A file's stem names its cases, with its seed added where two files share a
  // stem (a/instance.json, b/instance.json), so that no case overwrites another.
  const auto key_of = [&](const study::Misbehaviour& m) {
    return generated ? fmt::format("seed{}", m.instance.seed)
                     : file_token(std::filesystem::path(m.instance.key).stem().string());
  };
  std::map<std::string, std::set<std::string>> files_by_name;
  for (const study::Misbehaviour& m : found) files_by_name[file_token(m.method.name) + "-" + key_of(m)].insert(m.instance.key);
  const auto count = [](std::size_t n, const char* one, const char* many) {
    return io::count_of(static_cast<long long>(n), one, many);
  };
  for (std::size_t k = 0; k < found.size(); ++k) {
    const study::Misbehaviour& m = found[k];
    const study::Shrunk& small = shrunk[k];
    std::string stem = file_token(m.method.name) + "-" + key_of(m);
    if (files_by_name[stem].size() > 1) stem += fmt::format("-seed{}", m.instance.seed);
    const std::string instance_path = (folder / (stem + ".json")).string();
    const std::string script_path = (folder / (stem + ".sh")).string();
    const std::string allocation_path = (folder / (stem + ".allocation.json")).string();
    std::ostringstream text;
    model::write_instance(text, small.instance);
    std::string error;
    bool written = write_file_atomically(instance_path, text.str(), error);
    written = written && write_file_atomically(script_path, reproduce_script(m, instance_path, allocation_path, opt), error);
    if (written) {
      std::filesystem::permissions(script_path, std::filesystem::perms::owner_exec | std::filesystem::perms::group_exec,
                                   std::filesystem::perm_options::add, ec);
    }
    const std::string size = fmt::format(
        "{}, {}, {}; {}", count(small.instance.tree.nodes.size(), "node", "nodes"),
        count(small.instance.bids.size(), "bid", "bids"), count(small.instance.robots.size(), "robot", "robots"),
        count(static_cast<std::size_t>(small.runs), "rerun", "reruns"));
    std::cerr << fmt::format("coba gap: BUG: {} on {} {}: {}; shrunk instance ({}{}) {}\n", m.method.name,
                             generated ? "seed" : "instance", m.instance.key,
                             m.what.empty() ? study::to_string(m.outcome) : m.what, size,
                             small.exhausted ? ", budget spent" : "",
                             written ? "written to " + instance_path + " (rerun: sh " + script_path + ")"
                                     : "could not be written: " + error);
  }
}

/// The methods in study order: the built-in ones, the user's, the exact solver last.
std::string parse_methods(const GapCommandOptions& opt, std::vector<study::MethodSpec>& methods) {
  std::stringstream list(opt.methods);
  for (std::string name; std::getline(list, name, ',');) {
    const std::optional<study::MethodSpec> spec = study::parse_builtin_method(name);
    if (!spec || spec->kind != study::MethodKind::Heuristic) {
      return fmt::format("--methods: expected a comma-separated list of coba, greedy, traderbots, cobos, got \"{}\"", name);
    }
    methods.push_back(*spec);
  }
  for (const std::string& text : opt.external) {
    const study::ExternalParse parsed = study::parse_external_method(text);
    if (!parsed.ok()) return "--method: " + parsed.error;
    methods.push_back(parsed.spec);
  }
  if (methods.empty()) return "no method given (--methods or --method)";
  std::set<std::string> names;
  for (const study::MethodSpec& m : methods) {
    if (!names.insert(m.name).second) return fmt::format("method \"{}\" is given twice", m.name);
  }
  methods.push_back(study::exact_method());
  return {};
}

int run_gap(const GapCommandOptions& opt, const CLI::App& cmd) {
  const bool generated = opt.instances.empty();
  if (!generated) {
    for (const std::string& name : opt.generator_option_names) {
      if (cmd.count(name) > 0) {
        std::cerr << "coba gap: " << name << " is a generator option; with --instances the instances are the files\n";
        return kExitBadInput;
      }
    }
    if (cmd.count("--count") > 0) {
      std::cerr << "coba gap: --count is for generated instances; with --instances every file is studied\n";
      return kExitBadInput;
    }
  } else if (const std::string bad = model::check_options(opt.generate); !bad.empty()) {
    std::cerr << "coba gap: " << bad << '\n';
    return kExitBadInput;
  }
  const std::optional<study::ShardArgument> shard_arg = parse_shard_options(opt.shard, opt.shard_file, "coba gap");
  if (!shard_arg) return kExitBadInput;
  study::StudyOptions so;
  if (const std::string bad = parse_methods(opt, so.methods); !bad.empty()) {
    std::cerr << "coba gap: " << bad << '\n';
    return kExitBadInput;
  }
  if (!opt.method_memory.empty()) {
    const std::optional<std::uint64_t> bytes = io::parse_byte_size(opt.method_memory);
    if (!bytes) {
      std::cerr << "coba gap: --method-memory: expected a size in bytes with an optional K, M or G (512M), got \""
                << opt.method_memory << "\"\n";
      return kExitBadInput;
    }
    so.external.memory_bytes = *bytes;
  }
  so.external.wall_seconds = opt.method_time_limit;
  so.time_limit = opt.time_limit;
  so.jobs = opt.jobs;

  std::vector<std::string> files;
  if (!generated) {
    if (const std::string bad = expand_instance_paths(opt.instances, files); !bad.empty()) {
      std::cerr << "coba gap: " << bad << '\n';
      return kExitBadInput;
    }
    if (files.size() > static_cast<std::size_t>(study::kMaxStudyInstances)) {
      std::cerr << fmt::format("coba gap: --instances: {} files, at most {} in one study\n", files.size(),
                               study::kMaxStudyInstances);
      return kExitBadInput;
    }
  }
  // Opened now: an unwritable --csv, --plot or --shard-file fails before the study, not after it.
  OpenedOutputs outputs = open_outputs(files, {opt.csv, opt.plot, opt.shard_file});
  if (!outputs.ok()) {
    std::cerr << "coba gap: " << outputs.error << '\n';
    return kExitBadInput;
  }
  const bool progress = show_progress(opt.progress);
  if (progress) so.progress = draw_progress;

  study::StudySpec spec;
  spec.methods = so.methods;
  spec.time_limit = so.time_limit;
  spec.external = so.external;
  if (generated) spec.generate = opt.generate;
  spec.seed = opt.generate.seed;
  spec.count = generated ? static_cast<std::size_t>(opt.count) : files.size();
  spec.files = files;
  const study::InstanceSource source = [&](std::size_t k) {
    const std::uint64_t seed = opt.generate.seed + static_cast<std::uint64_t>(k);
    if (!generated) return load_study_instance(files[k], seed);
    model::GenerateOptions g = opt.generate;
    g.seed = seed;
    study::InstanceLoad load;
    load.instance = study::StudyInstance{std::to_string(seed), seed, model::generate_instance(g)};
    return load;
  };
  // A shard runs its instances only (instance k still has seed + k); a whole study is shard 1 of 1.
  const study::StudyShard shard = study::run_shard(spec, shard_arg->index, shard_arg->of, source, so);
  const study::StudyResult& result = shard.result;
  if (progress) std::cerr << '\n';
  bool files_ok = report_gap_study(spec, result, {shard.index, shard.of, shard.range}, "coba gap", outputs.files[0].get(),
                                   outputs.files[1].get());
  if (outputs.files[2] != nullptr) {
    files_ok &= finish_output(*outputs.files[2], [&](std::ostream& o) { o << study::shard_to_json(shard).dump() << '\n'; });
  }
  if (!files_ok) return kExitBadInput;
  // Every misbehaviour is a bug (in coba, or in the user's allocator): keep the smallest instance showing it.
  if (!result.misbehaviours.empty()) write_regressions(result.misbehaviours, so, opt, generated);
  if (!result.unreadable.empty()) return kExitBadInput;
  return result.misbehaviours.empty() ? kExitOk : kExitNegative;
}

}  // namespace

bool report_gap_study(const study::StudySpec& spec, const study::StudyResult& result, const GapPart& part, const char* command,
                      AtomicFile* csv, AtomicFile* plot) {
  for (const std::string& e : result.unreadable) std::cerr << command << ": skipped: " << e << '\n';
  const std::vector<study::MethodSummary> summaries = study::summarise(result.rows, spec.methods);
  const std::string exact_line = fmt::format("exact: {} optimal, {} unallocatable, {} stopped by the time limit",
                                             result.exact_optimal, result.exact_unallocatable, result.exact_limit);
  const bool generated = spec.generate.has_value();
  const std::string shard =
      part.whole() ? std::string()
                   : fmt::format(" shard {}/{}, {} {}..{} of {};", part.index, part.of, generated ? "instances" : "files",
                                 part.range.first, part.range.last == 0 ? 0 : part.range.last - 1, spec.count);
  const std::uint64_t first_seed = spec.seed + (part.whole() ? 0 : part.range.first);
  const std::size_t size = part.whole() ? spec.count : part.range.last - part.range.first;
  // The single run's header line: `coba merge` prints it as `coba gap` does.
  if (generated) {
    fmt::print("coba gap:{} {} instances, seeds {}..{}; {}\n", shard, size, first_seed,
               first_seed + static_cast<std::uint64_t>(size) - 1, exact_line);
  } else {
    fmt::print("coba gap:{} {} instances from {} files ({} unreadable); {}\n", shard, result.instances, size,
               result.unreadable.size(), exact_line);
  }
  study::write_table(std::cout, summaries);
  std::cout.flush();
  bool files_ok = true;
  if (csv != nullptr) files_ok &= finish_output(*csv, [&](std::ostream& o) { study::write_csv(o, result.rows); });
  if (plot != nullptr) {
    const std::string title =
        generated ? fmt::format("Optimality gap on {} instances (seed {}, {} with an optimum)", size, first_seed, result.exact_optimal)
                  : fmt::format("Optimality gap on {} instances ({} with an optimum)", result.instances, result.exact_optimal);
    files_ok &= finish_output(*plot, [&](std::ostream& o) { study::write_gap_svg(o, summaries, title); });
  }
  return files_ok;
}

void add_gap_commands(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<GapCommandOptions>();
  CLI::App* cmd = app.add_subcommand(
      "gap", "The gap study: heuristics and your allocators against the exact optimum, on generated instances or your "
             "files (docs/gap-study.md, docs/external-allocators.md); exit 0 done, 1 some method misbehaved (shrunk "
             "instances under --regress-dir), 2 bad input or an unreadable instance");
  const std::size_t before = cmd->get_options().size();
  add_generate_options(*cmd, opt->generate);
  for (std::size_t k = before; k < cmd->get_options().size(); ++k) {
    const std::string name = cmd->get_options()[k]->get_name();
    if (name != "--seed") opt->generator_option_names.push_back(name);
  }
  cmd->add_option("--count", opt->count,
                  fmt::format("Number of generated instances, at most {} (instance k uses seed + k)", study::kMaxStudyInstances))
      ->check(between(1, study::kMaxStudyInstances))
      ->capture_default_str();
  cmd->add_option("--instances", opt->instances,
                  "Study these instance files instead (files, folders of .json files, quoted globs); instance k gets "
                  "COBA_SEED seed + k")
      ->expected(1, -1);
  cmd->add_option("--methods", opt->methods, "Comma-separated heuristics, or \"\" for none (the exact solver always runs)")
      ->capture_default_str();
  cmd->add_option("--method", opt->external,
                  "Your allocator: NAME=cmd:'COMMAND' (repeatable; docs/external-allocators.md)");
  cmd->add_option("--method-time-limit", opt->method_time_limit,
                  "Wall-clock seconds per run of an external method, its process group killed after (0: none)")
      ->check(at_least(0))
      ->capture_default_str();
  cmd->add_option("--method-memory", opt->method_memory, "Address-space limit per run of an external method (512M, 2G)");
  cmd->add_option("--jobs", opt->jobs, fmt::format("Instances worked on at once, at most {} (results do not depend on it)", kMaxJobs))
      ->check(between(1, kMaxJobs))
      ->capture_default_str();
  cmd->add_option("--csv", opt->csv, "Write one row per instance and method");
  cmd->add_option("--plot", opt->plot, "Write the gap distribution per method as SVG (empirical CDF)");
  cmd->add_option("--time-limit", opt->time_limit,
                  "Seconds per exact solve (0: none); a stopped instance keeps its proven lower bound")
      ->check(at_least(0));
  cmd->add_option("--regress-dir", opt->regress_dir, "Folder for shrunk instances a method misbehaves on")
      ->capture_default_str();
  cmd->add_option("--shrink-runs", opt->shrink_runs, "Most reruns of a method to shrink one misbehaviour")
      ->check(between(1, 1000000))
      ->capture_default_str();
  cmd->add_option("--shrink-seconds", opt->shrink_seconds, "Most seconds to shrink one misbehaviour (0: no limit)")
      ->check(at_least(0))
      ->capture_default_str();
  cmd->add_flag("--progress", opt->progress, "Show the progress bar even when stderr is not a terminal");
  cmd->add_option("--shard", opt->shard,
                  "K/N: study only shard K of N of the instances (contiguous, balanced; instance k keeps seed + k), for "
                  "coba merge (docs/distributed.md)");
  cmd->add_option("--shard-file", opt->shard_file, "With --shard: write the shard's result here (JSON, for coba merge)");
  cmd->callback([opt, cmd, &exit_code] { exit_code = run_gap(*opt, *cmd); });
}

}  // namespace coba::apps
