// coba temporal pc | solve | gen
#include <chrono>
#include <cstdio>
#include <fmt/format.h>
#include <fmt/ostream.h>
#include <iostream>
#include <memory>
#include <sstream>

#include "coba/atomic_file.hpp"
#include "coba/commands.hpp"
#include "coba/io/number.hpp"
#include "coba/options.hpp"
#include "coba/temporal/generate.hpp"
#include "coba/temporal/io.hpp"
#include "coba/temporal/path_consistency.hpp"
#include "coba/temporal/proof_writer.hpp"
#include "coba/temporal/solve.hpp"

namespace coba::apps {
namespace {

using namespace coba::temporal;

struct PcOptions {
  std::vector<std::string> files;
  bool status = false;
  bool print = false;
  bool json = false;
  std::string proof;
};

struct SolveCommandOptions {
  std::vector<std::string> files;
  bool status = false;
  bool print_scenario = false;
  bool print_endpoints = false;
  bool json = false;
  bool stats = false;
  std::string proof;
  std::uint64_t node_limit = 0;
  double time_limit = 0.0;
  bool no_local_search = false;
  int threads = 2;
  bool no_restarts = false;
  bool no_nogoods = false;
  std::uint64_t restart_unit = SolveOptions{}.restart_unit;
  double second_search = SolveOptions{}.second_search_s;
  std::string scope = "chordal";
};

struct GenOptions {
  std::string model = "nebel";
  int n = 20;
  double degree = 9.5;
  double label_size = 6.5;
  int count = 1;
  std::uint64_t seed = 1;
  std::string output;
};

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (static_cast<unsigned char>(c) < 0x20) {
      out += fmt::format("\\u{:04x}", static_cast<int>(c));
      continue;
    }
    out += c;
  }
  return out + "\"";
}

// Reads every file before anything runs. A file that cannot be read is
// reported and skipped: the others are still decided, and the command exits 2
// at the end (`unreadable` is set). Networks stay constraint lists, each made
// dense in turn into one reused matrix (five A(1000) networks held dense cost
// 2,500 fresh pages, about 28 ms here).
std::vector<std::pair<std::string, ConstraintList>> read_all(const std::vector<std::string>& files, bool& unreadable) {
  std::vector<std::pair<std::string, ConstraintList>> out;
  unreadable = false;
  for (const std::string& file : files) {
    ListReadResult r = read_network_file_lists(file);
    if (!r.ok()) {
      std::cerr << "coba: " << r.error.describe() << '\n';
      unreadable = true;
      continue;
    }
    for (ConstraintList& net : r.networks) out.emplace_back(file, std::move(net));
  }
  return out;
}

/// The exit code of a command over many networks: 2 when a file was
/// unreadable; else, with --status, 1 when some network is inconsistent, 3
/// when some is undecided (and none inconsistent); else 0.
struct Verdicts {
  bool unreadable = false;
  bool inconsistent = false;
  bool undecided = false;
  [[nodiscard]] int exit_code(bool status) const {
    if (unreadable) return kExitBadInput;
    if (!status) return kExitOk;
    if (inconsistent) return kExitNegative;
    return undecided ? kExitUnknown : kExitOk;
  }
};

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// Opens the --proof file (if one was asked for) before any work; it may be
// none of the inputs. False after reporting failure.
bool open_proof(const std::vector<std::string>& files, const std::string& path, std::unique_ptr<AtomicFile>& proof) {
  OpenedOutputs outputs = open_outputs(files, {path});
  if (!outputs.ok()) {
    std::cerr << "coba: " << outputs.error << '\n';
    return false;
  }
  proof = std::move(outputs.files[0]);
  return true;
}

