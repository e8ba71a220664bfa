#include "coba/model/json_io.hpp"

#include "json_pointer.hpp"
#include "coba/io/input.hpp"
#include "coba/io/json.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <ostream>
#include <set>
#include <sstream>
#include <unordered_map>

namespace coba::model {
namespace {

using nlohmann::json;
using ordered_json = nlohmann::ordered_json;

/// A shape error at a JSON pointer; thrown inside the reader only.
struct ShapeError {
  std::string path;
  std::string message;
};

using detail::at;

const char* type_name(const json& v) {
  if (v.is_null()) return "null";
  if (v.is_boolean()) return "a boolean";
  if (v.is_number()) return "a number";
  if (v.is_string()) return "a string";
  if (v.is_array()) return "an array";
  return "an object";
}

void expect_object(const json& v, const std::string& path, const char* what) {
  if (!v.is_object()) throw ShapeError{path.empty() ? "/" : path, std::string("expected ") + what + ", found " + type_name(v)};
}

/// Rejects members outside `allowed` (usually typos); `meta` is always allowed.
void check_members(const json& obj, const std::string& path, std::initializer_list<const char*> allowed) {
  for (auto it = obj.begin(); it != obj.end(); ++it) {
    if (it.key() == "meta") continue;
    const bool known = std::any_of(allowed.begin(), allowed.end(), [&](const char* a) { return it.key() == a; });
    if (known) continue;
    std::string list;
    for (const char* a : allowed) list += std::string(list.empty() ? "" : ", ") + a;
    throw ShapeError{at(path, it.key()), "unknown member \"" + it.key() + "\" (expected one of: " + list + ", meta)"};
  }
}

const json* find(const json& obj, const char* key) {
  const auto it = obj.find(key);
  return it == obj.end() ? nullptr : &*it;
}

const json& require(const json& obj, const std::string& path, const char* key) {
  const json* v = find(obj, key);
  if (v == nullptr) throw ShapeError{path.empty() ? "/" : path, std::string("missing member \"") + key + "\""};
  return *v;
}

std::string as_string(const json& v, const std::string& path) {
  if (!v.is_string()) throw ShapeError{path, std::string("expected a string, found ") + type_name(v)};
  return v.get<std::string>();
}

double as_number(const json& v, const std::string& path) {
  if (!v.is_number()) throw ShapeError{path, std::string("expected a number, found ") + type_name(v)};
  const double d = v.get<double>();
  if (!std::isfinite(d)) throw ShapeError{path, "number out of range"};
  return d;
}

bool as_bool(const json& v, const std::string& path) {
  if (!v.is_boolean()) throw ShapeError{path, std::string("expected true or false, found ") + type_name(v)};
  return v.get<bool>();
}

const json& as_array(const json& v, const std::string& path, const char* what) {
  if (!v.is_array()) throw ShapeError{path, std::string("expected an array of ") + what + ", found " + type_name(v)};
  return v;
}

Point2 as_point(const json& v, const std::string& path) {
  if (!v.is_array() || v.size() != 2) throw ShapeError{path, "expected a position [x, y]"};
  return {as_number(v[0], at(path, std::size_t{0})), as_number(v[1], at(path, std::size_t{1}))};
}

std::optional<double> optional_number(const json& obj, const std::string& path, const char* key) {
  const json* v = find(obj, key);
  if (v == nullptr) return std::nullopt;
  return as_number(*v, at(path, key));
}

std::string optional_string(const json& obj, const std::string& path, const char* key, std::string fallback = {}) {
  const json* v = find(obj, key);
  return v == nullptr ? fallback : as_string(*v, at(path, key));
}

temporal::Relation as_relation(const json& v, const std::string& path, temporal::SortPair pair) {
  as_array(v, path, "relation names");
  temporal::Relation rel{};
  for (std::size_t k = 0; k < v.size(); ++k) {
    const std::string name = as_string(v[k], at(path, k));
    const auto basic = temporal::parse_basic(pair, name);
    if (!basic) {
      const std::string names = temporal::relation_names(temporal::Relation::universal(pair), pair);
      throw ShapeError{at(path, k), "unknown relation \"" + name + "\" (expected one of: " + names + ")"};
    }
    rel |= temporal::Relation::basic(*basic);
  }
  return rel;
}

NodeKind as_kind(const json& v, const std::string& path) {
  std::string s = as_string(v, path);
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::toupper(c)); });
  if (s == "AND") return NodeKind::And;
  if (s == "OR") return NodeKind::Or;
  if (s == "LEAF") return NodeKind::Leaf;
  throw ShapeError{path, "unknown node kind \"" + v.get<std::string>() + "\" (expected AND, OR or LEAF)"};
}

