// The one interface through which reasoning streams its proof.
//
// Path consistency and search report every inference here; a ProofWriter
// (proof_writer.hpp) records them, and proofs/ checks the result with code of
// its own. Engines call a tracer only when one is attached.
#pragma once

#include "coba/temporal/relation.hpp"

namespace coba::temporal {

class ProofTracer {
 public:
  ProofTracer() = default;
  ProofTracer(const ProofTracer&) = delete;
  ProofTracer& operator=(const ProofTracer&) = delete;
  virtual ~ProofTracer() = default;

  /// R_ab ← R_ab ∩ (R_ac ∘ R_cb), whose value is now `result`.
  virtual void revise(int a, int b, int c, Relation result) = 0;
  /// R_ab is empty: the current branch (or the whole network) is refuted.
  virtual void empty(int a, int b) = 0;
  /// Search splits R_ij; the branches that follow together cover its label.
  virtual void begin_split(int i, int j) = 0;
  /// The next branch of the innermost split: R_ij ← R_ij ∩ piece.
  virtual void branch(Relation piece) = 0;
  /// Every branch of the innermost split was refuted.
  virtual void end_split() = 0;
  /// The search restarts from the network as it was before its first split:
  /// every split and branch since then is abandoned (not refuted).
  virtual void restart() = 0;
  /// The search restarts keeping the abandoned tree as a lemma (numbered
  /// from 0 in the order of these calls): each split still open in it gives
  /// the nogood of its depth — under the splits around it holding their
  /// pieces so far, its label avoids the pieces refuted here.
  virtual void restart_with_lemma() = 0;
  /// R ← R ∩ allowed by the nogood of `lemma` at `depth`, whose conditions
  /// hold now.
  virtual void nogood(int lemma, int depth) = 0;
};

}  // namespace coba::temporal
