#include "coba/temporal/proof_writer.hpp"

#include <ostream>
#include <string>

namespace coba::temporal {

ProofWriter::ProofWriter(const Network& input) : input_(input) {}

void ProofWriter::revise(int a, int b, int c, Relation result) {
  events_.push_back({Kind::Revise, a, b, c, result});
}
void ProofWriter::empty(int a, int b) { events_.push_back({Kind::Empty, a, b, -1, {}}); }
void ProofWriter::begin_split(int i, int j) {
  if (!searching_) {
    searching_ = true;
    search_begin_ = events_.size();
    events_.push_back({Kind::Descent, -1, -1, -1, {}});
  }
  events_.push_back({Kind::Split, i, j, -1, {}});
  split_stack_.emplace_back(i, j);
}
void ProofWriter::branch(Relation piece) {
  const auto [i, j] = split_stack_.back();
  events_.push_back({Kind::Branch, i, j, -1, piece});
}
void ProofWriter::restart() {
  if (searching_) events_.resize(search_begin_);
  searching_ = false;
  split_stack_.clear();
}

void ProofWriter::restart_with_lemma() {
  // Lemmas are numbered by these calls, so one is recorded even for a
  // descent without splits; nothing can cite it, so write_unsat drops it.
  if (!searching_) {
    search_begin_ = events_.size();
    events_.push_back({Kind::Descent, -1, -1, -1, {}});
  }
  events_[search_begin_].kind = Kind::Lemma;
  for (std::size_t k = 0; k < split_stack_.size(); ++k) events_.push_back({Kind::Open, -1, -1, -1, {}});
  events_.push_back({Kind::EndLemma, -1, -1, -1, {}});
  searching_ = false;
  split_stack_.clear();
}

void ProofWriter::nogood(int lemma, int depth) { events_.push_back({Kind::Nogood, lemma, depth, -1, {}}); }

void ProofWriter::end_split() {
  events_.push_back({Kind::EndSplit, -1, -1, -1, {}});
  split_stack_.pop_back();
}

// A refuted leaf block is the run of revisions between the start (or a
// branch) and its `empty`. Walking it backwards from the empty edge, a
// revision is needed when it narrows an edge needed later; it then needs the
// two edges it composed. Revisions outside leaf blocks are all kept: nested
// blocks may depend on them.
std::vector<std::uint8_t> ProofWriter::kept_events() const {
  std::vector<std::uint8_t> keep(events_.size(), 1);
  const auto n = static_cast<std::size_t>(input_.size());
  std::vector<std::uint32_t> needed_stamp(n * n, 0);
  std::uint32_t stamp = 0;
  auto key = [n](int a, int b) {
    return a < b ? static_cast<std::size_t>(a) * n + static_cast<std::size_t>(b)
                 : static_cast<std::size_t>(b) * n + static_cast<std::size_t>(a);
  };
  for (std::size_t e = 0; e < events_.size(); ++e) {
    if (events_[e].kind != Kind::Empty) continue;
    std::size_t begin = e;
    while (begin > 0 && events_[begin - 1].kind == Kind::Revise) --begin;
    const bool leaf = begin == 0 || events_[begin - 1].kind == Kind::Branch;
    if (!leaf) continue;
    ++stamp;
    needed_stamp[key(events_[e].a, events_[e].b)] = stamp;
    for (std::size_t r = e; r-- > begin;) {
      const Event& ev = events_[r];
      if (needed_stamp[key(ev.a, ev.b)] != stamp) {
        keep[r] = 0;
        continue;
      }
      needed_stamp[key(ev.a, ev.c)] = stamp;
      needed_stamp[key(ev.c, ev.b)] = stamp;
    }
  }
  return keep;
}

void ProofWriter::write_header(std::ostream& out, const char* claim) const {
  // The name is the rest of its line: control characters would break it.
  std::string name = input_.name;
  for (char& ch : name) {
    if (static_cast<unsigned char>(ch) < 0x20) ch = ' ';
  }
  out << "qcn-proof 1\nname " << name << "\nvars " << input_.size() << '\n';
  for (int i = 0; i < input_.size(); ++i) {
    if (input_.sorts[static_cast<std::size_t>(i)] == Sort::Point) out << "point " << i << '\n';
  }
  for (int i = 0; i < input_.size(); ++i) {
    for (int j = i + 1; j < input_.size(); ++j) {
      const Relation r = input_.at(i, j);
      if (r == Relation::universal(input_.pair(i, j))) continue;
      out << "con " << i << ' ' << j;
      if (!r.empty()) out << ' ' << relation_names(r, input_.pair(i, j));
      out << '\n';
    }
  }
  out << claim << '\n';
}

// A lemma no kept part of the proof cites is left out, and the rest are
// renumbered. Lemma k cites only lemmas before it, so one backward pass
// decides which are needed: those the body cites, then those they cite.
std::vector<int> ProofWriter::lemma_numbers(std::vector<std::uint8_t>& keep) const {
  struct Span {
    std::size_t begin = 0, end = 0;  // [Lemma, EndLemma]
  };
  std::vector<Span> spans;
  std::vector<std::uint8_t> needed;
  bool inside = false;
  for (std::size_t e = 0; e < events_.size(); ++e) {
    const Kind kind = events_[e].kind;
    if (kind == Kind::Lemma) {
      spans.push_back({e, e});
      needed.push_back(0);
      inside = true;
    }
    if (kind == Kind::EndLemma) {
      spans.back().end = e;
      inside = false;
    }
    if (kind == Kind::Nogood && !inside) needed[static_cast<std::size_t>(events_[e].a)] = 1;  // cited by the body
  }
  for (std::size_t k = spans.size(); k-- > 0;) {
    if (needed[k] == 0) continue;
    for (std::size_t e = spans[k].begin; e <= spans[k].end; ++e) {
      if (events_[e].kind == Kind::Nogood) needed[static_cast<std::size_t>(events_[e].a)] = 1;
    }
  }
  std::vector<int> number(spans.size(), -1);
  int next = 0;
  for (std::size_t k = 0; k < spans.size(); ++k) {
    if (needed[k] != 0) {
      number[k] = next++;
      continue;
    }
    for (std::size_t e = spans[k].begin; e <= spans[k].end; ++e) keep[e] = 0;
  }
  return number;
}

void ProofWriter::write_unsat(std::ostream& out) const {
  write_header(out, "unsat");
  std::vector<std::uint8_t> keep = kept_events();
  const std::vector<int> lemma_number = lemma_numbers(keep);
  for (std::size_t e = 0; e < events_.size(); ++e) {
    if (keep[e] == 0) continue;
    const Event& ev = events_[e];
    switch (ev.kind) {
      case Kind::Revise: {
        out << "r " << ev.a << ' ' << ev.b << ' ' << ev.c;
        if (!ev.rel.empty()) out << ' ' << relation_names(ev.rel, input_.pair(ev.a, ev.b));
        out << '\n';
        break;
      }
      case Kind::Empty: out << "empty " << ev.a << ' ' << ev.b << '\n'; break;
      case Kind::Split: out << "split " << ev.a << ' ' << ev.b << '\n'; break;
      case Kind::Branch: out << "branch " << relation_names(ev.rel, input_.pair(ev.a, ev.b)) << '\n'; break;
      case Kind::EndSplit: out << "endsplit\n"; break;
      case Kind::Descent: break;
      case Kind::Lemma: out << "lemma\n"; break;
      case Kind::Open: out << "open\n"; break;
      case Kind::EndLemma: out << "endlemma\n"; break;
      case Kind::Nogood: out << "nogood " << lemma_number[static_cast<std::size_t>(ev.a)] << ' ' << ev.b << '\n'; break;
    }
  }
  out << "end\n";
}

void ProofWriter::write_sat(std::ostream& out, const std::vector<Endpoints>& endpoints) const {
  write_header(out, "sat");
  for (std::size_t v = 0; v < endpoints.size(); ++v) {
    out << "x " << v << ' ' << endpoints[v].lo << ' ' << endpoints[v].hi << '\n';
  }
  out << "end\n";
}

}  // namespace coba::temporal
