// The static check of a task tree (SPEC §2): its sibling constraints, the
// implied parent-child relations {s, d, f, =} and its windows compile to a
// QCN over the nodes, milestones and absolute times; temporal/ decides it.
// An OR node's children are alternatives: the tree is consistent when some
// choice of branches is, found by a depth-first search over the choices in
// which every partial choice (undecided OR nodes without their subtrees) is a
// relaxation, so refuting it refutes all its completions.
//
// Exactness: an AND node spans the hull of its children, which {s, d, f, =}
// only bounds; in a subtree without absolute times the two agree (a solution
// can be stretched to the hull), so there the check is exact; with windows or
// absolute times inside, it is the SPEC's compiled network — a necessary
// condition, the rest is the solver's.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <string>
#include <utility>
#include <vector>

#include "coba/model/indexed.hpp"
#include "coba/temporal/network.hpp"
#include "coba/temporal/solve.hpp"

namespace coba::model {

/// One input constraint of the compiled network, with what it means to the
/// user. `fixed`: the order of two absolute times (a fact, never in a core).
struct CompiledConstraint {
  int i = 0, j = 0;
  temporal::Relation relation;
  std::string description;  ///< "A before or meets B"
  std::string path;         ///< JSON pointer of its source ("" for implied ones)
  bool fixed = false;
};

/// Invariants: names.size() == network.size(); every constraint is applied to
/// `network`; node_variable[v] is node v's variable or -1 (not in this choice).
struct TreeNetwork {
  temporal::Network network;
  std::vector<std::string> names;
  std::vector<CompiledConstraint> constraints;
  std::vector<int> node_variable;
};

/// Compiles the nodes reachable from the root through chosen OR children.
/// or_choice[v] is the chosen child of OR node v, or -1: then v stays, its
/// subtree does not. Requires or_choice.size() == ix.nodes.size().
[[nodiscard]] TreeNetwork compile_tree(const IndexedInstance& ix, const std::vector<int>& or_choice);

/// The network of only the constraints in `keep` (indices into constraints).
[[nodiscard]] temporal::Network network_of(const TreeNetwork& tree, const std::vector<std::size_t>& keep);

struct TreeCheckOptions {
  std::uint64_t choice_limit = 100000;  ///< partial choices explored before "unknown"
  int explained_refutations = 8;        ///< refutations given a minimal core
  temporal::SolveOptions solve;
};

/// A refuted (partial) choice of OR branches. `core`: a minimal set of the
/// user's constraints that cannot all hold (every proper subset can).
struct Refutation {
  std::vector<std::pair<std::string, std::string>> choices;  ///< OR node id -> child id
  std::vector<std::string> core;
  std::string explanation;
};

struct TreeCheckStats {
  std::uint64_t choices = 0;     ///< partial choices decided
  std::uint64_t refuted = 0;
  std::uint64_t solves = 0;      ///< temporal solve() calls, cores included
  double seconds = 0.0;
};

/// Invariants: Consistent ⇒ `choice` is a consistent choice for every OR
/// node it reaches; Inconsistent ⇒ the refutations cover every choice (and
/// the proof stream, if any, holds a qcn-proof for each); Unknown ⇒ `reason`.
struct TreeCheck {
  temporal::SolveStatus status = temporal::SolveStatus::Unknown;
  std::vector<std::pair<std::string, std::string>> choice;
  std::vector<Refutation> refutations;
  std::string reason;
  TreeCheckStats stats;
};

/// Decides the tree; writes a `qcn-proof 1` refutation per refuted choice to
/// `proof` (if given), its variables named in `%` comment lines.
[[nodiscard]] TreeCheck check_tree(const IndexedInstance& ix, const TreeCheckOptions& options = {},
                                   std::ostream* proof = nullptr);

/// "A before or meets B": a relation between two named variables, in words.
[[nodiscard]] std::string describe_relation(const std::string& x, temporal::SortPair pair, temporal::Relation rel,
                                            const std::string& y);

}  // namespace coba::model