void check_format(const json& doc, const char* expected) {
  if (const json* f = find(doc, "format")) {
    const std::string s = as_string(*f, "/format");
    if (s != expected) throw ShapeError{"/format", "unsupported format \"" + s + "\" (expected \"" + expected + "\")"};
  }
}

Window read_window(const json& v, const std::string& path) {
  expect_object(v, path, "a window {\"release\": .., \"deadline\": ..}");
  check_members(v, path, {"release", "deadline"});
  return {optional_number(v, path, "release"), optional_number(v, path, "deadline")};
}

TaskNode read_node(const json& v, const std::string& path) {
  expect_object(v, path, "a task node object");
  TaskNode node;
  node.id = as_string(require(v, path, "id"), at(path, "id"));
  node.kind = as_kind(require(v, path, "kind"), at(path, "kind"));
  if (const json* w = find(v, "window")) node.window = read_window(*w, at(path, "window"));
  // Members of the wrong kind of node that the types can still hold (children
  // of a leaf, constraints under an OR node) are validate()'s to report.
  if (node.kind == NodeKind::Leaf) {
    check_members(v, path, {"id", "kind", "window", "location", "capable", "duration", "children", "milestones",
                            "constraints", "point_constraints"});
    node.location = as_point(require(v, path, "location"), at(path, "location"));
    const json& capable = as_array(require(v, path, "capable"), at(path, "capable"), "type ids");
    for (std::size_t k = 0; k < capable.size(); ++k) {
      node.capable_types.push_back(as_string(capable[k], at(at(path, "capable"), k)));
    }
    node.duration = as_number(require(v, path, "duration"), at(path, "duration"));
  } else {
    check_members(v, path, {"id", "kind", "window", "children", "milestones", "constraints", "point_constraints"});
  }
  const json* children_json = find(v, "children");
  if (children_json == nullptr && node.kind != NodeKind::Leaf) {
    throw ShapeError{path, std::string("missing member \"children\" (an ") + to_string(node.kind) + " node has children)"};
  }
  if (children_json != nullptr) {
    const json& children = as_array(*children_json, at(path, "children"), "node ids");
    for (std::size_t k = 0; k < children.size(); ++k) {
      node.children.push_back(as_string(children[k], at(at(path, "children"), k)));
    }
  }
  if (const json* ms = find(v, "milestones")) {
    const std::string mpath = at(path, "milestones");
    as_array(*ms, mpath, "milestones");
    for (std::size_t k = 0; k < ms->size(); ++k) {
      const std::string p = at(mpath, k);
      expect_object((*ms)[k], p, "a milestone {\"id\": .., \"at\": ..}");
      check_members((*ms)[k], p, {"id", "at"});
      node.milestones.push_back({as_string(require((*ms)[k], p, "id"), at(p, "id")), optional_number((*ms)[k], p, "at")});
    }
  }
  if (const json* cs = find(v, "constraints")) {
    const std::string cpath = at(path, "constraints");
    as_array(*cs, cpath, "constraints");
    for (std::size_t k = 0; k < cs->size(); ++k) {
      const std::string p = at(cpath, k);
      const json& c = (*cs)[k];
      expect_object(c, p, "a constraint {\"first\": .., \"second\": .., \"relation\": [..]}");
      check_members(c, p, {"first", "second", "relation"});
      node.interval_constraints.push_back({as_string(require(c, p, "first"), at(p, "first")),
                                           as_string(require(c, p, "second"), at(p, "second")),
                                           as_relation(require(c, p, "relation"), at(p, "relation"),
                                                       temporal::kIntervalInterval)});
    }
  }
  if (const json* cs = find(v, "point_constraints")) {
    const std::string cpath = at(path, "point_constraints");
    as_array(*cs, cpath, "point constraints");
    for (std::size_t k = 0; k < cs->size(); ++k) {
      const std::string p = at(cpath, k);
      const json& c = (*cs)[k];
      expect_object(c, p, "a point constraint {\"node\": .., \"milestone\" or \"time\": .., \"relation\": [..]}");
      check_members(c, p, {"node", "milestone", "time", "relation"});
      PointConstraint pc;
      pc.node = as_string(require(c, p, "node"), at(p, "node"));
      const json* m = find(c, "milestone");
      const json* t = find(c, "time");
      if ((m == nullptr) == (t == nullptr)) {
        throw ShapeError{p, "expected exactly one of \"milestone\" (a milestone id) and \"time\" (an absolute time)"};
      }
      if (m != nullptr) pc.milestone = as_string(*m, at(p, "milestone"));
      if (t != nullptr) pc.time = as_number(*t, at(p, "time"));
      pc.relation = as_relation(require(c, p, "relation"), at(p, "relation"), temporal::kIntervalPoint);
      node.point_constraints.push_back(std::move(pc));
    }
  }
  return node;
}

