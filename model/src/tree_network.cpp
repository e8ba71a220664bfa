#include "coba/model/tree_network.hpp"

#include <chrono>
#include <fmt/format.h>
#include <map>
#include <ostream>

#include "coba/temporal/proof_writer.hpp"

namespace coba::model {
namespace {

using temporal::Relation;
using temporal::SortPair;

std::string_view word(SortPair pair, std::string_view name) {
  static const std::map<std::string_view, std::string_view> interval_interval{
      {"=", "equals"}, {"<", "before"}, {">", "after"}, {"d", "during"}, {"di", "contains"},
      {"o", "overlaps"}, {"oi", "is overlapped by"}, {"m", "meets"}, {"mi", "is met by"},
      {"s", "starts"}, {"si", "is started by"}, {"f", "finishes"}, {"fi", "is finished by"}};
  static const std::map<std::string_view, std::string_view> interval_point{
      {">", "after"}, {"si", "starts at"}, {"di", "contains"}, {"fi", "ends at"}, {"<", "before"}};
  static const std::map<std::string_view, std::string_view> point_interval{
      {"<", "before"}, {"s", "is the start of"}, {"d", "is during"}, {"f", "is the end of"}, {">", "after"}};
  static const std::map<std::string_view, std::string_view> point_point{{"<", "before"}, {"=", "equals"}, {">", "after"}};
  const auto& table = pair == temporal::kIntervalInterval ? interval_interval
                      : pair == temporal::kIntervalPoint  ? interval_point
                      : pair == temporal::kPointInterval  ? point_interval
                                                          : point_point;
  const auto it = table.find(name);
  return it == table.end() ? name : it->second;
}

Relation named(SortPair pair, std::initializer_list<const char*> names) {
  Relation rel{};
  for (const char* n : names) rel |= Relation::basic(*temporal::parse_basic(pair, n));
  return rel;
}

std::string time_name(double t) { return fmt::format("time {}", t); }

class Compiler {
 public:
  Compiler(const IndexedInstance& ix, const std::vector<int>& or_choice) : ix_(ix), choice_(or_choice) {}

