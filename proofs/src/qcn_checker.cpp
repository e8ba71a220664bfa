#include "coba/proofs/qcn_checker.hpp"

#include "coba/io/input.hpp"

#include <algorithm>
#include <charconv>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <new>
#include <optional>
#include <utility>

#include "coba/proofs/endpoint_algebra.hpp"

namespace coba::proofs {
namespace {

// A syntax error: the file cannot be read as proofs. Caught in check_proof_stream.
struct SyntaxError {
  std::uint64_t line;
  std::string what;
};

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

// The meaningful lines of a stream: blank lines and `%` comments are skipped.
class Lines {
 public:
  explicit Lines(std::istream& in) : in_(in) {}

  // Advances to the next meaningful line; false at end of input (or on a read error).
  bool next() {
    while (std::getline(in_, text_)) {
      ++number_;
      tokenize();
      if (tokens_.empty() || tokens_.front().front() == '%') continue;
      return true;
    }
    tokens_.clear();
    text_.clear();
    return false;
  }

  std::uint64_t number() const { return number_; }
  const std::string& text() const { return text_; }
  const std::vector<std::string_view>& tokens() const { return tokens_; }
  std::string_view keyword() const { return tokens_.front(); }
  bool read_error() const { return in_.bad(); }

 private:
  void tokenize() {
    tokens_.clear();
    const std::string_view s = text_;
    std::size_t i = 0;
    while (i < s.size()) {
      while (i < s.size() && is_space(s[i])) ++i;
      const std::size_t start = i;
      while (i < s.size() && !is_space(s[i])) ++i;
      if (i > start) tokens_.push_back(s.substr(start, i - start));
    }
  }

  std::istream& in_;
  std::string text_;
  std::vector<std::string_view> tokens_;
  std::uint64_t number_ = 0;
};

std::string quoted(std::string_view tok) {
  std::string out = "`";
  // Keep messages printable and short whatever the input holds.
  for (char c : tok.substr(0, 40)) out += (static_cast<unsigned char>(c) < 0x20) ? '?' : c;
  if (tok.size() > 40) out += "...";
  out += '`';
  return out;
}

std::string pair_kind(Sort a, Sort b) {
  auto word = [](Sort s) { return s == Sort::interval ? std::string("interval") : std::string("point"); };
  return word(a) + "-" + word(b);
}

// "N_31" as in the format's examples; "N_12,3" once an index has several digits.
std::string entry(std::uint32_t a, std::uint32_t b) {
  if (a < 10 && b < 10) return "N_" + std::to_string(a) + std::to_string(b);
  return "N_" + std::to_string(a) + "," + std::to_string(b);
}

// One trail entry: the value N_ab had before a change made inside a split.
struct Undo {
  std::uint32_t a, b;
  Mask old;
};

// A split being checked.
struct Frame {
  std::uint32_t i, j;
  Mask label;              // N_ij before the split
  Mask covered = 0;        // union of the branch pieces so far
  Mask refuted_before_last = 0;  // union of the pieces before the current branch
  std::size_t trail_mark;  // trail size before the split
  std::uint64_t split_line;
  std::uint64_t branch_line = 0;  // line of the current branch, 0 before the first
};

struct Constraint {
  std::uint32_t i, j;
  Mask rel;
  std::uint64_t line;
};

// What a lemma proves for one split on its open path (docs/proof-format.md):
// every solution with N_ij ⊆ within for each condition has N_target ⊆ allowed.
struct Condition {
  std::uint32_t i, j;
  Mask within;
};
struct Nogood {
  bool derived = false;  // false: no split was left open at this depth
  std::vector<Condition> conditions;
  std::uint32_t i = 0, j = 0;
  Mask allowed = 0;
};
using Lemma = std::vector<Nogood>;  // by depth of the open split

class Parser {
 public:
  explicit Parser(Lines& lines) : lines_(lines), alg_(Algebra::instance()) {}