int run_pc(const PcOptions& opt) {
  std::unique_ptr<AtomicFile> proof;
  if (!open_proof(opt.files, opt.proof, proof)) return kExitBadInput;
  Verdicts verdicts;
  const auto nets = read_all(opt.files, verdicts.unreadable);
  int refuted = 0;
  Network closed;
  for (const auto& [file, input] : nets) {
    make_dense(input, closed);
    const auto start = std::chrono::steady_clock::now();
    // The input is kept only when a proof must embed it.
    std::unique_ptr<Network> kept;
    std::unique_ptr<ProofWriter> writer;
    if (proof) {
      kept = std::make_unique<Network>(closed);
      writer = std::make_unique<ProofWriter>(*kept);
    }
    PcStats stats;
    const PcOutcome outcome = enforce_path_consistency(closed, writer.get(), &stats);
    const double secs = seconds_since(start);
    verdicts.inconsistent |= !outcome.consistent;
    if (!outcome.consistent && writer) {
      writer->empty(outcome.empty_i, outcome.empty_j);
      writer->write_unsat(proof->stream());
      ++refuted;
    }
    if (opt.json) {
      fmt::print("{{\"file\": {}, \"name\": {}, \"consistent\": {}, \"closed\": {}, \"seconds\": {:.6f}, "
                 "\"edges_processed\": {}, \"revisions\": {}}}\n",
                 json_string(file), json_string(closed.name), outcome.consistent ? "null" : "false",
                 outcome.consistent ? "true" : "false", secs, stats.edges_processed, stats.revisions);
    } else {
      // Path consistency closing a network does not prove it consistent, but
      // this is the line GQR prints for it.
      fmt::print("#{}: {}\n", closed.name, outcome.consistent ? 1 : 0);
    }
    std::fflush(stdout);
    if (opt.print && outcome.consistent) {
      std::ostringstream text;
      write_gqr(text, closed);
      fmt::print("{}", text.str());
    }
  }
  std::string error;
  if (proof && refuted == 0) {
    // Path consistency proves nothing about a network it closes.
    std::cerr << "coba: no network was refuted; no proof written to " << opt.proof << '\n';
    return verdicts.exit_code(opt.status);
  }
  if (proof && !proof->commit(error)) {
    std::cerr << "coba: " << error << '\n';
    return kExitBadInput;
  }
  return verdicts.exit_code(opt.status);
}

int run_solve(const SolveCommandOptions& opt) {
  std::unique_ptr<AtomicFile> proof;
  if (!open_proof(opt.files, opt.proof, proof)) return kExitBadInput;
  Verdicts verdicts;
  const auto nets = read_all(opt.files, verdicts.unreadable);
  SolveOptions options;
  options.node_limit = opt.node_limit;
  options.time_limit_s = opt.time_limit;
  options.local_search = !opt.no_local_search;
  options.threads = opt.threads;
  options.restarts = !opt.no_restarts;
  options.nogoods = !opt.no_nogoods;
  options.restart_unit = opt.restart_unit;
  options.second_search_s = opt.second_search;
  options.scope = opt.scope == "complete" ? PcScope::Complete : PcScope::Chordal;
  // What is printed for one decided network.
  auto report = [&](const std::string& file, const Network& input, const SolveResult& result) {
    const SolveStats& s = result.stats;
    verdicts.inconsistent |= result.status == SolveStatus::Inconsistent;
    verdicts.undecided |= result.status == SolveStatus::Unknown;
    if (opt.json) {
      const char* verdict = result.status == SolveStatus::Consistent ? "true"
                            : result.status == SolveStatus::Inconsistent ? "false" : "null";
      fmt::print("{{\"file\": {}, \"name\": {}, \"consistent\": {}, \"status\": \"{}\", \"seconds\": {:.6f}, "
                 "\"nodes\": {}, \"backtracks\": {}, \"restarts\": {}, \"nogoods\": {}, \"nogood_prunings\": {}, \"split_edges\": {}, \"scope_edges\": {}, "
                 "\"basic_splits\": {}, \"local_search_moves\": {}, \"found_by_local_search\": {}, \"second_search\": {}, \"revisions\": {}{}}}\n",
                 json_string(file), json_string(input.name), verdict, to_string(result.status), s.seconds, s.nodes,
                 s.backtracks, s.restarts, s.nogoods, s.nogood_prunings, s.split_edges, s.scope_edges, s.basic_splits, s.local_search_moves, s.found_by_local_search, s.decided_by_second_search, s.pc.revisions,
                 result.reason.empty() ? "" : ", \"reason\": " + json_string(result.reason));
    } else {
      const char* verdict = result.status == SolveStatus::Consistent ? "1"
                            : result.status == SolveStatus::Inconsistent ? "0" : "unknown";
      fmt::print("#{}: {}{}\n", input.name, verdict, result.reason.empty() ? "" : " (" + result.reason + ")");
    }
    std::fflush(stdout);  // a line per network as soon as it is decided
    if (opt.stats) {
      fmt::print(std::cerr,
                 "nodes: {}\nbacktracks: {}\nrestarts: {}\nnogoods: {}\nnogood_prunings: {}\nsplit_edges: {}\nrealisation_attempts: {}\nbasic_splits: {}\n"
                 "local_search_moves: {}\nfound_by_local_search: {}\ndecided_by_second_search: {}\nedges_processed: {}\nrevisions: {}\nseconds: {}\n",
                 s.nodes, s.backtracks, s.restarts, s.nogoods, s.nogood_prunings, s.split_edges, s.realisation_attempts, s.basic_splits, s.local_search_moves,
                 s.found_by_local_search ? 1 : 0, s.decided_by_second_search ? 1 : 0, s.pc.edges_processed,
                 s.pc.revisions, io::human_number(s.seconds));
    }
    if (result.status == SolveStatus::Consistent) {
      if (opt.print_endpoints) {
        for (std::size_t v = 0; v < result.endpoints.size(); ++v) {
          fmt::print("{} {} {}\n", v, result.endpoints[v].lo, result.endpoints[v].hi);
        }
      }
      if (opt.print_scenario) {
        std::ostringstream text;
        write_gqr(text, scenario_of(input, result.endpoints));
        fmt::print("{}", text.str());
      }
    }
  };
  if (proof || options.threads < 2 || nets.size() < 2) {
    Network input;
    for (const auto& [file, list] : nets) {
      make_dense(list, input);
      std::unique_ptr<ProofWriter> writer;
      if (proof) writer = std::make_unique<ProofWriter>(input);
      const SolveResult result = solve(input, options, writer.get());
      if (writer) {
        if (result.status == SolveStatus::Consistent) writer->write_sat(proof->stream(), result.endpoints);
        if (result.status == SolveStatus::Inconsistent) writer->write_unsat(proof->stream());
      }
      report(file, input, result);
    }
  } else {
    // Networks are independent: two at a time, each on its own core; the last
    // one running takes the core the other leaves idle for its worker.
    solve_many(
        nets.size(), [&](std::size_t index, Network& out) { make_dense(nets[index].second, out); }, options,
        [&](std::size_t index, const Network& input, const SolveResult& result) {
          report(nets[index].first, input, result);
        });
  }
  std::string error;
  if (proof && !proof->commit(error)) {
    std::cerr << "coba: " << error << '\n';
    return kExitBadInput;
  }
  return verdicts.exit_code(opt.status);
}