  TreeNetwork run() {
    const Instance& inst = *ix_.source;
    out_.node_variable.assign(ix_.nodes.size(), -1);
    // Variables: included nodes, then milestones of included AND nodes, then absolute times.
    std::vector<int> included;
    std::vector<int> stack{ix_.root};
    while (!stack.empty()) {
      const int v = stack.back();
      stack.pop_back();
      included.push_back(v);
      const IndexedNode& n = ix_.nodes[static_cast<std::size_t>(v)];
      if (n.kind == NodeKind::And) {
        for (auto it = n.children.rbegin(); it != n.children.rend(); ++it) stack.push_back(*it);
      } else if (n.kind == NodeKind::Or && choice_[static_cast<std::size_t>(v)] >= 0) {
        stack.push_back(choice_[static_cast<std::size_t>(v)]);
      }
    }
    for (const int v : included) {
      out_.node_variable[static_cast<std::size_t>(v)] = add_variable(temporal::Sort::Interval, node_id(v));
    }
    std::map<std::pair<int, std::size_t>, int> milestone_variable;
    std::map<double, int> time_variable;
    const auto time_var = [&](double t) {
      const auto it = time_variable.find(t);
      if (it != time_variable.end()) return it->second;
      return time_variable[t] = -1;  // allocated below, once all are known
    };
    for (const int v : included) {
      const TaskNode& n = inst.tree.nodes[static_cast<std::size_t>(v)];
      if (n.window.release) time_var(*n.window.release);
      if (n.window.deadline) time_var(*n.window.deadline);
      if (ix_.nodes[static_cast<std::size_t>(v)].kind != NodeKind::And) continue;
      for (std::size_t m = 0; m < n.milestones.size(); ++m) {
        milestone_variable[{v, m}] = add_variable(temporal::Sort::Point, n.milestones[m].id);
        if (n.milestones[m].at) time_var(*n.milestones[m].at);
      }
      for (const PointConstraint& pc : n.point_constraints) {
        if (pc.time) time_var(*pc.time);
      }
    }
    for (auto& [t, var] : time_variable) var = add_variable(temporal::Sort::Point, time_name(t));
    out_.network = temporal::make_network(sorts_, inst.name);

    // The user's constraints first: cores are reported in their terms.
    for (const int v : included) {
      const IndexedNode& n = ix_.nodes[static_cast<std::size_t>(v)];
      const TaskNode& tn = inst.tree.nodes[static_cast<std::size_t>(v)];
      const std::string base = fmt::format("/tree/nodes/{}", v);
      if (n.kind != NodeKind::And) continue;
      for (std::size_t c = 0; c < n.interval_constraints.size(); ++c) {
        const IndexedConstraint& ic = n.interval_constraints[c];
        add(var(ic.first), var(ic.second), ic.relation,
            describe_relation(node_id(ic.first), temporal::kIntervalInterval, ic.relation, node_id(ic.second)),
            fmt::format("{}/constraints/{}", base, c));
      }
      for (std::size_t c = 0; c < n.point_constraints.size(); ++c) {
        const IndexedPointConstraint& pc = n.point_constraints[c];
        const int point = pc.milestone >= 0 ? milestone_variable.at({v, static_cast<std::size_t>(pc.milestone)})
                                            : time_variable.at(pc.time);
        const std::string point_name = pc.milestone >= 0 ? tn.milestones[static_cast<std::size_t>(pc.milestone)].id
                                                         : time_name(pc.time);
        add(var(pc.node), point, pc.relation,
            describe_relation(node_id(pc.node), temporal::kIntervalPoint, pc.relation, point_name),
            fmt::format("{}/point_constraints/{}", base, c));
      }
    }
    for (const int v : included) {
      const TaskNode& tn = inst.tree.nodes[static_cast<std::size_t>(v)];
      const std::string base = fmt::format("/tree/nodes/{}", v);
      if (tn.window.release) {
        add(time_variable.at(*tn.window.release), var(v), named(temporal::kPointInterval, {"<", "s"}),
            fmt::format("{} starts at or after {} (its release)", tn.id, *tn.window.release), base + "/window/release");
      }
      if (tn.window.deadline) {
        add(time_variable.at(*tn.window.deadline), var(v), named(temporal::kPointInterval, {"f", ">"}),
            fmt::format("{} ends by {} (its deadline)", tn.id, *tn.window.deadline), base + "/window/deadline");
      }
      const IndexedNode& n = ix_.nodes[static_cast<std::size_t>(v)];
      if (n.kind == NodeKind::And) {
        for (std::size_t m = 0; m < tn.milestones.size(); ++m) {
          const int mv = milestone_variable.at({v, m});
          add(mv, var(v), named(temporal::kPointInterval, {"s", "d", "f"}),
              fmt::format("milestone {} lies within {}", tn.milestones[m].id, tn.id), fmt::format("{}/milestones/{}", base, m));
          if (tn.milestones[m].at) {
            add(mv, time_variable.at(*tn.milestones[m].at), named(temporal::kPointPoint, {"="}),
                fmt::format("milestone {} is at {}", tn.milestones[m].id, *tn.milestones[m].at),
                fmt::format("{}/milestones/{}/at", base, m));
          }
        }
        for (const int c : n.children) {
          add(var(c), var(v), named(temporal::kIntervalInterval, {"s", "d", "f", "="}),
              fmt::format("{} lies within its parent {} (implied)", node_id(c), tn.id), "");
        }
      } else if (n.kind == NodeKind::Or && choice_[static_cast<std::size_t>(v)] >= 0) {
        const int c = choice_[static_cast<std::size_t>(v)];
        add(var(c), var(v), named(temporal::kIntervalInterval, {"="}),
            fmt::format("{} is the chosen branch of {} (implied)", node_id(c), tn.id), "");
      }
    }
    for (auto a = time_variable.begin(); a != time_variable.end(); ++a) {
      for (auto b = std::next(a); b != time_variable.end(); ++b) {
        add(a->second, b->second, named(temporal::kPointPoint, {"<"}), fmt::format("{} < {}", a->first, b->first), "", true);
      }
    }
    return std::move(out_);
  }