  ProofVerdict parse_proof();

 private:
  [[noreturn]] void syntax(std::string what) const { throw SyntaxError{lines_.number(), std::move(what)}; }

  // Advances to the next meaningful line; at end of input the proof is missing its `end`.
  void next_line(std::string_view expected) {
    if (!lines_.next()) {
      if (lines_.read_error()) throw SyntaxError{lines_.number() + 1, "read error"};
      throw SyntaxError{lines_.number() + 1, "unexpected end of file: expected " + std::string(expected) +
                                                 " (missing `end` of the proof at line " +
                                                 std::to_string(verdict_.line) + ")"};
    }
  }

  void expect_tokens(std::size_t count) const {
    const auto& t = lines_.tokens();
    if (t.size() > count) syntax("unexpected " + quoted(t[count]) + " after `" + std::string(t[0]) + "`");
    if (t.size() < count) syntax("`" + std::string(t[0]) + "` needs " + std::to_string(count - 1) + " argument(s)");
  }

  void expect_min_tokens(std::size_t count) const {
    const auto& t = lines_.tokens();
    if (t.size() < count)
      syntax("`" + std::string(t[0]) + "` needs at least " + std::to_string(count - 1) + " argument(s)");
  }

  static std::optional<std::uint64_t> unsigned_number(std::string_view tok) {
    if (tok.empty()) return std::nullopt;
    for (char c : tok)
      if (c < '0' || c > '9') return std::nullopt;
    std::uint64_t v = 0;
    const auto [ptr, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), v);
    if (ec != std::errc() || ptr != tok.data() + tok.size()) return std::numeric_limits<std::uint64_t>::max();
    return v;
  }

  std::uint32_t index(std::string_view tok) const {
    const auto v = unsigned_number(tok);
    if (!v) syntax("expected a variable index, found " + quoted(tok));
    if (*v >= n_)
      syntax("variable index " + quoted(tok) + " out of range (vars " + std::to_string(n_) + ")");
    return static_cast<std::uint32_t>(*v);
  }

  std::uint64_t count(std::string_view tok) const {
    const auto v = unsigned_number(tok);
    if (!v) syntax("expected a non-negative number, found " + quoted(tok));
    return *v;
  }

  std::int64_t integer(std::string_view tok) const {
    std::int64_t v = 0;
    const bool digits = !tok.empty() && tok.find_first_not_of("0123456789", tok[0] == '-' ? 1 : 0) ==
                                            std::string_view::npos && tok != "-";
    const auto [ptr, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), v);
    if (!digits || ec != std::errc() || ptr != tok.data() + tok.size())
      syntax("expected a 64-bit integer endpoint, found " + quoted(tok));
    return v;
  }

  // The relation named by tokens [from, end) for the pair (a, b).
  Mask relation(std::size_t from, std::uint32_t a, std::uint32_t b) const {
    const Sort sa = sorts_[a], sb = sorts_[b];
    const auto& t = lines_.tokens();
    Mask r = 0;
    for (std::size_t k = from; k < t.size(); ++k) {
      const auto bit = basic_index(sa, sb, t[k]);
      if (!bit) {
        std::string names;
        for (auto nm : basic_names(sa, sb)) names += " " + std::string(nm);
        syntax("unknown relation name " + quoted(t[k]) + " for the " + pair_kind(sa, sb) + " pair (" +
               std::to_string(a) + ", " + std::to_string(b) + "); expected one of" + names);
      }
      r = static_cast<Mask>(r | (1u << *bit));
    }
    return r;
  }

  std::string show(std::uint32_t a, std::uint32_t b, Mask r) const {
    return format_relation(sorts_[a], sorts_[b], r);
  }

  // Records the first semantic error; the rest of the proof is still parsed.
  void fail(std::uint64_t line, const std::string& what) {
    if (!ok_) return;
    ok_ = false;
    verdict_.error = "line " + std::to_string(line) + ": " + what;
  }