Bid read_bid(const json& v, const std::string& path) {
  expect_object(v, path, "a bid object");
  check_members(v, path, {"robot", "node", "cost", "duration", "earliest_start", "executor"});
  Bid bid;
  bid.robot = as_string(require(v, path, "robot"), at(path, "robot"));
  bid.node = as_string(require(v, path, "node"), at(path, "node"));
  bid.cost = as_number(require(v, path, "cost"), at(path, "cost"));
  bid.duration = as_number(require(v, path, "duration"), at(path, "duration"));
  bid.earliest_start = optional_number(v, path, "earliest_start").value_or(0.0);
  bid.executor = optional_string(v, path, "executor");
  if (const json* e = find(v, "executor"); e != nullptr && bid.executor.empty()) {
    throw ShapeError{at(path, "executor"), "expected a robot id (omit \"executor\" for a direct bid)"};
  }
  return bid;
}

/// A robot's own decompositions (eq. 1's c^dec), appended to the instance's.
void read_decompositions(const json& v, const std::string& path, const std::string& robot, Instance& inst) {
  as_array(v, path, "decompositions");
  for (std::size_t k = 0; k < v.size(); ++k) {
    const std::string p = at(path, k);
    expect_object(v[k], p, "a decomposition {\"node\": .., \"leaves\": [..]}");
    check_members(v[k], p, {"node", "leaves"});
    Decomposition d;
    d.robot = robot;
    d.node = as_string(require(v[k], p, "node"), at(p, "node"));
    const std::string lpath = at(p, "leaves");
    const json& leaves = as_array(require(v[k], p, "leaves"), lpath, "decomposition leaves");
    for (std::size_t l = 0; l < leaves.size(); ++l) {
      const std::string lp = at(lpath, l);
      expect_object(leaves[l], lp, "a decomposition leaf {\"location\": [x, y], \"duration\": ..}");
      check_members(leaves[l], lp, {"location", "duration"});
      d.leaves.push_back({as_point(require(leaves[l], lp, "location"), at(lp, "location")),
                          as_number(require(leaves[l], lp, "duration"), at(lp, "duration"))});
    }
    inst.decompositions.push_back(std::move(d));
  }
}

struct Acquaintances {
  std::string path;
  std::vector<std::pair<std::string, std::pair<double, std::string>>> entries;  // id -> (degree, path)
};