 private:
  int add_variable(temporal::Sort sort, std::string name) {
    sorts_.push_back(sort);
    out_.names.push_back(std::move(name));
    return static_cast<int>(sorts_.size()) - 1;
  }
  [[nodiscard]] int var(int node) const { return out_.node_variable[static_cast<std::size_t>(node)]; }
  [[nodiscard]] const std::string& node_id(int node) const {
    return ix_.source->tree.nodes[static_cast<std::size_t>(node)].id;
  }
  void add(int i, int j, Relation rel, std::string description, std::string path, bool fixed = false) {
    temporal::constrain(out_.network, i, j, rel);
    out_.constraints.push_back({i, j, rel, std::move(description), std::move(path), fixed});
  }

  const IndexedInstance& ix_;
  const std::vector<int>& choice_;
  std::vector<temporal::Sort> sorts_;
  TreeNetwork out_;
};

std::string join_core(const std::vector<std::string>& core) {
  if (core.size() == 1) return core.front() + " cannot hold";
  std::string s;
  for (std::size_t k = 0; k < core.size(); ++k) {
    if (k > 0) s += k + 1 == core.size() ? " and " : ", ";
    s += core[k];
  }
  return s + " cannot all hold";
}

class TreeSearch {
 public:
  TreeSearch(const IndexedInstance& ix, const TreeCheckOptions& options, std::ostream* proof)
      : ix_(ix), options_(options), proof_(proof), choice_(ix.nodes.size(), -1) {}

  TreeCheck run() {
    const auto begin = std::chrono::steady_clock::now();
    const bool found = visit();
    if (found) {
      result_.status = temporal::SolveStatus::Consistent;
      result_.choice = choices();
    } else if (result_.reason.empty()) {
      result_.status = temporal::SolveStatus::Inconsistent;
    } else {
      result_.status = temporal::SolveStatus::Unknown;
    }
    result_.stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
    return std::move(result_);
  }

 private:
  /// True when a consistent completion of the current choice exists. On false,
  /// either every completion was refuted or result_.reason says why not known.
  bool visit() {
    if (result_.stats.choices >= options_.choice_limit) {
      result_.reason = fmt::format("choice limit {} reached", options_.choice_limit);
      return false;
    }
    ++result_.stats.choices;
    const TreeNetwork tree = compile_tree(ix_, choice_);
    ++result_.stats.solves;
    const temporal::SolveResult solved = temporal::solve(tree.network, options_.solve);
    if (solved.status == temporal::SolveStatus::Unknown) {
      result_.reason = "temporal search limit reached: " + solved.reason;
      return false;
    }
    if (solved.status == temporal::SolveStatus::Inconsistent) {
      refute(tree);
      return false;
    }
    for (const int v : ix_.preorder) {
      if (ix_.nodes[static_cast<std::size_t>(v)].kind != NodeKind::Or || choice_[static_cast<std::size_t>(v)] >= 0) continue;
      if (tree.node_variable[static_cast<std::size_t>(v)] < 0) continue;
      for (const int c : ix_.nodes[static_cast<std::size_t>(v)].children) {
        choice_[static_cast<std::size_t>(v)] = c;
        if (visit()) return true;
        if (!result_.reason.empty()) return false;
      }
      choice_[static_cast<std::size_t>(v)] = -1;
      return false;
    }
    return true;
  }