  void parse_header();
  void parse_sat();
  void parse_unsat();

  // The network state of an unsat body.
  Mask get(std::uint32_t a, std::uint32_t b) const { return net_[std::size_t{a} * n_ + b]; }
  void set(std::uint32_t a, std::uint32_t b, Mask r) {
    if ((!frames_.empty() || in_lemma_) && r != get(a, b)) trail_.push_back({a, b, get(a, b)});
    net_[std::size_t{a} * n_ + b] = r;
    net_[std::size_t{b} * n_ + a] = alg_.converse(sorts_[a], sorts_[b], r);
  }
  void undo_to(std::size_t mark) {
    while (trail_.size() > mark) {
      const Undo u = trail_.back();
      trail_.pop_back();
      net_[std::size_t{u.a} * n_ + u.b] = u.old;
      net_[std::size_t{u.b} * n_ + u.a] = alg_.converse(sorts_[u.a], sorts_[u.b], u.old);
    }
  }

  Lines& lines_;
  const Algebra& alg_;
  ProofVerdict verdict_;
  bool ok_ = true;
  std::uint64_t n_ = 0;
  std::vector<Sort> sorts_;
  std::vector<Constraint> cons_;
  std::vector<Mask> net_;
  std::vector<Undo> trail_;
  std::vector<Frame> frames_;
  // Lemmas: the ones completed so far, and the one being read (in_lemma_).
  std::vector<Lemma> lemmas_;
  Lemma lemma_;
  bool in_lemma_ = false;
  std::size_t lemma_trail_mark_ = 0;
  std::uint64_t lemma_line_ = 0;
};

ProofVerdict Parser::parse_proof() {
  verdict_ = ProofVerdict{};
  verdict_.line = lines_.number();
  ok_ = true;
  const auto& t = lines_.tokens();
  if (t.size() < 2 || t[1] != "1") syntax("unsupported proof version: expected `qcn-proof 1`");
  expect_tokens(2);
  parse_header();
  if (verdict_.claim == "sat") parse_sat();
  else parse_unsat();
  verdict_.valid = ok_;
  return verdict_;
}

void Parser::parse_header() {
  next_line("`name`");
  if (lines_.keyword() != "name") syntax("expected `name`, found " + quoted(lines_.keyword()));
  {
    std::string_view rest = lines_.text();
    rest.remove_prefix(rest.find("name") + 4);
    while (!rest.empty() && is_space(rest.front())) rest.remove_prefix(1);
    while (!rest.empty() && is_space(rest.back())) rest.remove_suffix(1);
    verdict_.name = std::string(rest);
  }
  next_line("`vars`");
  if (lines_.keyword() != "vars") syntax("expected `vars`, found " + quoted(lines_.keyword()));
  expect_tokens(2);
  const auto v = unsigned_number(lines_.tokens()[1]);
  if (!v) syntax("expected the number of variables, found " + quoted(lines_.tokens()[1]));
  if (*v > kMaxVars)
    syntax("vars " + quoted(lines_.tokens()[1]) + " exceeds the checker's limit of " + std::to_string(kMaxVars));
  n_ = *v;
  sorts_.assign(n_, Sort::interval);
  cons_.clear();
  for (;;) {
    next_line("`point`, `con`, `sat` or `unsat`");
    const auto kw = lines_.keyword();
    if (kw == "point") {
      expect_tokens(2);
      if (!cons_.empty()) syntax("`point` after a `con`: point lines must precede the constraints");
      sorts_[index(lines_.tokens()[1])] = Sort::point;
    } else if (kw == "con") {
      expect_min_tokens(3);
      const auto i = index(lines_.tokens()[1]);
      const auto j = index(lines_.tokens()[2]);
      if (i == j) syntax("`con " + std::to_string(i) + " " + std::to_string(j) + "` needs i != j");
      cons_.push_back({i, j, relation(3, i, j), lines_.number()});
    } else if (kw == "sat" || kw == "unsat") {
      expect_tokens(1);
      verdict_.claim = std::string(kw);
      return;
    } else {
      syntax("expected `point`, `con`, `sat` or `unsat`, found " + quoted(kw));
    }
  }
}

