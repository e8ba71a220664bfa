// Oracles shared by the two network readers' targets: what is written reads
// back the same, and small networks are solved with their proofs checked by
// the independent checker of proofs/.
#pragma once

#include <sstream>
#include <string>
#include <vector>

#include "coba/proofs/qcn_checker.hpp"
#include "coba/temporal/io.hpp"
#include "coba/temporal/proof_writer.hpp"
#include "coba/temporal/solve.hpp"
#include "fuzz_common.hpp"

namespace coba::fuzz {

inline void expect_same_networks(const std::vector<temporal::Network>& read, const std::vector<temporal::Network>& again,
                                 const std::string& text) {
  if (read.size() != again.size()) fail("written networks read back as another number of networks:\n" + text);
  for (std::size_t k = 0; k < read.size(); ++k) {
    if (read[k].name != again[k].name) fail("network " + std::to_string(k) + ": the name changes on writing:\n" + text);
    if (read[k].sorts != again[k].sorts) fail("network " + std::to_string(k) + ": the sorts change on writing:\n" + text);
    if (read[k].relations != again[k].relations) {
      fail("network " + std::to_string(k) + ": the relations change on writing:\n" + text);
    }
  }
}

/// Solves a small network and has the proof of the answer checked.
inline void solve_and_check(const temporal::Network& net) {
  if (net.size() > kMaxSolvedVariables) return;
  temporal::ProofWriter writer(net);
  temporal::SolveOptions options;
  options.node_limit = 5000;
  const temporal::SolveResult result = temporal::solve(net, options, &writer);
  std::ostringstream proof;
  switch (result.status) {
    case temporal::SolveStatus::Unknown: return;
    case temporal::SolveStatus::Consistent:
      if (!temporal::satisfies(net, result.endpoints)) fail("solve: the model does not satisfy the network");
      writer.write_sat(proof, result.endpoints);
      break;
    case temporal::SolveStatus::Inconsistent: writer.write_unsat(proof); break;
  }
  std::istringstream in(proof.str());
  const proofs::CheckReport report = proofs::check_proof_stream(in, "solve proof");
  if (!report.readable || report.proofs.size() != 1 || !report.proofs.front().valid) {
    fail("solve wrote a proof the checker rejects: " +
         (report.readable ? (report.proofs.empty() ? std::string("no proof") : report.proofs.front().error) : report.error) +
         "\n" + proof.str());
  }
}

}  // namespace coba::fuzz