void read_instance_doc(const json& doc, InstanceRead& out) {
  expect_object(doc, "", "an instance object");
  check_members(doc, "", {"format", "name", "types", "subnetworks", "robots", "tree", "bids", "auction", "cost_model"});
  check_format(doc, "coba-instance 1");
  Instance& inst = out.instance;
  inst.name = optional_string(doc, "", "name");

  const json& types = as_array(require(doc, "", "types"), "/types", "robot types");
  for (std::size_t k = 0; k < types.size(); ++k) {
    const std::string p = at("/types", k);
    expect_object(types[k], p, "a robot type {\"id\": .., \"speed\": .., \"work_factor\": ..}");
    check_members(types[k], p, {"id", "speed", "work_factor"});
    RobotType t;
    t.id = as_string(require(types[k], p, "id"), at(p, "id"));
    t.speed = optional_number(types[k], p, "speed").value_or(1.0);
    t.work_factor = optional_number(types[k], p, "work_factor").value_or(1.0);
    inst.types.push_back(std::move(t));
  }

  const json& robots = as_array(require(doc, "", "robots"), "/robots", "robots");
  std::vector<Acquaintances> acquaintances;
  for (std::size_t k = 0; k < robots.size(); ++k) {
    const std::string p = at("/robots", k);
    const json& r = robots[k];
    expect_object(r, p, "a robot object");
    check_members(r, p, {"id", "type", "position", "speed", "subnetwork", "acquaintances", "decompositions"});
    Robot robot;
    robot.id = as_string(require(r, p, "id"), at(p, "id"));
    robot.type = as_string(require(r, p, "type"), at(p, "type"));
    if (const json* pos = find(r, "position")) robot.position = as_point(*pos, at(p, "position"));
    robot.subnetwork = optional_string(r, p, "subnetwork", "N1");
    const auto speed = optional_number(r, p, "speed");
    double type_speed = 1.0;
    for (const RobotType& t : inst.types) {
      if (t.id == robot.type) type_speed = t.speed;
    }
    robot.speed = speed.value_or(type_speed);
    Acquaintances acq{at(p, "acquaintances"), {}};
    if (const json* a = find(r, "acquaintances")) {
      expect_object(*a, acq.path, "an object mapping robot ids to acquaintance degrees");
      for (auto it = a->begin(); it != a->end(); ++it) {
        const std::string ep = at(acq.path, it.key());
        acq.entries.push_back({it.key(), {as_number(it.value(), ep), ep}});
      }
    }
    acquaintances.push_back(std::move(acq));
    if (const json* ds = find(r, "decompositions")) read_decompositions(*ds, at(p, "decompositions"), robot.id, inst);
    inst.robots.push_back(std::move(robot));
  }

  if (const json* subs = find(doc, "subnetworks")) {
    as_array(*subs, "/subnetworks", "sub-network ids");
    for (std::size_t k = 0; k < subs->size(); ++k) inst.subnetworks.push_back(as_string((*subs)[k], at("/subnetworks", k)));
  } else {
    for (const Robot& r : inst.robots) {
      if (std::find(inst.subnetworks.begin(), inst.subnetworks.end(), r.subnetwork) == inst.subnetworks.end()) {
        inst.subnetworks.push_back(r.subnetwork);
      }
    }
  }

  // The acquaintance matrix: identity, then each robot's row as given.
  const auto n = static_cast<Eigen::Index>(inst.robots.size());
  inst.acquaintance = Eigen::MatrixXd::Identity(n, n);
  std::unordered_map<std::string, Eigen::Index> robot_index;
  for (Eigen::Index k = 0; k < n; ++k) robot_index.emplace(inst.robots[static_cast<std::size_t>(k)].id, k);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (const auto& [id, value] : acquaintances[static_cast<std::size_t>(i)].entries) {
      const auto it = robot_index.find(id);
      if (it == robot_index.end()) {
        out.problems.push_back({value.second, "unknown robot id \"" + id + "\""});
        continue;
      }
      inst.acquaintance(i, it->second) = value.first;
    }
  }

  const json& tree = require(doc, "", "tree");
  expect_object(tree, "/tree", "a task tree {\"root\": .., \"nodes\": [..]}");
  check_members(tree, "/tree", {"root", "nodes"});
  inst.tree.root = as_string(require(tree, "/tree", "root"), "/tree/root");
  const json& nodes = as_array(require(tree, "/tree", "nodes"), "/tree/nodes", "task nodes");
  for (std::size_t k = 0; k < nodes.size(); ++k) inst.tree.nodes.push_back(read_node(nodes[k], at("/tree/nodes", k)));

  if (const json* bids = find(doc, "bids")) {
    as_array(*bids, "/bids", "bids");
    for (std::size_t k = 0; k < bids->size(); ++k) inst.bids.push_back(read_bid((*bids)[k], at("/bids", k)));
  } else {
    out.bids_from_model = true;
  }

  const json& auction = require(doc, "", "auction");
  expect_object(auction, "/auction", "an auction {\"auctioneer\": .., \"reserve\": [..]}");
  check_members(auction, "/auction", {"auctioneer", "reserve"});
  inst.auction.auctioneer = as_string(require(auction, "/auction", "auctioneer"), "/auction/auctioneer");
  if (const json* reserve = find(auction, "reserve")) {
    as_array(*reserve, "/auction/reserve", "reserve entries");
    for (std::size_t k = 0; k < reserve->size(); ++k) {
      const std::string p = at("/auction/reserve", k);
      const json& r = (*reserve)[k];
      expect_object(r, p, "a reserve entry {\"node\": .., \"cost\": ..}");
      check_members(r, p, {"node", "cost", "duration", "earliest_start"});
      Reserve res;
      res.node = as_string(require(r, p, "node"), at(p, "node"));
      res.cost = as_number(require(r, p, "cost"), at(p, "cost"));
      // Absent: the leaf's nominal duration. A reserve on an unknown or inner
      // node is validate()'s to report; its duration then does not matter.
      const auto duration = optional_number(r, p, "duration");
      res.duration = 1.0;
      if (duration) {
        res.duration = *duration;
      } else {
        for (const TaskNode& node : inst.tree.nodes) {
          if (node.id == res.node && node.kind == NodeKind::Leaf) res.duration = node.duration;
        }
      }
      res.earliest_start = optional_number(r, p, "earliest_start").value_or(0.0);
      inst.auction.reserves.push_back(std::move(res));
    }
  } else {
    out.reserves_from_model = true;
  }

  if (const json* cm = find(doc, "cost_model")) {
    expect_object(*cm, "/cost_model", "cost model options");
    check_members(*cm, "/cost_model", {"inner_bids", "indirect_bids", "relay_cost_factor"});
    if (const json* v = find(*cm, "inner_bids")) out.cost_model.inner_bids = as_bool(*v, "/cost_model/inner_bids");
    if (const json* v = find(*cm, "indirect_bids")) out.cost_model.indirect_bids = as_bool(*v, "/cost_model/indirect_bids");
    out.cost_model.relay_cost_factor =
        optional_number(*cm, "/cost_model", "relay_cost_factor").value_or(out.cost_model.relay_cost_factor);
  }
}