void Parser::parse_sat() {
  std::vector<Endpoints> model(n_);
  std::vector<std::uint64_t> seen(n_, 0);  // line of variable i's x line, 0 if none
  for (;;) {
    next_line("`x` or `end`");
    const auto kw = lines_.keyword();
    if (kw == "end") {
      expect_tokens(1);
      break;
    }
    if (kw != "x") syntax("expected `x` or `end` in the model of a sat proof, found " + quoted(kw));
    expect_tokens(4);
    const auto i = index(lines_.tokens()[1]);
    const Endpoints e{integer(lines_.tokens()[2]), integer(lines_.tokens()[3])};
    const auto line = lines_.number();
    if (seen[i] != 0) {
      fail(line, "duplicate x line for variable " + std::to_string(i) + " (first at line " +
                     std::to_string(seen[i]) + ")");
      continue;
    }
    seen[i] = line;
    model[i] = e;
    if (!well_formed(sorts_[i], e)) {
      fail(line, sorts_[i] == Sort::interval
                     ? "interval " + std::to_string(i) + " has lo >= hi (" + std::to_string(e.lo) + " " +
                           std::to_string(e.hi) + ")"
                     : "point " + std::to_string(i) + " has lo != hi (" + std::to_string(e.lo) + " " +
                           std::to_string(e.hi) + ")");
    }
  }
  if (!ok_) return;
  for (std::uint64_t i = 0; i < n_; ++i)
    if (seen[i] == 0) return fail(lines_.number(), "no x line for variable " + std::to_string(i));
  for (const Constraint& c : cons_) {
    const int b = basic_of(sorts_[c.i], model[c.i], sorts_[c.j], model[c.j]);
    if (!((c.rel >> b) & 1u))
      return fail(c.line, "the model violates con " + std::to_string(c.i) + " " + std::to_string(c.j) + " " +
                              show(c.i, c.j, c.rel) + ": x lines " + std::to_string(seen[c.i]) + " and " +
                              std::to_string(seen[c.j]) + " give " +
                              show(c.i, c.j, static_cast<Mask>(1u << b)));
  }
}

