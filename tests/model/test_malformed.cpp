// Malformed and meaningless instance and allocation files, each with the exact
// message expected (docs/instance-format.md, docs/allocation-format.md).
//
// Every file under tests/data/model/malformed/ (instances) and
// tests/data/model/malformed-allocations/ is a small, otherwise-valid document
// with one defect (base_valid.json is the instance they start from; the
// allocations start from data/examples/fig3/valid.json). Each row says which
// kind of error the defect is and what is reported:
//   kShape   — the reader rejects the document: InputError::describe(),
//              "FILE:LINE: message" (syntax) or "FILE: at /json/pointer: message";
//              no meaning problem is reported; `coba check` exits 2.
//   kMeaning — the document is well-formed and meaningless: every problem's
//              Problem::describe(), in order, and nothing else; `coba check` exits 1.
//   kValid   — the base document: no error, no problem; `coba check` exits 0.
// Parse errors and meaning problems are never conflated: a kShape row must have
// no problems, a kMeaning row must read without an error.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <vector>

#include "coba/model/json_io.hpp"
#include "coba/model/load.hpp"
#include "common/run_command.hpp"

namespace {

namespace fs = std::filesystem;
using coba::model::Problem;

enum Kind { kValid, kShape, kMeaning };

struct Row {
  const char* file;
  Kind kind;
  std::vector<std::string> messages;  ///< kShape: the one describe(); kMeaning: every problem, in order
};

void PrintTo(const Row& row, std::ostream* out) { *out << row.file; }

// Instances (tests/data/model/malformed/). Messages name the file as the bare
// file name: the test reads each file with that name as its source.
const std::vector<Row>& instance_rows() {
  static const std::vector<Row> rows = {
    {"base_valid.json", kValid, {}},
    // --- shape: JSON syntax (the line is reported) ---
    {"empty_file.json", kShape, {"empty_file.json:1: malformed JSON: parse error at line 1, column 1: syntax error while parsing value - unexpected end of input; expected '[', '{', or a literal"}},
    {"syntax_bad_utf8.json", kShape, {"syntax_bad_utf8.json:3: malformed JSON: parse error at line 3, column 16: syntax error while parsing value - invalid string: ill-formed UTF-8 byte; last read: '\"caf\xe9" "\"'"}},
    {"syntax_comment.json", kShape, {"syntax_comment.json:23: malformed JSON: parse error at line 23, column 3: syntax error while parsing object key - invalid literal; last read: '10}<U+000A>  ],<U+000A>  /'; expected string literal"}},
    {"syntax_missing_comma.json", kShape, {"syntax_missing_comma.json:6: malformed JSON: parse error at line 6, column 15: syntax error while parsing object - unexpected string literal; expected '}'"}},
    // A number too large for a double is a syntax error of the file like any
    // other. Fails until parse_json() also catches nlohmann's out_of_range 406
    // (today it escapes parse_instance(), and `coba check` exits 4).
    {"syntax_number_overflow.json", kShape, {"syntax_number_overflow.json:21: malformed JSON: number overflow parsing '1e999'"}},
    {"syntax_single_quotes.json", kShape, {"syntax_single_quotes.json:6: malformed JSON: parse error at line 6, column 19: syntax error while parsing value - invalid literal; last read: '\"subnetworks\": [''"}},
    {"syntax_trailing_comma.json", kShape, {"syntax_trailing_comma.json:22: malformed JSON: parse error at line 22, column 3: syntax error while parsing value - unexpected ']'; expected '[', '{', or a literal"}},
    {"syntax_trailing_text.json", kShape, {"syntax_trailing_text.json:30: malformed JSON: parse error at line 30, column 1: syntax error while parsing value - unexpected '}'; expected end of input"}},
    {"syntax_truncated.json", kShape, {"syntax_truncated.json:15: malformed JSON: parse error at line 15, column 1: syntax error while parsing value - unexpected end of input; expected '[', '{', or a literal"}},
    {"syntax_unquoted_key.json", kShape, {"syntax_unquoted_key.json:13: malformed JSON: parse error at line 13, column 5: syntax error while parsing object key - invalid literal; last read: '\"tree\": {<U+000A>    r'; expected string literal"}},
    // --- shape: the document (JSON pointer) ---
    {"top_level_array.json", kShape, {"top_level_array.json: at /: expected an instance object, found an array"}},
    {"format_unsupported.json", kShape, {"format_unsupported.json: at /format: unsupported format \"coba-instance 2\" (expected \"coba-instance 1\")"}},
    {"missing_types.json", kShape, {"missing_types.json: at /: missing member \"types\""}},
    {"missing_robots.json", kShape, {"missing_robots.json: at /: missing member \"robots\""}},
    {"missing_tree_root.json", kShape, {"missing_tree_root.json: at /tree: missing member \"root\""}},
    {"missing_auction.json", kShape, {"missing_auction.json: at /: missing member \"auction\""}},
    {"missing_auctioneer.json", kShape, {"missing_auctioneer.json: at /auction: missing member \"auctioneer\""}},
    // A repeated key: rejected at the second key's pointer (nlohmann keeps the last value silently).
    {"duplicate_key_node.json", kShape, {"duplicate_key_node.json: at /tree/nodes/2/duration: malformed JSON: the key \"duration\" appears twice in one object (JSON keys must be unique)"}},
    {"unknown_member_top.json", kShape, {"unknown_member_top.json: at /bid: unknown member \"bid\" (expected one of: format, name, types, subnetworks, robots, tree, bids, auction, cost_model, meta)"}},
    {"unknown_member_node.json", kShape, {"unknown_member_node.json: at /tree/nodes/1/durration: unknown member \"durration\" (expected one of: id, kind, window, location, capable, duration, children, milestones, constraints, point_constraints, meta)"}},
    {"unknown_member_robot.json", kShape, {"unknown_member_robot.json: at /robots/1/subnet: unknown member \"subnet\" (expected one of: id, type, position, speed, subnetwork, acquaintances, decompositions, meta)"}},
    {"window_unknown_member.json", kShape, {"window_unknown_member.json: at /tree/nodes/0/window/due: unknown member \"due\" (expected one of: release, deadline, meta)"}},
    {"types_not_array.json", kShape, {"types_not_array.json: at /types: expected an array of robot types, found an object"}},
    {"duration_string.json", kShape, {"duration_string.json: at /tree/nodes/1/duration: expected a number, found a string"}},
    {"children_not_array.json", kShape, {"children_not_array.json: at /tree/nodes/0/children: expected an array of node ids, found a string"}},
    {"child_id_number.json", kShape, {"child_id_number.json: at /tree/nodes/0/children/1: expected a string, found a number"}},
    {"position_one_coordinate.json", kShape, {"position_one_coordinate.json: at /robots/1/position: expected a position [x, y]"}},
    {"location_string_coordinate.json", kShape, {"location_string_coordinate.json: at /tree/nodes/2/location/0: expected a number, found a string"}},
    {"window_not_object.json", kShape, {"window_not_object.json: at /tree/nodes/0/window: expected a window {\"release\": .., \"deadline\": ..}, found an array"}},
    {"milestone_not_object.json", kShape, {"milestone_not_object.json: at /tree/nodes/0/milestones/0: expected a milestone {\"id\": .., \"at\": ..}, found a string"}},
    {"relation_unknown_name.json", kShape, {"relation_unknown_name.json: at /tree/nodes/0/constraints/0/relation/1: unknown relation \"before\" (expected one of: = < > d di o oi m mi s si f fi)"}},
    {"relation_not_array.json", kShape, {"relation_not_array.json: at /tree/nodes/0/constraints/0/relation: expected an array of relation names, found a string"}},
    {"point_relation_interval_name.json", kShape, {"point_relation_interval_name.json: at /tree/nodes/0/point_constraints/0/relation/1: unknown relation \"m\" (expected one of: > si di fi <)"}},
    {"point_constraint_milestone_and_time.json", kShape, {"point_constraint_milestone_and_time.json: at /tree/nodes/0/point_constraints/0: expected exactly one of \"milestone\" (a milestone id) and \"time\" (an absolute time)"}},
    {"point_constraint_no_point.json", kShape, {"point_constraint_no_point.json: at /tree/nodes/0/point_constraints/0: expected exactly one of \"milestone\" (a milestone id) and \"time\" (an absolute time)"}},
    {"node_kind_unknown.json", kShape, {"node_kind_unknown.json: at /tree/nodes/0/kind: unknown node kind \"XOR\" (expected AND, OR or LEAF)"}},
    {"node_kind_number.json", kShape, {"node_kind_number.json: at /tree/nodes/2/kind: expected a string, found a number"}},
    {"and_without_children.json", kShape, {"and_without_children.json: at /tree/nodes/0: missing member \"children\" (an AND node has children)"}},
    {"leaf_missing_duration.json", kShape, {"leaf_missing_duration.json: at /tree/nodes/2: missing member \"duration\""}},
    {"leaf_capable_not_array.json", kShape, {"leaf_capable_not_array.json: at /tree/nodes/1/capable: expected an array of type ids, found a string"}},
    {"acquaintance_degree_string.json", kShape, {"acquaintance_degree_string.json: at /robots/1/acquaintances/r2: expected a number, found a string"}},
    {"acquaintances_array.json", kShape, {"acquaintances_array.json: at /robots/1/acquaintances: expected an object mapping robot ids to acquaintance degrees, found an array"}},
    {"bid_empty_executor.json", kShape, {"bid_empty_executor.json: at /bids/0/executor: expected a robot id (omit \"executor\" for a direct bid)"}},
    {"bid_missing_cost.json", kShape, {"bid_missing_cost.json: at /bids/0: missing member \"cost\""}},
    {"bid_not_object.json", kShape, {"bid_not_object.json: at /bids/1: expected a bid object, found an array"}},
    {"decompositions_not_array.json", kShape, {"decompositions_not_array.json: at /robots/1/decompositions: expected an array of decompositions, found an object"}},
    {"decomposition_leaf_missing_location.json", kShape, {"decomposition_leaf_missing_location.json: at /robots/1/decompositions/0/leaves/0: missing member \"location\""}},
    {"cost_model_flag_number.json", kShape, {"cost_model_flag_number.json: at /cost_model/inner_bids: expected true or false, found a number"}},
    // --- meaning: the tree ---
    {"dangling_child.json", kMeaning, {"/tree/nodes/7/children/2: unknown node id \"t9\""}},
    {"tree_cycle.json", kMeaning, {"/tree/nodes/3: the tree has a cycle: X -> Y -> X"}},
    {"own_child.json", kMeaning, {"/tree/nodes/2/children/1: node \"B\" is its own child (a cycle)"}},
    {"two_parents.json", kMeaning, {"/tree/nodes/3/children/0: node \"B\" is already a child of \"T\" (a tree node has one parent)"}},
    {"unreachable_node.json", kMeaning, {"/tree/nodes/3: node \"Z\" is not reachable from the root \"T\""}},
    {"root_is_child.json", kMeaning, {"/tree/root: the root \"A\" is a child of \"T\""}},
    {"root_unknown.json", kMeaning, {"/tree/root: unknown node id \"Top\""}},
    {"child_listed_twice.json", kMeaning, {"/tree/nodes/0/children/2: \"A\" is listed twice as a child of \"T\""}},
    {"leaf_with_children.json", kMeaning, {"/tree/nodes/1/children: leaf \"A\" has children (only AND and OR nodes do)"}},
    {"or_without_children.json", kMeaning, {"/tree/nodes/3/children: OR node \"X\" needs at least one child"}},
    {"duplicate_node_id.json", kMeaning,
     {"/tree/nodes/2/id: duplicate node id \"A\"",
      "/tree/nodes/2: node \"A\" is not reachable from the root \"T\""}},
    {"leaf_duration_zero.json", kMeaning, {"/tree/nodes/1/duration: a leaf's duration must be > 0, found 0"}},
    {"window_release_after_deadline.json", kMeaning, {"/tree/nodes/0/window: release 50 is after deadline 10"}},
    {"unknown_capable_type.json", kMeaning, {"/tree/nodes/1/capable/1: unknown robot type \"AERIAL\""}},
    // --- meaning: constraints and milestones ---
    {"constraint_not_siblings.json", kMeaning, {"/tree/nodes/0/constraints/0/second: \"C\" is not a child of \"T\": constraints relate siblings under one AND node"}},
    {"constraint_unknown_node.json", kMeaning, {"/tree/nodes/0/constraints/0/first: unknown node id \"Z\""}},
    {"constraint_same_child.json", kMeaning, {"/tree/nodes/0/constraints/0: a constraint relates two distinct siblings, found \"A\" twice"}},
    {"constraint_under_or.json", kMeaning, {"/tree/nodes/0/constraints: constraints are only allowed under AND nodes: the children of an OR node are alternatives, never executed together"}},
    {"relation_empty.json", kMeaning, {"/tree/nodes/0/constraints/0/relation: the empty relation can never hold"}},
    {"point_relation_empty.json", kMeaning, {"/tree/nodes/0/point_constraints/0/relation: the empty relation can never hold"}},
    {"point_unknown_milestone.json", kMeaning, {"/tree/nodes/0/point_constraints/0/milestone: unknown milestone \"hand-over\""}},
    {"point_milestone_of_other_node.json", kMeaning, {"/tree/nodes/0/point_constraints/0/milestone: milestone \"handover\" belongs to node \"B\", not to \"T\""}},
    {"milestone_id_is_node_id.json", kMeaning, {"/tree/nodes/0/milestones/0/id: milestone id \"B\" is also a node id"}},
    {"milestones_on_leaf.json", kMeaning, {"/tree/nodes/1/milestones: milestones belong to AND nodes: a leaf has no children to constrain"}},
    // --- meaning: ids are one token of the line formats (certificates) ---
    {"node_id_space.json", kMeaning, {"/tree/nodes/1/id: a node id must not contain whitespace or control characters, found byte 0x20 at 4 in \"left A\""}},
    {"node_id_newline.json", kMeaning, {"/tree/nodes/2/id: a node id must not contain whitespace or control characters, found byte 0x0a at 1 in \"B\\x0ax\""}},
    {"robot_id_tab.json", kMeaning, {"/robots/1/id: a robot id must not contain whitespace or control characters, found byte 0x09 at 1 in \"r\\x091\""}},
    {"type_id_space.json", kMeaning, {"/types/0/id: a robot type id must not contain whitespace or control characters, found byte 0x20 at 6 in \"GROUND TYPE\""}},
    {"subnetwork_id_del.json", kMeaning, {"/subnetworks/1: a sub-network id must not contain whitespace or control characters, found byte 0x7f at 1 in \"N\\x7f2\""}},
    {"name_newline.json", kMeaning, {"/name: the instance name must not contain control characters, found byte 0x0a at 3"}},
    // --- meaning: robots, types, the acquaintance matrix ---
    {"duplicate_robot_id.json", kMeaning, {"/robots/2/id: duplicate robot id \"r1\""}},
    {"duplicate_type_id.json", kMeaning, {"/types/1/id: duplicate robot type id \"GROUND\""}},
    {"robot_named_reserve.json", kMeaning, {"/robots/2/id: \"reserve\" is not a robot id (allocations use it for the auctioneer's reserve)"}},
    {"unknown_robot_type.json", kMeaning, {"/robots/1/type: unknown robot type \"AERIAL\""}},
    {"unknown_subnetwork.json", kMeaning, {"/robots/2/subnetwork: unknown sub-network \"N3\""}},
    {"no_robots.json", kMeaning,
     {"/robots: an instance needs at least one robot (the auctioneer)",
      "/auction/auctioneer: unknown robot id \"a0\""}},
    // The robots take their type's speed, so each is reported too.
    {"type_speed_zero.json", kMeaning,
     {"/types/0/speed: speed must be > 0, found 0",
      "/robots/0/speed: speed must be > 0, found 0",
      "/robots/1/speed: speed must be > 0, found 0",
      "/robots/2/speed: speed must be > 0, found 0"}},
    {"acquaintance_above_one.json", kMeaning, {"/robots/1/acquaintances/r2: an acquaintance degree is in [0, 1], found 1.5 (r1 of r2)"}},
    {"acquaintance_negative.json", kMeaning, {"/robots/1/acquaintances/r2: an acquaintance degree is in [0, 1], found -0.25 (r1 of r2)"}},
    {"acquaintance_self_not_one.json", kMeaning, {"/robots/1/acquaintances/r1: a robot's acquaintance with itself is 1 (a_ii = 1), found 0.5"}},
    {"acquaintance_unknown_robot.json", kMeaning, {"/robots/1/acquaintances/r9: unknown robot id \"r9\""}},
    // --- meaning: a robot's own decompositions (eq. 1's c^dec) ---
    {"decomposition_unknown_node.json", kMeaning, {"/robots/1/decompositions/0/node: unknown node id \"X\""}},
    {"decomposition_of_leaf.json", kMeaning, {"/robots/1/decompositions/0/node: \"A\" is a leaf: a robot decomposes only AND and OR nodes (a leaf is a basic action, bid on directly)"}},
    {"decomposition_no_leaves.json", kMeaning, {"/robots/1/decompositions/0/leaves: a decomposition needs at least one leaf"}},
    {"decomposition_duration_negative.json", kMeaning, {"/robots/1/decompositions/0/leaves/1/duration: a decomposition leaf's duration must be > 0, found -3"}},
    // --- meaning: bids ---
    {"bid_unknown_node.json", kMeaning, {"/bids/0/node: unknown node id \"C\""}},
    {"bid_unknown_robot.json", kMeaning, {"/bids/0/robot: unknown robot id \"r7\""}},
    {"bid_outside_subnetwork.json", kMeaning, {"/bids/0/robot: robot \"r2\" is in sub-network \"N2\", not in the auction's \"N1\": it cannot hear the announcement (bid indirectly through a robot that can)"}},
    {"bid_by_auctioneer.json", kMeaning, {"/bids/0/robot: the auctioneer \"a0\" does not bid directly: its own work is its reserve (it may bid indirectly, through an acquaintance)"}},
    {"bid_indirect_by_auctioneer_with_reserve.json", kMeaning, {"/bids/0: the auctioneer \"a0\" keeps a reserve on \"B\", so it may not also bid indirectly on it (eq. 2 is made only when the direct cost is infinite)"}},
    {"bid_indirect_and_direct.json", kMeaning, {"/bids/1: robot \"r1\" bids directly on \"A\", so it may not also bid indirectly (eq. 2 is made only when the direct cost is infinite)"}},
    {"bid_executor_unknown.json", kMeaning, {"/bids/0/executor: unknown robot id \"r8\""}},
    {"bid_executor_self.json", kMeaning, {"/bids/0/executor: a robot does not bid indirectly on its own behalf"}},
    {"bid_duplicate.json", kMeaning, {"/bids/1: duplicate bid: /bids/0 is already robot \"r1\" on \"A\""}},
    {"bid_duration_negative.json", kMeaning, {"/bids/0/duration: a bid's duration must be > 0, found -5"}},
    {"bid_cost_negative.json", kMeaning, {"/bids/0/cost: a bid's cost must be >= 0, found -1"}},
    // Each cost finite, the sum not: reported where the running sum overflows.
    {"cost_sum_overflow_bids.json", kMeaning, {"/bids/1/cost: the bid and reserve costs summed up to here exceed the largest number (1.79769e+308): every total cost must be finite"}},
    {"cost_sum_overflow_reserve.json", kMeaning, {"/auction/reserve/0/cost: the bid and reserve costs summed up to here exceed the largest number (1.79769e+308): every total cost must be finite"}},
    // --- meaning: the auction ---
    {"auctioneer_unknown.json", kMeaning, {"/auction/auctioneer: unknown robot id \"boss\""}},
    {"reserve_inner_node.json", kMeaning, {"/auction/reserve/0/node: \"T\" is not a leaf: the auctioneer keeps only leaves at reserve"}},
    {"reserve_twice.json", kMeaning, {"/auction/reserve/1/node: a second reserve for \"B\" (first at /auction/reserve/0)"}},
    // A reserve without "duration" takes its leaf's. Whether "node" names a
    // leaf is a question of meaning, so an inner or unknown node is reported
    // as such, and a leaf whose own duration is wrong gives its reserve the
    // same wrong duration. These three fail until the reader stops deciding
    // it (today: a shape error, "\"duration\" is required unless \"node\"
    // names a leaf", also for a leaf with a negative duration).
    {"reserve_inner_node_without_duration.json", kMeaning, {"/auction/reserve/0/node: \"T\" is not a leaf: the auctioneer keeps only leaves at reserve"}},
    {"reserve_unknown_node_without_duration.json", kMeaning, {"/auction/reserve/0/node: unknown node id \"X\""}},
    {"reserve_default_from_bad_leaf.json", kMeaning,
     {"/tree/nodes/2/duration: a leaf's duration must be > 0, found -5",
      "/auction/reserve/0/duration: a reserve duration must be > 0, found -5"}},
    // --- meaning: every problem of a file is reported, not only the first ---
    {"several_problems.json", kMeaning,
     {"/robots/1/type: unknown robot type \"AERIAL\"",
      "/tree/nodes/0/window: release 100 is after deadline 90",
      "/bids/0/node: unknown node id \"C\""}},
  };
  return rows;
}

// Allocations (tests/data/model/malformed-allocations/), read by
// parse_allocation(). kMeaning rows are well-formed allocations that `coba
// verify` rejects against data/examples/fig3/instance.json: every violation's
// describe() ("rule: message (hint: hint)", docs/allocation-format.md), in order.
const std::vector<Row>& allocation_rows() {
  static const std::vector<Row> rows = {
    // --- shape ---
    {"empty_file.json", kShape, {"empty_file.json:2: malformed JSON: parse error at line 2, column 1: syntax error while parsing value - unexpected end of input; expected '[', '{', or a literal"}},
    {"syntax_missing_brace.json", kShape, {"syntax_missing_brace.json:6: malformed JSON: parse error at line 6, column 5: syntax error while parsing object key - unexpected '{'; expected string literal"}},
    // Fails until parse_json() catches nlohmann's out_of_range 406 (see the instance row).
    {"syntax_number_overflow.json", kShape, {"syntax_number_overflow.json:9: malformed JSON: number overflow parsing '2.4e400'"}},
    {"top_level_array.json", kShape, {"top_level_array.json: at /: expected an allocation object, found an array"}},
    {"format_unsupported.json", kShape, {"format_unsupported.json: at /format: unsupported format \"coba-instance 1\" (expected \"coba-allocation 1\")"}},
    {"missing_awards.json", kShape, {"missing_awards.json: at /: missing member \"awards\""}},
    {"duplicate_key_award.json", kShape, {"duplicate_key_award.json: at /awards/1/start: malformed JSON: the key \"start\" appears twice in one object (JSON keys must be unique)"}},
    {"unknown_member_top.json", kShape, {"unknown_member_top.json: at /total: unknown member \"total\" (expected one of: format, method, awards, milestones, total_cost, meta)"}},
    {"awards_object.json", kShape, {"awards_object.json: at /awards: expected an array of awards, found an object"}},
    {"award_not_object.json", kShape, {"award_not_object.json: at /awards/1: expected an award {\"node\": .., \"robot\": .., \"start\": ..}, found a string"}},
    {"award_missing_node.json", kShape, {"award_missing_node.json: at /awards/1: missing member \"node\""}},
    {"award_missing_robot.json", kShape, {"award_missing_robot.json: at /awards/0: missing member \"robot\" (the winner; or \"reserve\": true for the auctioneer's reserve)"}},
    {"award_missing_start.json", kShape, {"award_missing_start.json: at /awards/2: missing member \"start\""}},
    {"award_reserve_and_robot.json", kShape, {"award_reserve_and_robot.json: at /awards/1: a reserve award (\"reserve\": true) names no \"robot\" or \"executor\""}},
    {"award_reserve_not_bool.json", kShape, {"award_reserve_not_bool.json: at /awards/1/reserve: expected true or false, found a string"}},
    {"award_unknown_member.json", kShape, {"award_unknown_member.json: at /awards/2/begin: unknown member \"begin\" (expected one of: node, robot, executor, reserve, start, cost, end, meta)"}},
    {"start_string.json", kShape, {"start_string.json: at /awards/0/start: expected a number, found a string"}},
    {"executor_number.json", kShape, {"executor_number.json: at /awards/2/executor: expected a string, found a number"}},
    {"milestones_array.json", kShape, {"milestones_array.json: at /milestones: expected an object mapping milestone ids to times, found an array"}},
    {"milestone_time_string.json", kShape, {"milestone_time_string.json: at /milestones/report: expected a number, found a string"}},
    {"total_cost_null.json", kShape, {"total_cost_null.json: at /total_cost: expected a number, found null"}},
    // --- meaning (coba verify's) ---
    {"award_unknown_node.json", kMeaning,
     {"unknown-node: award #2 names node \"t99\", which the instance does not have (hint: award nodes of the instance's tree)",
      "cut-uncovered: OR node T3 has no award under any of its children (t31, t32) (hint: award one child of T3 or nodes under one child)"}},
    {"award_unknown_robot.json", kMeaning,
     {"unknown-robot: award #2 on t31 names winner \"r99\", which the instance does not have (hint: name robots of the instance)"}},
    {"award_twice.json", kMeaning,
     {"duplicate-award: T2 has 2 awards: T2 (won by r2), T2 (won by r2) (hint: award each node at most once; the first award is the one checked further)",
      "robot-used-twice: r2 is used by 2 awards: direct winner of T2, direct winner of T2 (hint: a robot is the winner, relay or executor of at most one award per round: give all but one of these to other bidders)",
      "cost: total_cost 240 differs from the winners' costs, which sum to 290 (hint: report total_cost 290)"}},
    {"no_awards.json", kMeaning,
     {"cut-uncovered: leaf t11 is not awarded, and no ancestor of it is (hint: award t11 or one of its ancestors)",
      "cut-uncovered: leaf t12 is not awarded, and no ancestor of it is (hint: award t12 or one of its ancestors)",
      "cut-uncovered: leaf T2 is not awarded, and no ancestor of it is (hint: award T2 or one of its ancestors)",
      "cut-uncovered: OR node T3 has no award under any of its children (t31, t32) (hint: award one child of T3 or nodes under one child)"}},
    {"milestone_unknown.json", kMeaning,
     {"unknown-milestone: the allocation gives a time (140) for \"reprot\", which is no milestone of the instance (hint: give times only for milestones of AND nodes)"}},
  };
  return rows;
}

fs::path data_dir(const char* folder) { return fs::path(COBA_SOURCE_DIR) / "tests" / "data" / "model" / folder; }

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string test_name(const ::testing::TestParamInfo<Row>& info) {
  std::string name = info.param.file;
  name = name.substr(0, name.size() - 5);  // ".json"
  for (char& c : name) {
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  }
  return name;
}

std::vector<std::string> described(const std::vector<Problem>& problems) {
  std::vector<std::string> out;
  for (const Problem& p : problems) out.push_back(p.describe());
  return out;
}

using coba::testing::CommandRun;

/// Runs `coba ARGS` in `dir` (so that files named relative to it keep the
/// names the messages use).
CommandRun run_coba(const fs::path& dir, const std::string& args) {
  return coba::testing::run_command("cd '" + dir.string() + "' && '" + COBA_EXE + "' " + args);
}

bool contains(const std::string& haystack, const std::string& needle) { return haystack.find(needle) != std::string::npos; }

// ---------------------------------------------------------------- the tables

void expect_table_covers_folder(const std::vector<Row>& rows, const char* folder, std::size_t at_least) {
  std::set<std::string> listed;
  for (const Row& r : rows) {
    EXPECT_TRUE(listed.insert(r.file).second) << "listed twice: " << r.file;
    EXPECT_TRUE(fs::exists(data_dir(folder) / r.file)) << "no such file: " << (data_dir(folder) / r.file);
    if (r.kind != kValid) {
      EXPECT_FALSE(r.messages.empty()) << r.file;
    }
    if (r.kind == kShape) {
      EXPECT_EQ(r.messages.size(), 1U) << r.file;
    }
  }
  std::size_t files = 0;
  for (const auto& entry : fs::directory_iterator(data_dir(folder))) {
    ++files;
    EXPECT_EQ(listed.count(entry.path().filename().string()), 1U) << "a file no row tests: " << entry.path();
  }
  EXPECT_GE(files, at_least);
  std::size_t shape = 0, meaning = 0;
  for (const Row& r : rows) (r.kind == kShape ? shape : meaning) += r.kind == kValid ? 0 : 1;
  EXPECT_GE(shape, 8U);
  EXPECT_GE(meaning, 5U);
}

TEST(MalformedTables, EveryFileHasOneRowAndEveryRowAFile) {
  expect_table_covers_folder(instance_rows(), "malformed", 30);
  expect_table_covers_folder(allocation_rows(), "malformed-allocations", 10);
}

// ---------------------------------------------------------------- instances

class MalformedInstance : public ::testing::TestWithParam<Row> {};

TEST_P(MalformedInstance, ReportsExactlyItsMessage) {
  const Row& row = GetParam();
  const fs::path path = data_dir("malformed") / row.file;
  const std::string text = slurp(path);

  // The reader alone: a shape error, or a well-formed document.
  const coba::model::InstanceRead read = coba::model::parse_instance(text, row.file);
  if (row.kind == kShape) {
    ASSERT_FALSE(read.ok()) << row.file << " was read";
    EXPECT_EQ(read.error.describe(), row.messages.front());
    EXPECT_TRUE(read.problems.empty()) << "a shape error with meaning problems: " << read.problems.front().describe();
  } else {
    ASSERT_TRUE(read.ok()) << read.error.describe();
  }

  // What every command does: parse, validate.
  const coba::model::LoadResult loaded = coba::model::load_instance_text(text, row.file);
  switch (row.kind) {
    case kValid:
      EXPECT_TRUE(loaded.ok()) << (loaded.problems.empty() ? loaded.error.describe() : loaded.problems.front().describe());
      break;
    case kShape:
      EXPECT_EQ(loaded.error.describe(), row.messages.front());
      EXPECT_TRUE(loaded.problems.empty());
      break;
    case kMeaning:
      EXPECT_TRUE(loaded.error.message.empty()) << "a meaning problem reported as a shape error: " << loaded.error.describe();
      EXPECT_EQ(described(loaded.problems), row.messages);
      break;
  }

  // From the file: the same error, the source being the path.
  const coba::model::LoadResult from_file = coba::model::load_instance(path.string());
  if (row.kind == kShape) {
    EXPECT_EQ(from_file.error.describe(), path.string() + row.messages.front().substr(std::string(row.file).size()));
  } else {
    EXPECT_TRUE(from_file.error.message.empty()) << from_file.error.describe();
    EXPECT_EQ(described(from_file.problems), described(loaded.problems));
  }
}

TEST_P(MalformedInstance, CobaCheckExitCodeAndMessage) {
  const Row& row = GetParam();
  const CommandRun r = run_coba(data_dir("malformed"), std::string("check ") + row.file);
  switch (row.kind) {
    case kValid:
      EXPECT_EQ(r.code, 0) << r.output;
      EXPECT_TRUE(contains(r.output, std::string(row.file) + ": valid instance")) << r.output;
      break;
    case kShape:
      EXPECT_EQ(r.code, 2) << r.output;
      EXPECT_TRUE(contains(r.output, "coba: " + row.messages.front() + "\n")) << r.output;
      EXPECT_FALSE(contains(r.output, "not a meaningful instance")) << r.output;
      break;
    case kMeaning: {
      EXPECT_EQ(r.code, 1) << r.output;
      const std::size_t n = row.messages.size();
      const std::string head = std::string(row.file) + ": not a meaningful instance (" + std::to_string(n) + " problem" +
                               (n == 1 ? "" : "s") + "):\n";
      EXPECT_TRUE(contains(r.output, head)) << r.output;
      for (const std::string& m : row.messages) EXPECT_TRUE(contains(r.output, "  " + m + "\n")) << m << "\n" << r.output;
      EXPECT_FALSE(contains(r.output, "coba: ")) << "a meaning problem reported as an input error:\n" << r.output;
      break;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Table, MalformedInstance, ::testing::ValuesIn(instance_rows()), test_name);

// ---------------------------------------------------------------- allocations

class MalformedAllocation : public ::testing::TestWithParam<Row> {};

TEST_P(MalformedAllocation, ReaderReportsExactlyItsMessage) {
  const Row& row = GetParam();
  const fs::path path = data_dir("malformed-allocations") / row.file;
  const std::string text = slurp(path);
  const coba::model::AllocationRead read = coba::model::parse_allocation(text, row.file);
  if (row.kind == kShape) {
    ASSERT_FALSE(read.ok()) << row.file << " was read";
    EXPECT_EQ(read.error.describe(), row.messages.front());
    EXPECT_TRUE(read.allocation.awards.empty());
    const coba::model::AllocationRead from_file = coba::model::read_allocation_file(path.string());
    EXPECT_EQ(from_file.error.describe(), path.string() + row.messages.front().substr(std::string(row.file).size()));
    return;
  }
  // Well-formed: it reads, and what is written reads back the same.
  ASSERT_TRUE(read.ok()) << read.error.describe();
  std::ostringstream written;
  coba::model::write_allocation(written, read.allocation);
  const coba::model::AllocationRead again = coba::model::parse_allocation(written.str(), "written");
  ASSERT_TRUE(again.ok()) << again.error.describe();
  ASSERT_EQ(again.allocation.awards.size(), read.allocation.awards.size());
  for (std::size_t k = 0; k < read.allocation.awards.size(); ++k) {
    EXPECT_EQ(again.allocation.awards[k].node, read.allocation.awards[k].node);
    EXPECT_EQ(again.allocation.awards[k].robot, read.allocation.awards[k].robot);
    EXPECT_EQ(again.allocation.awards[k].start, read.allocation.awards[k].start);
  }
  EXPECT_EQ(again.allocation.milestones, read.allocation.milestones);
}

bool coba_has_verify() {
  static const bool has = run_coba(fs::path(COBA_SOURCE_DIR), "verify --help").code == 0;
  return has;
}

TEST_P(MalformedAllocation, CobaVerifyExitCodeAndMessage) {
  if (!coba_has_verify()) GTEST_SKIP() << "coba has no verify command yet: the reader alone is tested";
  const Row& row = GetParam();
  const std::string instance = (fs::path(COBA_SOURCE_DIR) / "data" / "examples" / "fig3" / "instance.json").string();
  const CommandRun r = run_coba(data_dir("malformed-allocations"), "verify '" + instance + "' " + row.file);
  if (row.kind == kShape) {
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_TRUE(contains(r.output, "coba: " + row.messages.front() + "\n")) << r.output;
    EXPECT_FALSE(contains(r.output, "INVALID")) << r.output;
    return;
  }
  EXPECT_EQ(r.code, 1) << r.output;
  std::size_t from = 0;
  for (const std::string& m : row.messages) {
    const std::size_t at = r.output.find(m + "\n", from);
    EXPECT_NE(at, std::string::npos) << "missing or out of order: " << m << "\n" << r.output;
    if (at != std::string::npos) from = at + m.size();
  }
  const std::size_t n = row.messages.size();
  EXPECT_TRUE(contains(r.output, std::string(row.file) + ": INVALID: " + std::to_string(n) + " violation" + (n == 1 ? "" : "s")))
      << r.output;
  EXPECT_FALSE(contains(r.output, "coba: ")) << "a violation reported as an input error:\n" << r.output;
}

INSTANTIATE_TEST_SUITE_P(Table, MalformedAllocation, ::testing::ValuesIn(allocation_rows()), test_name);

}  // namespace