void read_allocation_doc(const json& doc, Allocation& out) {
  expect_object(doc, "", "an allocation object");
  check_members(doc, "", {"format", "method", "awards", "milestones", "total_cost"});
  check_format(doc, "coba-allocation 1");
  out.method = optional_string(doc, "", "method");
  const json& awards = as_array(require(doc, "", "awards"), "/awards", "awards");
  for (std::size_t k = 0; k < awards.size(); ++k) {
    const std::string p = at("/awards", k);
    const json& a = awards[k];
    expect_object(a, p, "an award {\"node\": .., \"robot\": .., \"start\": ..}");
    check_members(a, p, {"node", "robot", "executor", "reserve", "start", "cost", "end"});
    Award award;
    award.node = as_string(require(a, p, "node"), at(p, "node"));
    const json* robot = find(a, "robot");
    const json* executor = find(a, "executor");
    const bool reserve = find(a, "reserve") != nullptr && as_bool(a["reserve"], at(p, "reserve"));
    if (reserve) {
      if (robot != nullptr || executor != nullptr) {
        throw ShapeError{p, "a reserve award (\"reserve\": true) names no \"robot\" or \"executor\""};
      }
      award.winner = WinnerKind::Reserve;
    } else {
      if (robot == nullptr) {
        throw ShapeError{p, "missing member \"robot\" (the winner; or \"reserve\": true for the auctioneer's reserve)"};
      }
      award.robot = as_string(*robot, at(p, "robot"));
      award.winner = WinnerKind::Direct;
      if (executor != nullptr) {
        award.executor = as_string(*executor, at(p, "executor"));
        award.winner = WinnerKind::Indirect;
      }
    }
    award.start = as_number(require(a, p, "start"), at(p, "start"));
    award.cost = optional_number(a, p, "cost");
    award.end = optional_number(a, p, "end");
    out.awards.push_back(std::move(award));
  }
  if (const json* ms = find(doc, "milestones")) {
    expect_object(*ms, "/milestones", "an object mapping milestone ids to times");
    for (auto it = ms->begin(); it != ms->end(); ++it) {
      out.milestones[it.key()] = as_number(it.value(), at("/milestones", it.key()));
    }
  }
  out.total_cost = optional_number(doc, "", "total_cost");
}