void Parser::parse_unsat() {
  // The initial state: universal everywhere, then the input constraints (and converses).
  net_.assign(n_ * n_, 0);
  trail_.clear();
  frames_.clear();
  lemmas_.clear();
  lemma_.clear();
  in_lemma_ = false;
  for (std::uint32_t a = 0; a < n_; ++a)
    for (std::uint32_t b = 0; b < n_; ++b) net_[std::size_t{a} * n_ + b] = universal(sorts_[a], sorts_[b]);
  for (const Constraint& c : cons_) set(c.i, c.j, static_cast<Mask>(get(c.i, c.j) & c.rel));

  // The innermost open block is either still open (it needs `r`s then `empty` or `split`),
  // waiting for the first `branch` of its split, or closed (refuted by `empty`/`endsplit`).
  // Inside a lemma a block may also end `opened`: by a split closed with
  // `open` (left unexplored), which only a split closed by `open` may hold as
  // its last branch.
  enum class State { open, first_branch, closed, opened } state = State::open;
  std::uint64_t closed_by = 0;  // line that closed the block

  auto unrefuted = [&](std::uint64_t line) {
    if (frames_.empty())
      fail(line, "the body of the unsat proof ends without being refuted (no `empty` or `split` closes it)");
    else
      fail(line, "the block of the branch at line " + std::to_string(frames_.back().branch_line) +
                     " ends without being refuted (no `empty` or `split` closes it)");
  };
  auto must_be_open = [&](std::string_view kw) {
    if (state == State::first_branch) syntax("expected `branch` after the `split`, found `" + std::string(kw) + "`");
    if (state == State::closed || state == State::opened)
      syntax("`" + std::string(kw) + "` after the block was closed at line " + std::to_string(closed_by) +
             "; expected " + (frames_.empty() ? (in_lemma_ ? "`endlemma`" : "`end`") : "`branch` or `endsplit`"));
  };
  auto distinct = [&](std::initializer_list<std::uint32_t> v) {
    for (auto p = v.begin(); p != v.end(); ++p)
      for (auto q = p + 1; q != v.end(); ++q)
        if (*p == *q) return false;
    return true;
  };

  auto expected = [&]() -> std::string {
    switch (state) {
      case State::first_branch: return in_lemma_ ? "`branch` or `open`" : "`branch`";
      case State::closed:
        if (frames_.empty()) return in_lemma_ ? "`endlemma`" : "`end`";
        return in_lemma_ ? "`branch`, `endsplit` or `open`" : "`branch` or `endsplit`";
      case State::opened: return frames_.empty() ? "`endlemma`" : "`open`";
      case State::open: break;
    }
    if (frames_.empty()) return in_lemma_ ? "`r`, `empty`, `split` or `nogood`" : "`r`, `empty`, `split`, `nogood`, `lemma` or `end`";
    return in_lemma_ ? "`r`, `empty`, `split`, `branch`, `endsplit`, `nogood` or `open`"
                     : "`r`, `empty`, `split`, `branch`, `endsplit` or `nogood`";
  };

  for (;;) {
    next_line(expected());
    const auto& t = lines_.tokens();
    const auto kw = lines_.keyword();
    const auto line = lines_.number();
    if (kw == "r") {
      must_be_open(kw);
      expect_min_tokens(4);
      const auto a = index(t[1]), b = index(t[2]), c = index(t[3]);
      const Mask claimed = relation(4, a, b);
      ++verdict_.revisions;
      if (!ok_) continue;
      if (!distinct({a, b, c})) {
        fail(line, "revision " + std::to_string(a) + " " + std::to_string(b) + " " + std::to_string(c) +
                       " needs three distinct variables");
        continue;
      }
      const Mask composed = alg_.compose(sorts_[a], sorts_[c], sorts_[b], get(a, c), get(c, b));
      const Mask result = static_cast<Mask>(get(a, b) & composed);
      if (result != claimed) {
        fail(line, "revision " + std::to_string(a) + " " + std::to_string(b) + " " + std::to_string(c) +
                       " claims " + show(a, b, claimed) + " but " + entry(a, b) + " ∩ (" + entry(a, c) +
                       " ∘ " + entry(c, b) + ") = " + show(a, b, result));
        continue;
      }
      set(a, b, result);
    } else if (kw == "empty") {
      must_be_open(kw);
      expect_tokens(3);
      const auto a = index(t[1]), b = index(t[2]);
      state = State::closed;
      closed_by = line;
      if (!ok_) continue;
      if (a == b) fail(line, "`empty " + std::to_string(a) + " " + std::to_string(b) + "` needs a != b");
      else if (get(a, b) != 0)
        fail(line, "`empty " + std::to_string(a) + " " + std::to_string(b) + "` but " + entry(a, b) + " = " +
                       show(a, b, get(a, b)));
    } else if (kw == "split") {
      must_be_open(kw);
      expect_tokens(3);
      const auto i = index(t[1]), j = index(t[2]);
      if (frames_.size() >= kMaxSplitDepth)
        syntax("splits nested deeper than the checker's limit of " + std::to_string(kMaxSplitDepth));
      ++verdict_.splits;
      if (ok_ && i == j) fail(line, "`split " + std::to_string(i) + " " + std::to_string(j) + "` needs i != j");
      frames_.push_back({i, j, ok_ ? get(i, j) : Mask{0}, 0, 0, trail_.size(), line, 0});
      state = State::first_branch;
    } else if (kw == "branch") {
      if (frames_.empty()) syntax("`branch` outside a split");
      expect_min_tokens(1);
      if (state == State::open) unrefuted(line);
      if (state == State::opened)
        syntax("`branch` after a branch left open (line " + std::to_string(frames_.back().branch_line) +
               "); a split with an open branch ends with `open`");
      Frame& f = frames_.back();
      const Mask piece = relation(1, f.i, f.j);
      ++verdict_.branches;
      f.branch_line = line;
      state = State::open;
      if (!ok_) continue;
      undo_to(f.trail_mark);
      f.refuted_before_last = f.covered;
      f.covered = static_cast<Mask>(f.covered | piece);
      set(f.i, f.j, static_cast<Mask>(get(f.i, f.j) & piece));
    } else if (kw == "endsplit") {
      if (frames_.empty()) syntax("`endsplit` outside a split");
      expect_tokens(1);
      if (state == State::first_branch) syntax("a split needs at least one `branch` before `endsplit`");
      if (state == State::open) unrefuted(line);
      if (state == State::opened)
        syntax("`endsplit` after a branch left open (line " + std::to_string(frames_.back().branch_line) +
               "); a split with an open branch ends with `open`");
      const Frame f = frames_.back();
      frames_.pop_back();
      if (ok_ && (f.label & ~f.covered) != 0)
        fail(line, "the branches of the split at line " + std::to_string(f.split_line) + " cover " +
                       show(f.i, f.j, f.covered) + " but " + entry(f.i, f.j) + " = " + show(f.i, f.j, f.label));
      if (ok_) undo_to(f.trail_mark);
      state = State::closed;
      closed_by = line;
    } else if (kw == "open") {
      // Closes the innermost split of a lemma unexplored: its refuted
      // branches give the nogood of its depth, under the splits around it.
      if (!in_lemma_) syntax("`open` outside a lemma");
      if (frames_.empty()) syntax("`open` outside a split");
      expect_tokens(1);
      if (state == State::open) unrefuted(line);
      const Frame f = frames_.back();
      frames_.pop_back();
      const std::size_t depth = frames_.size();
      if (lemma_.size() <= depth) lemma_.resize(depth + 1);
      if (ok_) {
        // Refuted: every branch but the last when that one was left open.
        Mask refuted = f.covered;
        if (state == State::opened) refuted = f.refuted_before_last;
        Nogood& g = lemma_[depth];
        g.derived = true;
        g.conditions.clear();
        for (const Frame& around : frames_) g.conditions.push_back({around.i, around.j, around.covered});
        g.i = f.i;
        g.j = f.j;
        g.allowed = static_cast<Mask>(universal(sorts_[f.i], sorts_[f.j]) & ~refuted);
        undo_to(f.trail_mark);
      }
      state = State::opened;
      closed_by = line;
    } else if (kw == "lemma") {
      expect_tokens(1);
      if (in_lemma_) syntax("`lemma` inside the lemma at line " + std::to_string(lemma_line_));
      if (!frames_.empty()) syntax("`lemma` inside the split at line " + std::to_string(frames_.back().split_line));
      must_be_open(kw);
      in_lemma_ = true;
      lemma_line_ = line;
      lemma_trail_mark_ = trail_.size();
      lemma_.clear();
    } else if (kw == "endlemma") {
      expect_tokens(1);
      if (!in_lemma_) syntax("`endlemma` outside a lemma");
      if (!frames_.empty())
        syntax("`endlemma` inside the split at line " + std::to_string(frames_.back().split_line) +
               " (missing `open` or `endsplit`)");
      if (state == State::open)
        syntax("the lemma at line " + std::to_string(lemma_line_) + " ends with an open block: it needs a split or `empty`");
      if (ok_) undo_to(lemma_trail_mark_);
      in_lemma_ = false;
      lemmas_.push_back(std::move(lemma_));
      lemma_.clear();
      state = State::open;
    } else if (kw == "nogood") {
      must_be_open(kw);
      expect_tokens(3);
      const std::uint64_t which = count(t[1]), depth = count(t[2]);
      if (which >= lemmas_.size())
        syntax("`nogood " + std::string(t[1]) + " " + std::string(t[2]) + "`: only " + std::to_string(lemmas_.size()) +
               " lemma(s) completed so far");
      const Lemma& lemma = lemmas_[which];
      if (depth >= lemma.size() || !lemma[depth].derived)
        syntax("`nogood " + std::string(t[1]) + " " + std::string(t[2]) + "`: lemma " + std::string(t[1]) +
               " leaves no split open at depth " + std::string(t[2]));
      ++verdict_.nogoods;
      if (!ok_) continue;
      const Nogood& g = lemma[depth];
      bool holds = true;
      for (const Condition& c : g.conditions) {
        if ((get(c.i, c.j) & ~c.within) != 0) {
          fail(line, "nogood " + std::to_string(which) + " " + std::to_string(depth) + " needs " + entry(c.i, c.j) +
                         " within " + show(c.i, c.j, c.within) + " but " + entry(c.i, c.j) + " = " +
                         show(c.i, c.j, get(c.i, c.j)));
          holds = false;
          break;
        }
      }
      if (holds) set(g.i, g.j, static_cast<Mask>(get(g.i, g.j) & g.allowed));
    } else if (kw == "end") {
      expect_tokens(1);
      if (in_lemma_) syntax("`end` inside the lemma at line " + std::to_string(lemma_line_) + " (missing `endlemma`)");
      if (!frames_.empty())
        syntax("`end` inside the split at line " + std::to_string(frames_.back().split_line) +
               " (missing `endsplit`)");
      if (state == State::open) unrefuted(line);
      break;
    } else {
      syntax("expected " + expected() + " in the refutation of an unsat proof, found " + quoted(kw));
    }
  }
  net_.clear();
  net_.shrink_to_fit();
  trail_.clear();
  trail_.shrink_to_fit();
}

}  // namespace

