#pragma once
// An independent checker for QCN proofs in the `qcn-proof 1` format (docs/proof-format.md).
// It shares no code with coba::temporal: the relation names, endpoint semantics, converse
// and composition all come from coba/proofs/endpoint_algebra.hpp.
#include <cstdint>
#include <istream>
#include <string>
#include <string_view>
#include <vector>

namespace coba::proofs {

/// Limits that keep the checker's memory and time bounded on any input; exceeding one
/// makes the file unreadable (CheckReport::readable == false).
inline constexpr std::uint64_t kMaxVars = 20000;        ///< largest accepted `vars`
inline constexpr std::uint64_t kMaxSplitDepth = 100000; ///< deepest accepted nesting of splits

/// The verdict on one proof of a file.
struct ProofVerdict {
  std::string name;   ///< the network's name
  std::string claim;  ///< "sat" or "unsat"
  bool valid = false;
  /// Empty when valid; else the first thing found wrong, with its line number, e.g.
  /// "line 17: revision 3 1 0 claims ( < ) but N_31 ∩ (N_30 ∘ N_01) = ( < m )".
  std::string error;
  std::uint64_t line = 0;  ///< line of the proof's `qcn-proof 1`
  std::uint64_t revisions = 0, splits = 0, branches = 0, nogoods = 0;
};

/// The result of checking a file (or stream) of proofs.
struct CheckReport {
  /// False on an I/O or syntax error; `error` is then "SOURCE:LINE: what was expected".
  /// Proofs completed before the error are kept in `proofs`.
  bool readable = true;
  std::string error;
  std::vector<ProofVerdict> proofs;
  /// Readable, at least one proof, and every proof valid.
  bool all_valid() const;
};

/// Checks every proof in `in`; `source_name` prefixes syntax error messages.
CheckReport check_proof_stream(std::istream& in, std::string_view source_name);

/// Checks every proof in the file at `path`; a missing file gives readable == false and
/// error "cannot open PATH".
CheckReport check_proof_file(const std::string& path);

}  // namespace coba::proofs