ordered_json relation_json(temporal::Relation rel, temporal::SortPair pair) {
  ordered_json names = ordered_json::array();
  for (int b = 0; b < temporal::basic_count(pair); ++b) {
    if (rel.has(b)) names.push_back(std::string(temporal::basic_name(pair, b)));
  }
  return names;
}

ordered_json point_json(Point2 p) { return ordered_json::array({p.x, p.y}); }

}  // namespace

InstanceRead parse_instance(std::string_view text, std::string_view source) {
  InstanceRead result;
  result.error.source = source;
  json doc;
  if (!io::parse_json(text, doc, result.error)) return result;
  try {
    read_instance_doc(doc, result);
  } catch (const ShapeError& e) {
    result.instance = {};
    result.problems.clear();
    result.error.path = e.path.empty() ? "/" : e.path;
    result.error.message = e.message;
  }
  return result;
}

AllocationRead parse_allocation(std::string_view text, std::string_view source) {
  AllocationRead result;
  result.error.source = source;
  json doc;
  if (!io::parse_json(text, doc, result.error)) return result;
  try {
    read_allocation_doc(doc, result.allocation);
  } catch (const ShapeError& e) {
    result.allocation = {};
    result.error.path = e.path.empty() ? "/" : e.path;
    result.error.message = e.message;
  }
  return result;
}

InstanceRead read_instance_file(const std::string& path) {
  io::InputText input = io::read_input(path, io::Expect::Json);
  if (!input.ok()) {
    InstanceRead result;
    result.error = std::move(input.error);
    return result;
  }
  return parse_instance(input.text, io::source_name(path));
}

AllocationRead read_allocation_file(const std::string& path) {
  io::InputText input = io::read_input(path, io::Expect::Json);
  if (!input.ok()) {
    AllocationRead result;
    result.error = std::move(input.error);
    return result;
  }
  return parse_allocation(input.text, io::source_name(path));
}

