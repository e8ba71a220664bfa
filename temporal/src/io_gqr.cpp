#include <algorithm>
#include <cctype>
#include <charconv>
#include <istream>
#include <ostream>
#include <sstream>

#include "coba/io/input.hpp"
#include "coba/temporal/io.hpp"

namespace coba::temporal {

namespace {

// Both fill `out` (cleared first): the reader keeps one buffer of each for
// all lines instead of allocating two vectors per line.
void tokens_of(std::string_view line, std::vector<std::string_view>& out) {
  out.clear();
  std::size_t pos = 0;
  while (pos < line.size()) {
    while (pos < line.size() && (line[pos] == ' ' || line[pos] == '\t' || line[pos] == '\r')) ++pos;
    if (pos >= line.size()) break;
    std::size_t end = pos;
    while (end < line.size() && line[end] != ' ' && line[end] != '\t' && line[end] != '\r') ++end;
    out.push_back(line.substr(pos, end - pos));
    pos = end;
  }
}

bool parse_index(std::string_view token, long long& value) {
  if (token.empty() || token.size() > 18) return false;
  const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  return ec == std::errc{} && ptr == token.data() + token.size();
}

// Splits "( < m )" and also the compact GQR spellings "(<" or "m)".
void relation_tokens(const std::vector<std::string_view>& tokens, std::size_t from, std::vector<std::string_view>& out) {
  out.clear();
  for (std::size_t t = from; t < tokens.size(); ++t) {
    std::string_view tok = tokens[t];
    if (tok.size() > 1 && tok.front() == '(') {
      out.push_back("(");
      tok.remove_prefix(1);
    }
    if (tok.size() > 1 && tok.back() == ')') {
      out.push_back(tok.substr(0, tok.size() - 1));
      out.push_back(")");
      continue;
    }
    out.push_back(tok);
  }
}

class GqrReader {
 public:
  GqrReader(std::istream& in, std::string_view source) : in_(in) { result_.error.source = source; }

  ListReadResult run() {
    std::string line;
    while (std::getline(in_, line)) {
      ++line_no_;
      tokens_of(line, tokens_);
      const auto& tokens = tokens_;
      if (tokens.empty() || tokens[0].front() == '%') continue;
      if (!open_ ? !header(tokens, line) : !body(tokens)) return std::move(result_);
    }
    if (in_.bad()) return fail("read error");
    if (open_) return fail("network \"" + current_.name + "\" (header on line " + std::to_string(header_line_) +
                           ") is not terminated: expected a line with '.'");
    if (result_.networks.empty()) {
      line_no_ = 0;
      return fail("no network found: expected a header '<max index> #<name>'");
    }
    return std::move(result_);
  }

 private:
  ListReadResult fail(std::string message) {
    result_.networks.clear();
    result_.error.line = line_no_;
    result_.error.message = std::move(message);
    // A copy: header()/body() discard the return value and run() then
    // returns result_, which must still hold the error.
    return result_;
  }

  bool header(const std::vector<std::string_view>& tokens, const std::string& line) {
    long long max_index = 0;
    if (!parse_index(tokens[0], max_index)) {
      fail("expected a header '<max index> #<name>', found \"" + std::string(tokens[0]) + "\"");
      return false;
    }
    if (max_index < 0) {
      fail("the max index in the header must be >= 0, found " + std::to_string(max_index));
      return false;
    }
    if (max_index >= kMaxVariables) {
      fail("the header declares " + std::to_string(max_index + 1) + " variables; at most " +
           std::to_string(kMaxVariables) + " are supported");
      return false;
    }
    const std::size_t hash = line.find('#');
    if (tokens.size() < 2 || tokens[1].front() != '#') {
      fail("expected '#<name>' after the max index in the header");
      return false;
    }
    std::string name = line.substr(hash + 1);
    while (!name.empty() && (name.back() == '\r' || name.back() == ' ' || name.back() == '\t')) name.pop_back();
    current_ = ConstraintList{std::move(name), std::vector<Sort>(static_cast<std::size_t>(max_index + 1), Sort::Interval), {}};
    seen_constraint_ = false;
    open_ = true;
    header_line_ = line_no_;
    return true;
  }

  bool body(const std::vector<std::string_view>& tokens) {
    if (tokens[0] == ".") {
      if (tokens.size() > 1) {
        fail("unexpected \"" + std::string(tokens[1]) + "\" after '.'");
        return false;
      }
      result_.networks.push_back(std::move(current_));
      open_ = false;
      return true;
    }
    if (tokens[0] == "points") return points(tokens);
    return constraint(tokens);
  }

  bool index_of(std::string_view token, const char* what, int& out) {
    long long value = 0;
    if (!parse_index(token, value)) {
      fail(std::string("expected ") + what + " (an integer index), found \"" + std::string(token) + "\"");
      return false;
    }
    if (value < 0 || value >= current_.size()) {
      fail(std::string(what) + " " + std::to_string(value) + " is out of range: the header declares indices 0.." +
           std::to_string(current_.size() - 1));
      return false;
    }
    out = static_cast<int>(value);
    return true;
  }