bool CheckReport::all_valid() const {
  if (!readable || proofs.empty()) return false;
  for (const auto& p : proofs)
    if (!p.valid) return false;
  return true;
}

CheckReport check_proof_stream(std::istream& in, std::string_view source_name) {
  CheckReport report;
  Lines lines(in);
  try {
    Parser parser(lines);
    while (lines.next()) {
      if (lines.keyword() != "qcn-proof") {
        throw SyntaxError{lines.number(), "expected `qcn-proof 1`, found " + quoted(lines.keyword())};
      }
      report.proofs.push_back(parser.parse_proof());
    }
    if (lines.read_error()) throw SyntaxError{lines.number() + 1, "read error"};
    if (report.proofs.empty()) throw SyntaxError{std::max<std::uint64_t>(lines.number(), 1), "no proof in the input (expected `qcn-proof 1`)"};
  } catch (const SyntaxError& e) {
    report.readable = false;
    report.error = std::string(source_name) + ":" + std::to_string(e.line) + ": " + e.what;
  } catch (const std::bad_alloc&) {
    report.readable = false;
    report.error = std::string(source_name) + ":" + std::to_string(lines.number()) + ": out of memory";
  }
  return report;
}

CheckReport check_proof_file(const std::string& path) {
  io::InputFile in(path, io::Expect::Text);
  CheckReport report;
  if (in.ok()) report = check_proof_stream(in.stream(), io::source_name(path));
  if (!in.ok()) {
    // A guard ended the stream: its reason, not the parser's "unexpected end".
    report = {};
    report.readable = false;
    report.error = in.error().describe();
  }
  return report;
}

}  // namespace coba::proofs