void write_instance(std::ostream& out, const Instance& instance) {
  ordered_json doc;
  doc["format"] = "coba-instance 1";
  if (!instance.name.empty()) doc["name"] = instance.name;
  doc["types"] = ordered_json::array();
  for (const RobotType& t : instance.types) {
    doc["types"].push_back({{"id", t.id}, {"speed", t.speed}, {"work_factor", t.work_factor}});
  }
  doc["subnetworks"] = instance.subnetworks;
  doc["robots"] = ordered_json::array();
  for (std::size_t i = 0; i < instance.robots.size(); ++i) {
    const Robot& r = instance.robots[i];
    ordered_json robot{{"id", r.id}, {"type", r.type}, {"position", point_json(r.position)}, {"speed", r.speed},
                       {"subnetwork", r.subnetwork}};
    ordered_json acq = ordered_json::object();
    for (std::size_t j = 0; j < instance.robots.size(); ++j) {
      if (i == j) continue;
      const auto ii = static_cast<Eigen::Index>(i), jj = static_cast<Eigen::Index>(j);
      if (ii < instance.acquaintance.rows() && jj < instance.acquaintance.cols() && instance.acquaintance(ii, jj) != 0.0) {
        acq[instance.robots[j].id] = instance.acquaintance(ii, jj);
      }
    }
    if (!acq.empty()) robot["acquaintances"] = acq;
    ordered_json decompositions = ordered_json::array();
    for (const Decomposition& d : instance.decompositions) {
      if (d.robot != r.id) continue;
      ordered_json leaves = ordered_json::array();
      for (const DecompositionLeaf& l : d.leaves) {
        leaves.push_back({{"location", point_json(l.location)}, {"duration", l.duration}});
      }
      decompositions.push_back({{"node", d.node}, {"leaves", leaves}});
    }
    if (!decompositions.empty()) robot["decompositions"] = decompositions;
    doc["robots"].push_back(std::move(robot));
  }
  ordered_json nodes = ordered_json::array();
  for (const TaskNode& n : instance.tree.nodes) {
    ordered_json node{{"id", n.id}, {"kind", to_string(n.kind)}};
    if (!n.window.empty()) {
      ordered_json w = ordered_json::object();
      if (n.window.release) w["release"] = *n.window.release;
      if (n.window.deadline) w["deadline"] = *n.window.deadline;
      node["window"] = w;
    }
    if (n.kind == NodeKind::Leaf) {
      node["location"] = point_json(n.location);
      node["capable"] = n.capable_types;
      node["duration"] = n.duration;
    } else {
      node["children"] = n.children;
    }
    if (!n.milestones.empty()) {
      ordered_json ms = ordered_json::array();
      for (const Milestone& m : n.milestones) {
        ordered_json mj{{"id", m.id}};
        if (m.at) mj["at"] = *m.at;
        ms.push_back(std::move(mj));
      }
      node["milestones"] = ms;
    }
    if (!n.interval_constraints.empty()) {
      ordered_json cs = ordered_json::array();
      for (const IntervalConstraint& c : n.interval_constraints) {
        cs.push_back({{"first", c.first}, {"second", c.second},
                      {"relation", relation_json(c.relation, temporal::kIntervalInterval)}});
      }
      node["constraints"] = cs;
    }
    if (!n.point_constraints.empty()) {
      ordered_json cs = ordered_json::array();
      for (const PointConstraint& c : n.point_constraints) {
        ordered_json cj{{"node", c.node}};
        if (c.milestone) cj["milestone"] = *c.milestone;
        if (c.time) cj["time"] = *c.time;
        cj["relation"] = relation_json(c.relation, temporal::kIntervalPoint);
        cs.push_back(std::move(cj));
      }
      node["point_constraints"] = cs;
    }
    nodes.push_back(std::move(node));
  }
  doc["tree"] = {{"root", instance.tree.root}, {"nodes", nodes}};
  doc["bids"] = ordered_json::array();
  for (const Bid& b : instance.bids) {
    ordered_json bid{{"robot", b.robot}, {"node", b.node}, {"cost", b.cost}, {"duration", b.duration},
                     {"earliest_start", b.earliest_start}};
    if (b.indirect()) bid["executor"] = b.executor;
    doc["bids"].push_back(std::move(bid));
  }
  ordered_json reserve = ordered_json::array();
  for (const Reserve& r : instance.auction.reserves) {
    reserve.push_back({{"node", r.node}, {"cost", r.cost}, {"duration", r.duration}, {"earliest_start", r.earliest_start}});
  }
  doc["auction"] = {{"auctioneer", instance.auction.auctioneer}, {"reserve", reserve}};
  out << doc.dump(2) << '\n';
}

void write_allocation(std::ostream& out, const Allocation& allocation) {
  ordered_json doc;
  doc["format"] = "coba-allocation 1";
  if (!allocation.method.empty()) doc["method"] = allocation.method;
  doc["awards"] = ordered_json::array();
  for (const Award& a : allocation.awards) {
    ordered_json award{{"node", a.node}};
    switch (a.winner) {
      case WinnerKind::Direct: award["robot"] = a.robot; break;
      case WinnerKind::Indirect: award["robot"] = a.robot; award["executor"] = a.executor; break;
      case WinnerKind::Reserve: award["reserve"] = true; break;
    }
    award["start"] = a.start;
    if (a.end) award["end"] = *a.end;
    if (a.cost) award["cost"] = *a.cost;
    doc["awards"].push_back(std::move(award));
  }
  if (!allocation.milestones.empty()) {
    ordered_json ms = ordered_json::object();
    for (const auto& [id, t] : allocation.milestones) ms[id] = t;
    doc["milestones"] = ms;
  }
  if (allocation.total_cost) doc["total_cost"] = *allocation.total_cost;
  out << doc.dump(2) << '\n';
}

}  // namespace coba::model