  [[nodiscard]] std::vector<std::pair<std::string, std::string>> choices() const {
    std::vector<std::pair<std::string, std::string>> out;
    const auto& nodes = ix_.source->tree.nodes;
    for (const int v : ix_.preorder) {
      const int c = choice_[static_cast<std::size_t>(v)];
      if (c >= 0) out.emplace_back(nodes[static_cast<std::size_t>(v)].id, nodes[static_cast<std::size_t>(c)].id);
    }
    return out;
  }

  void refute(const TreeNetwork& tree) {
    ++result_.stats.refuted;
    Refutation r;
    r.choices = choices();
    if (static_cast<int>(result_.refutations.size()) < options_.explained_refutations) {
      // Deletion: drop each constraint in turn if the rest is still inconsistent.
      std::vector<std::size_t> keep;
      for (std::size_t k = 0; k < tree.constraints.size(); ++k) {
        if (!tree.constraints[k].fixed) keep.push_back(k);
      }
      for (std::size_t pos = 0; pos < keep.size();) {
        std::vector<std::size_t> trial = keep;
        trial.erase(trial.begin() + static_cast<std::ptrdiff_t>(pos));
        ++result_.stats.solves;
        if (temporal::solve(network_of(tree, trial), options_.solve).status == temporal::SolveStatus::Inconsistent) {
          keep = std::move(trial);
        } else {
          ++pos;
        }
      }
      for (const std::size_t k : keep) r.core.push_back(tree.constraints[k].description);
      r.explanation = join_core(r.core);
      if (!r.choices.empty()) {
        std::string with;
        for (const auto& [o, c] : r.choices) with += (with.empty() ? "" : ", ") + o + " -> " + c;
        r.explanation = "with " + with + ": " + r.explanation;
      }
    }
    if (proof_ != nullptr) {
      temporal::ProofWriter writer(tree.network);
      ++result_.stats.solves;
      (void)temporal::solve(tree.network, options_.solve, &writer);
      *proof_ << "% task tree " << ix_.source->name;
      for (const auto& [o, c] : r.choices) *proof_ << ", " << o << " -> " << c;
      *proof_ << '\n';
      for (std::size_t v = 0; v < tree.names.size(); ++v) *proof_ << "% variable " << v << ": " << tree.names[v] << '\n';
      writer.write_unsat(*proof_);
    }
    result_.refutations.push_back(std::move(r));
  }

  const IndexedInstance& ix_;
  const TreeCheckOptions& options_;
  std::ostream* proof_;
  std::vector<int> choice_;
  TreeCheck result_;
};

}  // namespace

std::string describe_relation(const std::string& x, SortPair pair, Relation rel, const std::string& y) {
  std::string words;
  const int count = temporal::basic_count(pair);
  int listed = 0;
  for (int b = 0; b < count; ++b) {
    if (!rel.has(b)) continue;
    if (listed++ > 0) words += " or ";
    words += word(pair, temporal::basic_name(pair, b));
  }
  if (listed == 0) words = "(empty relation)";
  return x + " " + words + " " + y;
}

TreeNetwork compile_tree(const IndexedInstance& ix, const std::vector<int>& or_choice) {
  return Compiler(ix, or_choice).run();
}

temporal::Network network_of(const TreeNetwork& tree, const std::vector<std::size_t>& keep) {
  temporal::Network net = temporal::make_network(tree.network.sorts, tree.network.name);
  for (const std::size_t k : keep) {
    const CompiledConstraint& c = tree.constraints[k];
    temporal::constrain(net, c.i, c.j, c.relation);
  }
  for (const CompiledConstraint& c : tree.constraints) {
    if (c.fixed) temporal::constrain(net, c.i, c.j, c.relation);
  }
  return net;
}

TreeCheck check_tree(const IndexedInstance& ix, const TreeCheckOptions& options, std::ostream* proof) {
  return TreeSearch(ix, options, proof).run();
}

}  // namespace coba::model
