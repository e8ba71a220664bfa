// coba._coba.temporal (docs/python.md "coba.temporal"): thin bindings over
// temporal/ (networks, GQR/JSON reading and writing, path consistency, the
// complete search, its proof writer) and the independent checker of proofs/.
// The commands these mirror: `coba temporal pc|solve|gen`, `coba proof check`
// (apps/coba/temporal_commands.cpp, proof_commands.cpp).
#include <fmt/format.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "core.hpp"
#include "coba/io/input.hpp"
#include "coba/proofs/qcn_checker.hpp"
#include "coba/temporal/generate.hpp"
#include "coba/temporal/io.hpp"
#include "coba/temporal/path_consistency.hpp"
#include "coba/temporal/proof_writer.hpp"
#include "coba/temporal/solve.hpp"

namespace py = pybind11;

namespace coba::python {
namespace {

using temporal::Network;
using temporal::Relation;
using temporal::Sort;
using temporal::SortPair;

/// How path consistency ended (`coba temporal pc --json`'s members).
struct PyPcResult {
  bool closed = true;
  Network network;
  std::optional<std::pair<int, int>> empty_pair;
  std::optional<std::string> certificate;
  std::uint64_t edges_processed = 0;
  std::uint64_t revisions = 0;
  double seconds = 0.0;
};

/// How a solve ended (`coba temporal solve`'s). Invariants: status
/// "consistent" ⇔ scenario and endpoints are set; certificate set only when
/// asked for and the status is not "limit".
struct PyTemporalResult {
  std::string status;
  std::optional<Network> scenario;
  std::optional<std::vector<std::pair<std::int64_t, std::int64_t>>> endpoints;
  std::optional<std::string> certificate;
  std::string reason;
  temporal::SolveStats stats;
};

/// A file or text of proofs, checked (`coba proof check`'s verdicts).
struct PyProofReport {
  std::vector<proofs::ProofVerdict> proofs;
  bool valid = false;
};

[[noreturn]] void raise_relation_error(const std::string& message) {
  const py::object type = py::module_::import("coba._errors").attr("ParseError");
  raise_python("ParseError", type(message, "", 0, "", message));
}

int checked_variable(const Network& net, long long v, const char* what) {
  if (v < 0 || v >= net.size()) {
    throw py::index_error(std::string(what) + " " + std::to_string(v) + " is out of range: the network has " +
                          (net.size() == 0 ? std::string("no variables") : "variables 0.." + std::to_string(net.size() - 1)));
  }
  return static_cast<int>(v);
}

std::pair<int, int> checked_pair(const Network& net, long long i, long long j) {
  const int a = checked_variable(net, i, "the first variable");
  const int b = checked_variable(net, j, "the second variable");
  if (a == b) {
    throw py::value_error("a constraint must relate two distinct variables, found " + std::to_string(a) + " and " +
                          std::to_string(b));
  }
  return {a, b};
}

Relation basic_of(SortPair pair, std::string_view name) {
  const std::optional<int> basic = temporal::parse_basic(pair, name);
  if (!basic) raise_relation_error(temporal::unknown_relation_message(pair, name));
  return Relation::basic(*basic);
}

/// A relation of `pair` from Python: GQR text ("b m o", "( < m o )") or an
/// iterable of names ({"<", "m"}); every name as the GQR reader accepts it.
Relation relation_from(SortPair pair, const py::handle& value) {
  Relation rel{};
  if (py::isinstance<py::str>(value)) {
    std::string text = value.cast<std::string>();
    const auto first = text.find_first_not_of(" \t\r\n");
    const auto last = text.find_last_not_of(" \t\r\n");
    if (first != std::string::npos && text[first] == '(') {
      if (text[last] != ')' || last == first) raise_relation_error("expected ')' to close the relation \"" + text + "\"");
      text = text.substr(first + 1, last - first - 1);
    }
    std::istringstream in(text);
    std::string name;
    while (in >> name) rel |= basic_of(pair, name);
    return rel;
  }
  if (!py::isinstance<py::iterable>(value)) {
    throw py::type_error("a relation is a string of names (\"< m o\") or an iterable of names, not " +
                         std::string(py::str(py::type::of(value).attr("__name__"))));
  }
  for (const py::handle item : value) {
    if (!py::isinstance<py::str>(item)) {
      throw py::type_error("a relation's names are strings, found " + std::string(py::str(py::repr(item))));
    }
    rel |= basic_of(pair, item.cast<std::string>());
  }
  return rel;
}

py::frozenset relation_set(Relation rel, SortPair pair) {
  py::set names;
  for (int k = 0; k < temporal::basic_count(pair); ++k) {
    if (rel.has(k)) names.add(py::str(std::string(temporal::basic_name(pair, k))));
  }
  return py::frozenset(names);
}

Network new_network(long long n, const std::vector<long long>& points, const std::string& name) {
  if (n < 0 || n > temporal::kMaxVariables) {
    throw py::value_error("Network(): n must be between 0 and " + std::to_string(temporal::kMaxVariables) + ", found " +
                          std::to_string(n));
  }
  std::vector<Sort> sorts(static_cast<std::size_t>(n), Sort::Interval);
  for (const long long p : points) {
    if (p < 0 || p >= n) {
      throw py::index_error("point " + std::to_string(p) + " is out of range: the network has " +
                            (n == 0 ? std::string("no variables") : "variables 0.." + std::to_string(n - 1)));
    }
    sorts[static_cast<std::size_t>(p)] = Sort::Point;
  }
  return temporal::make_network(std::move(sorts), name);
}

std::vector<Network> networks_of(temporal::ReadResult read) {
  if (!read.ok()) raise_parse_error(read.error);
  return std::move(read.networks);
}

std::vector<Network> read_text(const std::string& text, const std::string& source) {
  temporal::ReadResult read;
  {
    py::gil_scoped_release release;
    // The format by content, as read_network_file: JSON when the first
    // character that is not a space is '{' or '['.
    const auto first = std::find_if(text.begin(), text.end(), [](char c) { return std::isspace(static_cast<unsigned char>(c)) == 0; });
    std::istringstream in(text);
    read = first != text.end() && (*first == '{' || *first == '[') ? temporal::read_json(in, source) : temporal::read_gqr(in, source);
  }
  return networks_of(std::move(read));
}

std::vector<Network> read_path(const std::string& path) {
  temporal::ReadResult read;
  {
    py::gil_scoped_release release;
    read = temporal::read_network_file(path);
  }
  return networks_of(std::move(read));
}

std::string gqr_text(const Network& net) {
  std::ostringstream out;
  temporal::write_gqr(out, net);
  return out.str();
}

std::string json_text(const Network& net) {
  std::ostringstream out;
  temporal::write_json(out, {net});
  return out.str();
}

/// The pairs i < j whose relation is not universal, as (i, j, names).
py::list constraints_of(const Network& net) {
  py::list out;
  for (int i = 0; i < net.size(); ++i) {
    for (int j = i + 1; j < net.size(); ++j) {
      const SortPair pair = net.pair(i, j);
      if (net.at(i, j) != Relation::universal(pair)) out.append(py::make_tuple(i, j, relation_set(net.at(i, j), pair)));
    }
  }
  return out;
}

std::vector<long long> points_of(const Network& net) {
  std::vector<long long> out;
  for (int i = 0; i < net.size(); ++i) {
    if (net.sorts[static_cast<std::size_t>(i)] == Sort::Point) out.push_back(i);
  }
  return out;
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

PyPcResult run_pc(const Network& input, bool certificate) {
  PyPcResult result;
  result.network = input;
  {
    py::gil_scoped_release release;
    const auto start = std::chrono::steady_clock::now();
    std::unique_ptr<temporal::ProofWriter> writer;
    if (certificate) writer = std::make_unique<temporal::ProofWriter>(input);
    temporal::PcStats stats;
    const temporal::PcOutcome outcome = temporal::enforce_path_consistency(result.network, writer.get(), &stats);
    result.seconds = seconds_since(start);
    result.closed = outcome.consistent;
    result.edges_processed = stats.edges_processed;
    result.revisions = stats.revisions;
    if (!outcome.consistent) {
      result.empty_pair = std::make_pair(outcome.empty_i, outcome.empty_j);
      if (writer) {
        // As `coba temporal pc --proof`: the refutation ends with the empty edge.
        writer->empty(outcome.empty_i, outcome.empty_j);
        std::ostringstream out;
        writer->write_unsat(out);
        result.certificate = out.str();
      }
    }
  }
  return result;
}

struct SolveArgs {
  std::optional<double> time_limit;
  std::optional<long long> node_limit;
  bool certificate = false;
  int threads = 1;
  bool local_search = true;
  bool restarts = true;
  bool nogoods = true;
  std::string scope = "chordal";
};

temporal::SolveOptions solve_options(const SolveArgs& a) {
  temporal::SolveOptions options;
  if (a.time_limit) {
    if (!std::isfinite(*a.time_limit) || *a.time_limit <= 0.0) throw py::value_error("time_limit must be a finite number > 0 (or None)");
    options.time_limit_s = *a.time_limit;
  }
  if (a.node_limit) {
    if (*a.node_limit <= 0) throw py::value_error("node_limit must be an integer > 0 (or None)");
    options.node_limit = static_cast<std::uint64_t>(*a.node_limit);
  }
  if (a.threads != 1 && a.threads != 2) throw py::value_error("threads must be 1 or 2, found " + std::to_string(a.threads));
  if (a.scope != "chordal" && a.scope != "complete") throw py::value_error("scope must be 'chordal' or 'complete', not '" + a.scope + "'");
  options.threads = a.threads;
  options.local_search = a.local_search;
  options.restarts = a.restarts;
  options.nogoods = a.nogoods;
  options.scope = a.scope == "complete" ? temporal::PcScope::Complete : temporal::PcScope::Chordal;
  return options;
}

/// The search of run_solve(), off the Python thread: it ends early once `stop` is set.
PyTemporalResult solve_network(const Network& input, const SolveArgs& args, const std::atomic<bool>& stop) {
  temporal::SolveOptions options = solve_options(args);
  options.stop = &stop;
  PyTemporalResult out;
  // As `coba temporal solve --proof`: the writer follows the one search.
  std::unique_ptr<temporal::ProofWriter> writer;
  if (args.certificate) writer = std::make_unique<temporal::ProofWriter>(input);
  const temporal::SolveResult r = temporal::solve(input, options, writer.get());
  out.reason = r.reason;
  out.stats = r.stats;
  std::ostringstream proof;
  switch (r.status) {
    case temporal::SolveStatus::Consistent: {
      out.status = "consistent";
      out.scenario = temporal::scenario_of(input, r.endpoints);
      std::vector<std::pair<std::int64_t, std::int64_t>> endpoints;
      for (const temporal::Endpoints& e : r.endpoints) endpoints.emplace_back(e.lo, e.hi);
      out.endpoints = std::move(endpoints);
      if (writer) writer->write_sat(proof, r.endpoints);
      break;
    }
    case temporal::SolveStatus::Inconsistent:
      out.status = "inconsistent";
      if (writer) writer->write_unsat(proof);
      break;
    case temporal::SolveStatus::Unknown:
      out.status = "limit";
      break;
  }
  if (writer && out.status != "limit") out.certificate = proof.str();
  return out;
}

/// Honours Ctrl-C (run_interruptible): the search sees the stop flag.
PyTemporalResult run_solve(const Network& input, const SolveArgs& args) {
  return run_interruptible([&](const std::atomic<bool>& stop) { return solve_network(input, args, stop); });
}

py::dict stats_dict(const temporal::SolveStats& s) {
  // The names and order of `coba temporal solve --stats`.
  py::dict d;
  d["nodes"] = s.nodes;
  d["backtracks"] = s.backtracks;
  d["restarts"] = s.restarts;
  d["nogoods"] = s.nogoods;
  d["nogood_prunings"] = s.nogood_prunings;
  d["split_edges"] = s.split_edges;
  d["realisation_attempts"] = s.realisation_attempts;
  d["basic_splits"] = s.basic_splits;
  d["local_search_moves"] = s.local_search_moves;
  d["found_by_local_search"] = s.found_by_local_search;
  d["decided_by_second_search"] = s.decided_by_second_search;
  d["edges_processed"] = s.pc.edges_processed;
  d["revisions"] = s.pc.revisions;
  d["seconds"] = s.seconds;
  return d;
}

/// "SOURCE:LINE: what" (check_proof_stream's syntax errors) as an InputError.
io::InputError proof_read_error(const std::string& error, const std::string& source) {
  io::InputError e;
  e.source = source;
  e.message = error;
  const std::string prefix = source + ":";
  if (error.rfind(prefix, 0) == 0) {
    std::size_t end = prefix.size();
    while (end < error.size() && std::isdigit(static_cast<unsigned char>(error[end])) != 0) ++end;
    if (end > prefix.size() && end + 1 < error.size() && error[end] == ':' && end - prefix.size() < 10) {
      e.line = std::stoi(error.substr(prefix.size(), end - prefix.size()));
      e.message = error.substr(end + 1 + (error[end + 1] == ' ' ? 1 : 0));
    } else if (end == prefix.size() && error.size() > prefix.size() + 1 && error[prefix.size()] == ' ') {
      e.message = error.substr(prefix.size() + 1);
    }
  }
  return e;
}

PyProofReport check_text(const std::string& text, const std::string& source) {
  proofs::CheckReport report;
  {
    py::gil_scoped_release release;
    std::istringstream in(text);
    report = proofs::check_proof_stream(in, source);
  }
  if (!report.readable) {
    const io::InputError e = proof_read_error(report.error, source);
    // describe() rebuilds the checker's text exactly only when it parsed; else keep it as is.
    if (e.describe() == report.error) raise_parse_error(e);
    const py::object type = py::module_::import("coba._errors").attr("ParseError");
    raise_python("ParseError", type(report.error, source, e.line, "", e.message));
  }
  const bool valid = report.all_valid();  // before the proofs move out
  return PyProofReport{std::move(report.proofs), valid};
}

PyProofReport check_path(const std::string& path) {
  io::InputText input;
  {
    py::gil_scoped_release release;
    input = io::read_input(path, io::Expect::Text);
  }
  if (!input.ok()) raise_parse_error(input.error);
  return check_text(input.text, io::source_name(path));
}

Network generate(long long n, double degree, double label_size, std::uint64_t seed, const std::string& model) {
  if (model != "nebel" && model != "planted") throw py::value_error("generate(): model must be 'nebel' or 'planted', not '" + model + "'");
  if (n < 1 || n > temporal::kMaxVariables) throw py::value_error("generate(): n must be between 1 and " + std::to_string(temporal::kMaxVariables));
  if (!std::isfinite(degree) || degree < 0) throw py::value_error("generate(): degree must be a finite number >= 0");
  if (!std::isfinite(label_size) || label_size < 1 || label_size > 13) throw py::value_error("generate(): label_size must be between 1 and 13");
  const temporal::RandomNetworkParams p{static_cast<int>(n), degree, label_size, seed};
  // The name `coba temporal gen` gives it.
  const std::string name = fmt::format("{}-n{}-d{}-l{}-s{}", model, n, degree, label_size, seed);
  py::gil_scoped_release release;
  return model == "nebel" ? temporal::random_network(p, name) : temporal::planted_network(p, name);
}

}  // namespace

void register_temporal(py::module_& m) {
  py::class_<Network>(m, "Network", "A qualitative constraint network of intervals (and time points): a relation per pair.")
      .def(py::init(&new_network), py::arg("n"), py::arg("points") = std::vector<long long>{}, py::arg("name") = "",
           "n variables, every pair universal; those in `points` are time points, the others intervals.")
      .def_static("load", &read_path, py::arg("path"), "Every network of a GQR or JSON network file ('-': standard input).")
      .def_static("from_text", &read_text, py::arg("text"), py::arg("source") = "<string>",
                  "Every network of GQR or JSON text (told apart as `coba temporal` does).")
      .def("constrain", [](Network& self, long long i, long long j, const py::handle& relation) {
            const auto [a, b] = checked_pair(self, i, j);
            return temporal::constrain(self, a, b, relation_from(self.pair(a, b), relation));
          }, py::arg("i"), py::arg("j"), py::arg("relation"),
          "R_ij ← R_ij ∩ relation (and R_ji its converse); False when it became empty.")
      .def("relation", [](const Network& self, long long i, long long j) {
            const int a = checked_variable(self, i, "the first variable"), b = checked_variable(self, j, "the second variable");
            return relation_set(self.at(a, b), self.pair(a, b));
          }, py::arg("i"), py::arg("j"), "R_ij as a frozenset of basic relation names.")
      .def("relation_text", [](const Network& self, long long i, long long j) {
            const int a = checked_variable(self, i, "the first variable"), b = checked_variable(self, j, "the second variable");
            return temporal::relation_names(self.at(a, b), self.pair(a, b));
          }, py::arg("i"), py::arg("j"), "R_ij as GQR names in bit order (\"< m o\").")
      .def("__getitem__", [](const Network& self, const std::pair<long long, long long>& ij) {
            const int a = checked_variable(self, ij.first, "the first variable"), b = checked_variable(self, ij.second, "the second variable");
            return relation_set(self.at(a, b), self.pair(a, b));
          })
      .def("constraints", &constraints_of, "Every pair i < j whose relation is not universal: (i, j, names).")
      .def("is_point", [](const Network& self, long long v) {
            return self.sorts[static_cast<std::size_t>(checked_variable(self, v, "variable"))] == Sort::Point;
          }, py::arg("v"))
      .def_property_readonly("points", &points_of, "The variables that are time points.")
      .def_property_readonly("size", &Network::size)
      .def_readwrite("name", &Network::name)
      .def("to_gqr", &gqr_text, "The network in GQR's format (what `coba temporal pc --print` writes).")
      .def("to_json", &json_text, "The network in coba's JSON form (docs/temporal-formats.md).")
      .def("copy", [](const Network& self) { return self; })
      .def("__len__", &Network::size)
      .def("__eq__", [](const Network& a, const Network& b) { return a.sorts == b.sorts && a.relations == b.relations; })
      .def(py::pickle([](const Network& self) { return gqr_text(self); },
                      [](const std::string& text) { return std::move(read_text(text, "<pickle>").at(0)); }))
      .def("__repr__", [](const Network& self) {
        return "<coba.temporal.Network " + (self.name.empty() ? std::string() : self.name + " ") + std::to_string(self.size()) +
               " variables, " + std::to_string(temporal::constrained_pairs(self)) + " constrained pairs>";
      });

  py::class_<PyPcResult>(m, "PcResult", "How path consistency ended (`coba temporal pc`).")
      .def_readonly("closed", &PyPcResult::closed)
      .def_property_readonly("consistent", [](const PyPcResult& self) -> py::object {
            return self.closed ? py::object(py::none()) : py::object(py::bool_(false));
          }, "False when refuted, None when closed (path consistency does not decide consistency)")
      .def_readonly("network", &PyPcResult::network)
      .def_readonly("empty_pair", &PyPcResult::empty_pair)
      .def_readonly("certificate", &PyPcResult::certificate)
      .def_readonly("edges_processed", &PyPcResult::edges_processed)
      .def_readonly("revisions", &PyPcResult::revisions)
      .def_readonly("seconds", &PyPcResult::seconds)
      .def("__bool__", [](const PyPcResult& self) { return self.closed; })
      .def("__repr__", [](const PyPcResult& self) { return std::string("<coba.temporal.PcResult ") + (self.closed ? "closed" : "refuted") + ">"; });

  py::class_<PyTemporalResult>(m, "SolveResult", "How a solve ended (`coba temporal solve`).")
      .def_readonly("status", &PyTemporalResult::status)
      .def_readonly("scenario", &PyTemporalResult::scenario)
      .def_readonly("endpoints", &PyTemporalResult::endpoints)
      .def_readonly("certificate", &PyTemporalResult::certificate)
      .def_readonly("reason", &PyTemporalResult::reason)
      .def_property_readonly("stats", [](const PyTemporalResult& self) { return stats_dict(self.stats); })
      .def_property_readonly("seconds", [](const PyTemporalResult& self) { return self.stats.seconds; })
      .def("__repr__", [](const PyTemporalResult& self) { return "<coba.temporal.SolveResult " + self.status + ">"; });

  py::class_<proofs::ProofVerdict>(m, "ProofVerdict", "The checker's verdict on one proof (`coba proof check`).")
      .def_readonly("name", &proofs::ProofVerdict::name)
      .def_readonly("claim", &proofs::ProofVerdict::claim)
      .def_readonly("valid", &proofs::ProofVerdict::valid)
      .def_readonly("error", &proofs::ProofVerdict::error)
      .def_readonly("line", &proofs::ProofVerdict::line)
      .def_readonly("revisions", &proofs::ProofVerdict::revisions)
      .def_readonly("splits", &proofs::ProofVerdict::splits)
      .def_readonly("branches", &proofs::ProofVerdict::branches)
      .def_readonly("nogoods", &proofs::ProofVerdict::nogoods)
      .def("__repr__", [](const proofs::ProofVerdict& v) {
        return "<coba.temporal.ProofVerdict #" + v.name + " " + v.claim + (v.valid ? " valid" : " INVALID: " + v.error) + ">";
      });

  py::class_<PyProofReport>(m, "ProofReport", "Every proof of a certificate, checked.")
      .def_readonly("proofs", &PyProofReport::proofs)
      .def_readonly("valid", &PyProofReport::valid)
      .def("__bool__", [](const PyProofReport& self) { return self.valid; })
      .def("__repr__", [](const PyProofReport& self) {
        return "<coba.temporal.ProofReport " + std::to_string(self.proofs.size()) + " proofs " + (self.valid ? "valid" : "not all valid") + ">";
      });

  m.def("pc", &run_pc, py::arg("network"), py::arg("certificate") = false,
        "Path consistency on a copy of the network; with certificate=True a refutation carries its proof.");
  m.def("solve", [](const Network& network, std::optional<double> time_limit, std::optional<long long> node_limit, bool certificate,
                    int threads, bool local_search, bool restarts, bool nogoods, const std::string& scope) {
          return run_solve(network, SolveArgs{time_limit, node_limit, certificate, threads, local_search, restarts, nogoods, scope});
        }, py::arg("network"), py::arg("time_limit") = py::none(), py::kw_only(), py::arg("node_limit") = py::none(),
        py::arg("certificate") = false, py::arg("threads") = 1, py::arg("local_search") = true, py::arg("restarts") = true,
        py::arg("nogoods") = true, py::arg("scope") = "chordal",
        "Decides consistency: status consistent | inconsistent | limit.");
  m.def("proof_check", &check_text, py::arg("certificate"), py::arg("source") = "<certificate>",
        "Checks `qcn-proof 1` text with proofs/' independent checker.");
  m.def("proof_check_file", &check_path, py::arg("path"), "Checks a file of `qcn-proof 1` proofs ('-': standard input).");
  m.def("generate", &generate, py::arg("n"), py::kw_only(), py::arg("degree") = 9.5, py::arg("label_size") = 6.5,
        py::arg("seed") = 1, py::arg("model") = "nebel", "A random network, as `coba temporal gen` writes it.");
}

}  // namespace coba::python