  bool points(const std::vector<std::string_view>& tokens) {
    if (seen_constraint_) {
      fail("a 'points' line must come before the network's constraints");
      return false;
    }
    if (tokens.size() < 2) {
      fail("expected one or more variable indices after 'points'");
      return false;
    }
    for (std::size_t t = 1; t < tokens.size(); ++t) {
      int v = 0;
      if (!index_of(tokens[t], "a point index", v)) return false;
      current_.sorts[static_cast<std::size_t>(v)] = Sort::Point;
    }
    return true;
  }

  bool constraint(const std::vector<std::string_view>& tokens) {
    int i = 0, j = 0;
    if (!index_of(tokens[0], "the first variable", i)) return false;
    if (tokens.size() < 2) {
      fail("expected '<i> <j> ( <relations> )'");
      return false;
    }
    if (!index_of(tokens[1], "the second variable", j)) return false;
    if (i == j) {
      fail("a constraint must relate two distinct variables, found " + std::to_string(i) + " and " + std::to_string(j));
      return false;
    }
    relation_tokens(tokens, 2, rel_tokens_);
    const auto& rel_tokens = rel_tokens_;
    if (rel_tokens.empty() || rel_tokens.front() != "(") {
      fail("expected '(' to open the relation after \"" + std::to_string(i) + " " + std::to_string(j) + "\"");
      return false;
    }
    Relation rel{};
    const SortPair pair = current_.pair(i, j);
    std::size_t t = 1;
    for (; t < rel_tokens.size() && rel_tokens[t] != ")"; ++t) {
      const auto basic = parse_basic(pair, rel_tokens[t]);
      if (!basic) {
        fail(unknown_relation_message(pair, rel_tokens[t]));
        return false;
      }
      rel |= Relation::basic(*basic);
    }
    if (t == rel_tokens.size()) {
      fail("expected ')' to close the relation");
      return false;
    }
    if (t + 1 != rel_tokens.size()) {
      fail("unexpected \"" + std::string(rel_tokens[t + 1]) + "\" after ')'");
      return false;
    }
    current_.constraints.push_back({i, j, rel});
    seen_constraint_ = true;
    return true;
  }

  std::istream& in_;
  ListReadResult result_;
  ConstraintList current_;
  std::vector<std::string_view> tokens_, rel_tokens_;  // of the current line
  bool open_ = false;
  bool seen_constraint_ = false;
  int line_no_ = 0;
  int header_line_ = 0;
};

}  // namespace

ListReadResult read_gqr_lists(std::istream& in, std::string_view source) { return GqrReader(in, source).run(); }

ListReadResult read_network_file_lists(const std::string& path) {
  // The format is told by the first character that is not a space. The
  // whole input is read first (through io's guards: `-`, pipes, devices and
  // size limits), so a pipe needs no seeking back.
  io::InputText input = io::read_input(path, io::Expect::Text);
  if (!input.ok()) {
    ListReadResult r;
    r.error = std::move(input.error);
    return r;
  }
  const auto first = std::find_if(input.text.begin(), input.text.end(),
                                  [](char c) { return std::isspace(static_cast<unsigned char>(c)) == 0; });
  const bool json = first != input.text.end() && (*first == '{' || *first == '[');
  std::istringstream in(std::move(input.text));
  const std::string source = io::source_name(path);
  return json ? read_json_lists(in, source) : read_gqr_lists(in, source);
}

namespace {
ReadResult dense(ListReadResult lists) {
  ReadResult out;
  out.error = std::move(lists.error);
  out.networks.reserve(lists.networks.size());
  for (const ConstraintList& list : lists.networks) out.networks.push_back(make_dense(list));
  return out;
}
}  // namespace

ReadResult read_gqr(std::istream& in, std::string_view source) { return dense(read_gqr_lists(in, source)); }
ReadResult read_json(std::istream& in, std::string_view source) { return dense(read_json_lists(in, source)); }
ReadResult read_network_file(const std::string& path) { return dense(read_network_file_lists(path)); }

void write_gqr(std::ostream& out, const Network& net) {
  out << net.size() - 1 << " #" << net.name << '\n';
  bool any_point = false;
  for (int i = 0; i < net.size(); ++i) {
    if (net.sorts[static_cast<std::size_t>(i)] != Sort::Point) continue;
    out << (any_point ? " " : "points ") << i;
    any_point = true;
  }
  if (any_point) out << '\n';
  for (int i = 0; i < net.size(); ++i) {
    for (int j = i + 1; j < net.size(); ++j) {
      const Relation r = net.at(i, j);
      if (r == Relation::universal(net.pair(i, j))) continue;
      out << i << ' ' << j << ' ' << format_relation(r, net.pair(i, j)) << '\n';
    }
  }
  out << ".\n";
}

}  // namespace coba::temporal
