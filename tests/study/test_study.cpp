// The gap study's engine: methods (built-in and external commands), how a
// run is judged, the study over many instances (the same whatever --jobs),
// the figures, and shrinking.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "coba/model/generate.hpp"
#include "coba/model/indexed.hpp"
#include "coba/model/json_io.hpp"
#include "coba/model/validate.hpp"
#include "coba/study/external.hpp"
#include "coba/study/report.hpp"
#include "coba/study/shrink.hpp"
#include "coba/study/study.hpp"

namespace {

using coba::study::MethodKind;
using coba::study::MethodRun;
using coba::study::MethodSpec;
using coba::study::Outcome;
using coba::study::RunEnd;

std::filesystem::path scratch() {
  auto dir = std::filesystem::path(COBA_BINARY_DIR) / "study-test";
  std::filesystem::create_directories(dir);
  return dir;
}

MethodSpec external(const std::string& command) { return {"mine", MethodKind::External, std::nullopt, command, {}}; }

MethodSpec builtin(const std::string& name) { return *coba::study::parse_builtin_method(name); }

/// A generated instance the exact solver allocates, and the file of its optimal allocation.
struct Allocatable {
  coba::model::Instance instance;
  MethodRun exact;
  std::string allocation_file;
};

Allocatable allocatable() {
  for (std::uint64_t seed = 1;; ++seed) {
    coba::model::GenerateOptions g;
    g.seed = seed;
    Allocatable a{coba::model::generate_instance(g), {}, {}};
    const coba::model::IndexedInstance ix = coba::model::index_instance(a.instance);
    a.exact = coba::study::run_method(ix, coba::study::exact_method(), {});
    if (!a.exact.allocated()) continue;
    a.allocation_file = (scratch() / "optimal.json").string();
    std::ofstream out(a.allocation_file);
    coba::model::write_allocation(out, a.exact.allocation);
    return a;
  }
}

MethodRun run_external(const coba::model::Instance& instance, const std::string& command, double wall = 10.0,
                       std::uint64_t memory = 0) {
  coba::study::RunOptions ro;
  ro.external = {wall, memory};
  ro.seed = 42;
  ro.instance_key = "the-key";
  const coba::model::IndexedInstance ix = coba::model::index_instance(instance);
  return coba::study::run_method(ix, external(command), ro);
}

/// The CSV without its last column (seconds).
std::string without_timing(const std::string& csv) {
  std::istringstream in(csv);
  std::string out;
  for (std::string line; std::getline(in, line);) out += line.substr(0, line.rfind(',')) + '\n';
  return out;
}

TEST(Methods, ParsesBuiltinAndExternalSpecs) {
  EXPECT_EQ(builtin("greedy").kind, MethodKind::Heuristic);
  EXPECT_EQ(builtin("exact").kind, MethodKind::Exact);
  EXPECT_FALSE(coba::study::parse_builtin_method("magic"));
  const coba::study::ExternalParse ok = coba::study::parse_external_method("my-alloc.2=cmd:python3 a.py {instance} {output}");
  ASSERT_TRUE(ok.ok()) << ok.error;
  EXPECT_EQ(ok.spec.name, "my-alloc.2");
  EXPECT_EQ(ok.spec.command, "python3 a.py {instance} {output}");
  EXPECT_EQ(ok.spec.kind, MethodKind::External);
  // '=' inside the command is the command's.
  EXPECT_EQ(coba::study::parse_external_method("m=cmd:env A=1 run").spec.command, "env A=1 run");
  for (const char* bad : {"mine", "a b=cmd:x", "=cmd:x", "greedy=cmd:x", "exact=cmd:x", "m=python3 x", "m=cmd:  "}) {
    EXPECT_FALSE(coba::study::parse_external_method(bad).ok()) << bad;
  }
  EXPECT_NE(coba::study::parse_external_method("greedy=cmd:x").error.find("built-in"), std::string::npos);
}

TEST(Methods, CommandsAreExpandedWithQuotedPaths) {
  EXPECT_EQ(coba::study::shell_quote("it's"), "'it'\\''s'");
  EXPECT_EQ(coba::study::expand_command("x {instance} {output} {instance}", "/a b", "/c"), "x '/a b' '/c' '/a b'");
  EXPECT_EQ(coba::study::expand_command("{instanc} {}", "/a", "/c"), "{instanc} {}");
  EXPECT_TRUE(coba::study::names_instance("a {instance}"));
  EXPECT_FALSE(coba::study::names_output("a {instance}"));
}

TEST(External, EveryWayARunCanEnd) {
  const Allocatable a = allocatable();
  const std::string valid = coba::study::shell_quote(a.allocation_file);
  std::string detail;

  // The allocation on standard output, the instance on standard input.
  MethodRun r = run_external(a.instance, "grep -q coba-instance && cat " + valid);
  ASSERT_EQ(r.end, RunEnd::Allocated) << r.explanation;
  EXPECT_EQ(coba::study::judge(a.instance, r, &a.exact, detail), Outcome::Valid) << detail;
  EXPECT_DOUBLE_EQ(r.cost, a.exact.cost) << "the cost is computed from the instance";

  // Through {instance} and {output}; the environment of the protocol.
  r = run_external(a.instance,
                   "grep -q coba-instance {instance} && [ \"$COBA_SEED\" = 42 ] && [ \"$COBA_INSTANCE\" = the-key ] && "
                   "[ -d \"$COBA_SCRATCH\" ] && [ \"$COBA_TIME_LIMIT\" = 10 ] && cp " + valid + " {output}");
  ASSERT_EQ(r.end, RunEnd::Allocated) << r.explanation;

  r = run_external(a.instance, "cat > /dev/null; echo '{\"awards\": [' ");
  EXPECT_EQ(r.end, RunEnd::Malformed);
  EXPECT_NE(r.explanation.find("<stdout>"), std::string::npos) << r.explanation;
  EXPECT_EQ(coba::study::judge(a.instance, r, &a.exact, detail), Outcome::Malformed);

  EXPECT_EQ(run_external(a.instance, "true").end, RunEnd::Malformed);
  r = run_external(a.instance, "true {output}");
  EXPECT_EQ(r.end, RunEnd::Malformed);
  EXPECT_NE(r.explanation.find("no {output} file"), std::string::npos) << r.explanation;

  r = run_external(a.instance, "echo thinking >&2; echo robot-conflict >&2; exit 1");
  EXPECT_EQ(r.end, RunEnd::NoAllocation);
  EXPECT_EQ(r.reason, "robot-conflict");
  EXPECT_EQ(run_external(a.instance, "exit 3").reason, "exit 3");

  r = run_external(a.instance, "kill -SEGV $$");
  EXPECT_EQ(r.end, RunEnd::Crashed);
  EXPECT_NE(r.explanation.find("SIGSEGV"), std::string::npos) << r.explanation;
  EXPECT_EQ(coba::study::judge(a.instance, r, &a.exact, detail), Outcome::Crashed);

  // dash does not exec a lone command: the shell reports the signal as 128 + n.
  r = run_external(a.instance, "sh -c 'kill -ABRT $$'; exit $?");
  EXPECT_EQ(r.end, RunEnd::Crashed) << r.explanation;
  EXPECT_NE(r.explanation.find("SIGABRT (exit status 134"), std::string::npos) << r.explanation;
  EXPECT_EQ(run_external(a.instance, "exit 130").end, RunEnd::NoAllocation) << "SIGINT is no crash";

  r = run_external(a.instance, "sleep 20", 0.2);
  EXPECT_EQ(r.end, RunEnd::TimedOut);
  EXPECT_LT(r.seconds, 10.0) << "killed at the limit, not at the end";

  if (std::filesystem::exists("/usr/bin/python3")) {
    r = run_external(a.instance, "/usr/bin/python3 -c 'x = bytearray(4_000_000_000)'", 20.0, 300ULL << 20U);
    EXPECT_EQ(r.end, RunEnd::OutOfMemory) << r.explanation << " " << r.reason;
  }
}

TEST(Judge, InvalidAndBelowTheReference) {
  const Allocatable a = allocatable();
  std::string detail;
  MethodRun empty;
  empty.end = RunEnd::Allocated;
  empty.cost = coba::model::kInfinity;
  EXPECT_EQ(coba::study::judge(a.instance, empty, &a.exact, detail), Outcome::Invalid);
  EXPECT_NE(detail.find("fails verification"), std::string::npos) << detail;

  const auto judged_against = [&](const MethodRun& reference) {
    MethodRun run = a.exact;
    detail.clear();
    return coba::study::judge(a.instance, run, &reference, detail);
  };
  MethodRun dearer = a.exact;
  dearer.cost += 10.0;
  EXPECT_EQ(judged_against(dearer), Outcome::Below);
  EXPECT_NE(detail.find("below the proven optimum"), std::string::npos) << detail;
  EXPECT_EQ(judged_against(a.exact), Outcome::Valid);

  MethodRun unallocatable = a.exact;
  unallocatable.end = RunEnd::NoAllocation;
  unallocatable.cost = coba::model::kInfinity;
  EXPECT_EQ(judged_against(unallocatable), Outcome::Below);
  EXPECT_NE(detail.find("unallocatable"), std::string::npos) << detail;

  MethodRun stopped = a.exact;
  stopped.proven = false;
  stopped.lower_bound = a.exact.cost + 1.0;
  EXPECT_EQ(judged_against(stopped), Outcome::Below);
  EXPECT_NE(detail.find("lower bound"), std::string::npos) << detail;
  stopped.lower_bound = a.exact.cost - 1.0;
  EXPECT_EQ(judged_against(stopped), Outcome::Valid);
}

coba::study::StudyOptions options_with(std::vector<MethodSpec> methods, int jobs) {
  coba::study::StudyOptions so;
  so.methods = std::move(methods);
  so.methods.push_back(coba::study::exact_method());
  so.jobs = jobs;
  so.external = {30.0, 0};
  return so;
}

coba::study::InstanceSource generated(std::uint64_t first_seed) {
  return [first_seed](std::size_t k) {
    coba::model::GenerateOptions g;
    g.seed = first_seed + k;
    g.robots = 4;
    g.max_nodes = 12;
    coba::study::InstanceLoad load;
    load.instance = coba::study::StudyInstance{std::to_string(g.seed), g.seed, coba::model::generate_instance(g)};
    return load;
  };
}

std::string csv_of(const coba::study::StudyResult& r) {
  std::ostringstream out;
  coba::study::write_csv(out, r.rows);
  return out.str();
}

TEST(Study, TheSameRowsWhateverTheJobs) {
  // An external allocator that is coba itself, through the protocol: its
  // outcomes and costs are the built-in greedy's.
  const std::string coba_exe = coba::study::shell_quote(COBA_EXE);
  const MethodSpec ext{"greedy-cmd", MethodKind::External, std::nullopt,
                       coba_exe + " allocate {instance} --method greedy -o {output} > /dev/null", {}};
  std::size_t progress_calls = 0, last_done = 0;
  coba::study::StudyOptions one = options_with({builtin("coba"), builtin("greedy"), ext}, 1);
  one.progress = [&](std::size_t done, std::size_t total) {
    ++progress_calls;
    last_done = done;
    EXPECT_EQ(total, 14u);
  };
  const coba::study::StudyResult serial = coba::study::run_study(14, generated(100), one);
  EXPECT_EQ(progress_calls, 14u);
  EXPECT_EQ(last_done, 14u);
  const coba::study::StudyResult parallel =
      coba::study::run_study(14, generated(100), options_with({builtin("coba"), builtin("greedy"), ext}, 3));
  ASSERT_EQ(serial.rows.size(), 14u * 4u);
  EXPECT_EQ(without_timing(csv_of(serial)), without_timing(csv_of(parallel)));
  EXPECT_EQ(serial.exact_optimal, parallel.exact_optimal);
  EXPECT_TRUE(serial.misbehaviours.empty());
  int compared = 0;
  for (std::size_t k = 0; k < serial.rows.size(); k += 4) {
    const coba::study::StudyRow& greedy = serial.rows[k + 1];
    const coba::study::StudyRow& via_command = serial.rows[k + 2];
    ASSERT_EQ(greedy.method, "greedy");
    ASSERT_EQ(via_command.method, "greedy-cmd");
    EXPECT_EQ(greedy.outcome == Outcome::Valid, via_command.outcome == Outcome::Valid) << greedy.instance;
    if (greedy.outcome == Outcome::Valid && via_command.outcome == Outcome::Valid) {
      EXPECT_NEAR(greedy.run.cost, via_command.run.cost, 1e-6);
      EXPECT_EQ(greedy.gap.has_value(), via_command.gap.has_value());
      ++compared;
    }
  }
  EXPECT_GT(compared, 0);
}

TEST(Study, UnreadableInstancesAreSkippedAndCounted) {
  const coba::study::InstanceSource base = generated(7);
  const coba::study::InstanceSource source = [&](std::size_t k) {
    if (k == 1) return coba::study::InstanceLoad{std::nullopt, "b.json:3: expected an object"};
    return base(k);
  };
  const coba::study::StudyResult r = coba::study::run_study(3, source, options_with({builtin("greedy")}, 2));
  EXPECT_EQ(r.instances, 2);
  ASSERT_EQ(r.unreadable.size(), 1u);
  EXPECT_EQ(r.unreadable[0], "b.json:3: expected an object");
  EXPECT_EQ(r.rows.size(), 4u);
}

TEST(Study, AStoppedExactSolveKeepsItsLowerBound) {
  // A time limit far below one node's work: the solver stops at once, with
  // its root bound proven (unless the root alone settles the instance); a
  // valid heuristic's gap is then bounded above.
  coba::study::StudyOptions so = options_with({builtin("coba")}, 1);
  so.time_limit = 1e-9;
  const coba::study::StudyResult r = coba::study::run_study(20, generated(300), so);
  EXPECT_GT(r.exact_limit, 0);
  int bounded = 0;
  for (const coba::study::StudyRow& row : r.rows) {
    if (!row.lower_bound) continue;
    EXPECT_FALSE(row.optimum) << row.instance;
    EXPECT_FALSE(row.gap);
    if (row.gap_at_most) {
      EXPECT_EQ(row.outcome, Outcome::Valid);
      EXPECT_GE(*row.gap_at_most, 0.0);
      EXPECT_NEAR(*row.gap_at_most, row.run.cost / *row.lower_bound - 1.0, 1e-9);
      ++bounded;
    }
  }
  EXPECT_GT(bounded, 0);
  std::ostringstream table;
  coba::study::write_table(table, coba::study::summarise(r.rows, so.methods));
  EXPECT_NE(table.str().find("gap_ub_median"), std::string::npos);
}

TEST(Study, AnExternalMisbehaviourIsFoundAndShrunk) {
  // An allocation with no awards is invalid on every instance; a crash is a crash everywhere.
  coba::study::StudyOptions so =
      options_with({external("cat > /dev/null; echo '{\"awards\": []}'"),
                    MethodSpec{"crasher", MethodKind::External, std::nullopt, "kill -SEGV $$", {}}},
                   2);
  const coba::study::StudyResult r = coba::study::run_study(2, generated(11), so);
  ASSERT_EQ(r.misbehaviours.size(), 4u);
  EXPECT_EQ(r.misbehaviours[0].outcome, Outcome::Invalid);
  EXPECT_EQ(r.misbehaviours[1].outcome, Outcome::Crashed);
  for (const coba::study::Misbehaviour& m : r.misbehaviours) {
    const coba::study::Shrunk small = coba::study::shrink_misbehaviour(m, so, {200, 60.0});
    EXPECT_TRUE(coba::model::validate(small.instance).empty());
    EXPECT_LT(small.instance.tree.nodes.size(), m.instance.instance.tree.nodes.size());
    EXPECT_LE(small.runs, 200);
    EXPECT_TRUE(coba::study::still_misbehaves(m, small.instance, so));
  }
  std::ostringstream table;
  coba::study::write_table(table, coba::study::summarise(r.rows, so.methods));
  EXPECT_NE(table.str().find("crasher"), std::string::npos) << table.str();
}

TEST(Report, QuantilesByNearestRank) {
  const std::vector<double> v{1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
  EXPECT_EQ(coba::study::quantile(v, 0.5), 5);
  EXPECT_EQ(coba::study::quantile(v, 0.9), 9);
  EXPECT_EQ(coba::study::quantile(v, 0.99), 10);
  EXPECT_EQ(coba::study::quantile(v, 0.0), 1);
  EXPECT_EQ(coba::study::quantile({}, 0.5), 0);
}

TEST(Report, CsvFieldsAreQuotedWhenTheyMustBe) {
  EXPECT_EQ(coba::study::csv_field("plain"), "plain");
  EXPECT_EQ(coba::study::csv_field("a,b"), "\"a,b\"");
  EXPECT_EQ(coba::study::csv_field("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(coba::study::csv_field("two\nlines"), "\"two\nlines\"");
}

TEST(Shrink, KeepsTheFailureAndAValidInstance) {
  coba::model::GenerateOptions g;
  g.seed = 11;
  g.max_nodes = 20;
  const coba::model::Instance big = coba::model::generate_instance(g);
  ASSERT_GT(big.bids.size(), 3u);
  const std::string leaf = big.bids.front().node;
  // "Fails" while some bid on that node remains: the minimum is one node
  // path down to it with a single bid on it.
  const auto fails = [&](const coba::model::Instance& x) {
    return std::any_of(x.bids.begin(), x.bids.end(), [&](const coba::model::Bid& b) { return b.node == leaf; });
  };
  const coba::study::Shrunk small = coba::study::shrink_instance(big, fails, {});
  EXPECT_FALSE(small.exhausted);
  EXPECT_TRUE(coba::model::validate(small.instance).empty());
  EXPECT_TRUE(fails(small.instance));
  EXPECT_EQ(small.instance.bids.size(), 1u);
  EXPECT_LT(small.instance.tree.nodes.size(), big.tree.nodes.size());
  EXPECT_TRUE(small.instance.auction.reserves.empty());
  for (const coba::model::TaskNode& n : small.instance.tree.nodes) {
    EXPECT_TRUE(n.interval_constraints.empty()) << n.id;
    EXPECT_TRUE(n.window.empty()) << n.id;
  }
  // A budget of three reruns is three reruns.
  const coba::study::Shrunk capped = coba::study::shrink_instance(big, fails, {3, 0.0});
  EXPECT_EQ(capped.runs, 3);
  EXPECT_TRUE(capped.exhausted);
  EXPECT_TRUE(fails(capped.instance));
}

}  // namespace