int run_gen(const GenOptions& opt) {
  if (opt.model != "nebel" && opt.model != "planted") {
    std::cerr << "coba: --model must be 'nebel' or 'planted'\n";
    return kExitBadInput;
  }
  std::ostringstream text;
  for (int k = 0; k < opt.count; ++k) {
    RandomNetworkParams p{opt.n, opt.degree, opt.label_size, opt.seed + static_cast<std::uint64_t>(k)};
    const std::string name = fmt::format("{}-n{}-d{}-l{}-s{}", opt.model, opt.n, opt.degree, opt.label_size, p.seed);
    write_gqr(text, opt.model == "nebel" ? random_network(p, name) : planted_network(p, name));
  }
  OpenedOutputs outputs = open_outputs({}, {opt.output.empty() ? std::string(kStdoutName) : opt.output});
  if (!outputs.ok()) {
    std::cerr << "coba: " << outputs.error << '\n';
    return kExitBadInput;
  }
  return finish_output(*outputs.files[0], [&](std::ostream& o) { o << text.str(); }) ? kExitOk : kExitBadInput;
}

}  // namespace

void add_temporal_commands(CLI::App& app, int& exit_code) {
  CLI::App* temporal = app.add_subcommand("temporal", "Qualitative and metric temporal networks");
  temporal->require_subcommand(1);

  auto pc_opt = std::make_shared<PcOptions>();
  CLI::App* pc = temporal->add_subcommand("pc", "Enforce path consistency; prints '#<name>: 1' (closed) or ': 0' (refuted)");
  pc->add_option("files", pc_opt->files, "GQR or JSON network files (-: standard input)")->required();
  pc->add_flag("--status", pc_opt->status, "Exit 1 if some network is inconsistent, 3 if some is undecided, 0 otherwise; without it the exit code is 0 whatever the verdicts (2: a file was unreadable, the others still decided)");
  pc->add_flag("--print", pc_opt->print, "Print each closed network (GQR format)");
  pc->add_flag("--json", pc_opt->json, "One JSON object per network");
  pc->add_option("--proof", pc_opt->proof, "Write refutation proofs of the refuted networks to this file");
  pc->callback([pc_opt, &exit_code] { exit_code = run_pc(*pc_opt); });

  auto solve_opt = std::make_shared<SolveCommandOptions>();
  CLI::App* sv = temporal->add_subcommand("solve", "Decide consistency; prints '#<name>: 1' or ': 0' (or unknown at a limit)");
  sv->add_option("files", solve_opt->files, "GQR or JSON network files (-: standard input)")->required();
  sv->add_flag("--status", solve_opt->status, "Exit 1 if some network is inconsistent, 3 if some is undecided (none inconsistent), 0 otherwise; without it the exit code is 0 whatever the verdicts (2: a file was unreadable, the others still decided)");
  sv->add_flag("--print-scenario", solve_opt->print_scenario, "Print the consistent scenario (GQR format)");
  sv->add_flag("--print-endpoints", solve_opt->print_endpoints, "Print 'var lo hi' for each variable of a solution");
  sv->add_flag("--json", solve_opt->json, "One JSON object per network");
  sv->add_flag("--stats", solve_opt->stats, "Print search statistics (name: value) to stderr");
  sv->add_option("--proof", solve_opt->proof, "Write a proof per network (model or refutation) to this file");
  sv->add_option("--node-limit", solve_opt->node_limit, "Stop with 'unknown' after this many search nodes (0: none)");
  sv->add_option("--time-limit", solve_opt->time_limit, "Stop with 'unknown' after this many seconds (0: none)")
      ->check(at_least(0));
  sv->add_flag("--no-local-search", solve_opt->no_local_search, "Do not run min-conflicts local search (it joins at the first restart or after 20 ms)");
  sv->add_option("--threads", solve_opt->threads,
                 "2: networks are decided two at a time, and a search left alone takes the idle core for a "
                 "second tree search (see --second-search), then the local search; 1: one thread, where the "
                 "tree search and the local search take turns (--proof: one network at a time)")
      ->check(between(1, 2))
      ->capture_default_str();
  sv->add_option("--second-search", solve_opt->second_search,
                 "With --threads 2: seconds the second thread runs a second tree search (half the restart unit) "
                 "before the local search; the first to decide answers (0: none; not with --proof)")
      ->check(at_least(0))
      ->capture_default_str();
  sv->add_flag("--no-restarts", solve_opt->no_restarts, "Do not restart the search");
  sv->add_flag("--no-nogoods", solve_opt->no_nogoods, "Do not learn nogoods at restarts");
  sv->add_option("--restart-unit", solve_opt->restart_unit, "Backtracks per unit of the Luby restart schedule")
      ->capture_default_str()
      ->check(between(1, static_cast<double>(std::uint64_t{1} << 40U)));
  sv->add_option("--scope", solve_opt->scope, "Triangles revised in search: chordal (partial path consistency) or complete")
      ->check(CLI::IsMember({"chordal", "complete"}))
      ->capture_default_str();
  sv->callback([solve_opt, &exit_code] { exit_code = run_solve(*solve_opt); });

  auto gen_opt = std::make_shared<GenOptions>();
  CLI::App* gen = temporal->add_subcommand("gen", "Write random networks in GQR format");
  gen->add_option("--model", gen_opt->model, "nebel: A(n,d,l); planted: a hidden solution, always consistent")
      ->capture_default_str();
  gen->add_option("-n,--nodes", gen_opt->n, "Number of intervals")->check(between(1, kMaxVariables))->capture_default_str();
  gen->add_option("-d,--degree", gen_opt->degree, "Average degree: round(n*d/2) constrained pairs")
      ->check(at_least(0))->capture_default_str();
  gen->add_option("-l,--label-size", gen_opt->label_size, "Average label size (1..13)")
      ->check(between(1, 13))->capture_default_str();
  gen->add_option("-c,--count", gen_opt->count, "Number of networks")->check(between(1, 1000000))->capture_default_str();
  gen->add_option("-s,--seed", gen_opt->seed, "Seed of the first network (the k-th uses seed+k)")->capture_default_str();
  gen->add_option("-o,--output", gen_opt->output, "Output file (default, or -: standard output)");
  gen->callback([gen_opt, &exit_code] { exit_code = run_gen(*gen_opt); });
}

}  // namespace coba::apps
