// Records what reasoning streams through ProofTracer and writes it in the
// `qcn-proof 1` format (docs/proof-format.md), which proofs/ checks.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <vector>

#include "coba/temporal/network.hpp"
#include "coba/temporal/semantics.hpp"
#include "coba/temporal/tracer.hpp"

namespace coba::temporal {

class ProofWriter final : public ProofTracer {
 public:
  /// `input` is the network as given (before any reasoning); it is embedded
  /// in the proof. It must outlive the writer.
  explicit ProofWriter(const Network& input);

  void revise(int a, int b, int c, Relation result) override;
  void empty(int a, int b) override;
  void begin_split(int i, int j) override;
  void branch(Relation piece) override;
  void end_split() override;
  void restart() override;
  void restart_with_lemma() override;
  void nogood(int lemma, int depth) override;

  /// Writes the refutation recorded so far. Revisions of a branch refuted
  /// directly (no nested split) are trimmed to those its conflict depends on,
  /// and lemmas no kept line cites are left out.
  void write_unsat(std::ostream& out) const;
  /// Writes a model proof: the input and the endpoints.
  void write_sat(std::ostream& out, const std::vector<Endpoints>& endpoints) const;

  [[nodiscard]] std::size_t events() const { return events_.size(); }

 private:
  // Descent: where a descent's first split is; written as `lemma` once the
  // descent becomes one (Lemma), else not at all.
  enum class Kind : std::uint8_t { Revise, Empty, Split, Branch, EndSplit, Descent, Lemma, Open, EndLemma, Nogood };
  struct Event {
    Kind kind;
    int a, b, c;
    Relation rel;
  };
  void write_header(std::ostream& out, const char* claim) const;
  [[nodiscard]] std::vector<std::uint8_t> kept_events() const;
  // Drops (in `keep`) the lemmas nothing kept cites; the others' numbers in
  // the written proof, by the writer's numbering (-1: dropped).
  [[nodiscard]] std::vector<int> lemma_numbers(std::vector<std::uint8_t>& keep) const;

  const Network& input_;
  std::vector<Event> events_;
  std::vector<std::pair<int, int>> split_stack_;
  std::size_t search_begin_ = 0;  // index of the first split event, once there is one
  bool searching_ = false;
};

}  // namespace coba::temporal
