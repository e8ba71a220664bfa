// A gap study split into shards (study/shard.hpp): for any N and any split,
// the shards, through their JSON text and merged in any order, give the
// single run's rows, summary, CSV, table and plot; every malformed shard and
// every bad set of shards is refused with a message naming it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>

#include "coba/model/generate.hpp"
#include "coba/study/report.hpp"
#include "coba/study/shard.hpp"
#include "coba/study/study.hpp"

namespace {

using namespace coba::study;
using nlohmann::json;

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

StudySpec generated_spec(std::size_t count) {
  StudySpec spec;
  for (const char* name : {"coba", "greedy"}) spec.methods.push_back(*parse_builtin_method(name));
  spec.methods.push_back(exact_method());
  coba::model::GenerateOptions g;
  g.seed = 11;
  g.absent_share = 0.3;  // some runs find no allocation: a +inf cost to carry
  spec.generate = g;
  spec.seed = g.seed;
  spec.count = count;
  return spec;
}

StudyOptions options_of(const StudySpec& spec) {
  StudyOptions o;
  o.methods = spec.methods;
  o.time_limit = spec.time_limit;
  o.external = spec.external;
  o.jobs = 2;
  return o;
}

InstanceSource source_of(const StudySpec& spec) {
  return [spec](std::size_t k) {
    coba::model::GenerateOptions g = *spec.generate;
    g.seed = spec.seed + k;
    InstanceLoad load;
    load.instance = StudyInstance{std::to_string(g.seed), g.seed, coba::model::generate_instance(g)};
    return load;
  };
}

bool same_double(double a, double b) { return (std::isnan(a) && std::isnan(b)) || a == b; }
bool same_optional(const std::optional<double>& a, const std::optional<double>& b) {
  return a.has_value() == b.has_value() && (!a || same_double(*a, *b));
}

/// Every field a shard keeps (all but the allocation and the stats); seconds when asked.
void expect_same_rows(const std::vector<StudyRow>& a, const std::vector<StudyRow>& b, bool seconds) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    const StudyRow &x = a[k], &y = b[k];
    SCOPED_TRACE("row " + std::to_string(k));
    EXPECT_EQ(x.instance, y.instance);
    EXPECT_EQ(x.seed, y.seed);
    EXPECT_EQ(x.method, y.method);
    EXPECT_EQ(x.outcome, y.outcome);
    EXPECT_TRUE(same_optional(x.optimum, y.optimum));
    EXPECT_TRUE(same_optional(x.lower_bound, y.lower_bound));
    EXPECT_TRUE(same_optional(x.gap, y.gap));
    EXPECT_TRUE(same_optional(x.gap_at_most, y.gap_at_most));
    EXPECT_EQ(x.tie, y.tie);
    EXPECT_EQ(x.rescued, y.rescued);
    EXPECT_EQ(x.detail, y.detail);
    EXPECT_EQ(x.run.end, y.run.end);
    EXPECT_EQ(x.run.proven, y.run.proven);
    EXPECT_TRUE(same_double(x.run.cost, y.run.cost)) << x.run.cost << " vs " << y.run.cost;
    EXPECT_TRUE(same_double(x.run.lower_bound, y.run.lower_bound));
    EXPECT_EQ(x.run.reason, y.run.reason);
    EXPECT_EQ(x.run.explanation, y.run.explanation);
    EXPECT_EQ(x.run.uses_indirect, y.run.uses_indirect);
    if (seconds) {
      EXPECT_EQ(x.run.seconds, y.run.seconds);
    }
  }
}

std::string csv_of(const std::vector<StudyRow>& rows) {
  std::ostringstream out;
  write_csv(out, rows);
  return out.str();
}

/// The table and the plot, the seconds zeroed (the only thing that differs between runs).
std::string figures_of(std::vector<StudyRow> rows, const std::vector<MethodSpec>& methods) {
  for (StudyRow& r : rows) r.run.seconds = 0.0;
  const std::vector<MethodSummary> summaries = summarise(rows, methods);
  std::ostringstream out;
  write_table(out, summaries);
  write_gap_svg(out, summaries, "title");
  return out.str();
}

/// Shard k of n, through its JSON text.
StudyShard round_trip(const StudyShard& shard, const std::string& source) {
  const ShardRead read = parse_shard(shard_to_json(shard).dump(), source);
  EXPECT_TRUE(read.shard.has_value()) << read.error;
  return read.shard ? *read.shard : StudyShard{};
}

TEST(ShardRange, ContiguousBalancedCovering) {
  for (const std::size_t count : {0UL, 1UL, 7UL, 60UL, 61UL, 100000UL}) {
    for (const int of : {1, 2, 3, 7, 8, 100}) {
      std::size_t next = 0, smallest = count, largest = 0;
      for (int k = 1; k <= of; ++k) {
        const ShardRange r = shard_range(count, k, of);
        EXPECT_EQ(r.first, next) << count << " " << k << "/" << of;
        ASSERT_LE(r.first, r.last);
        smallest = std::min(smallest, r.last - r.first);
        largest = std::max(largest, r.last - r.first);
        next = r.last;
      }
      EXPECT_EQ(next, count);
      EXPECT_LE(largest - smallest, 1U);
    }
  }
}

TEST(ShardArgument, ParsesKOverNAndRefusesTheRest) {
  const ShardArgument ok = parse_shard_argument("3/8");
  EXPECT_TRUE(ok.error.empty());
  EXPECT_EQ(ok.index, 3);
  EXPECT_EQ(ok.of, 8);
  for (const char* bad : {"0/8", "9/8", "3", "a/b", "3/", "/8", "-1/8", "3/8/9", "", " 3/8", "3/0"}) {
    const ShardArgument r = parse_shard_argument(bad);
    EXPECT_TRUE(contains(r.error, "expected K/N")) << bad << ": " << r.error;
  }
}

TEST(Shard, MergedShardsEqualTheSingleRunForAnySplit) {
  const StudySpec spec = generated_spec(60);
  const StudyResult single = run_study(spec.count, source_of(spec), options_of(spec));
  ASSERT_EQ(single.instances, 60);
  const bool has_inf = std::any_of(single.rows.begin(), single.rows.end(), [](const StudyRow& r) { return std::isinf(r.run.cost); });
  EXPECT_TRUE(has_inf) << "no run without an allocation: the +inf cost is not exercised";
  std::mt19937 shuffle(5);
  for (const int of : {1, 2, 3, 7}) {
    SCOPED_TRACE("N = " + std::to_string(of));
    std::vector<StudyShard> shards;
    std::vector<std::string> names;
    for (int k = 1; k <= of; ++k) {
      const StudyShard ran = run_shard(spec, k, of, source_of(spec), options_of(spec));
      const StudyShard read = round_trip(ran, "shard-" + std::to_string(k) + ".json");
      expect_same_rows(ran.result.rows, read.result.rows, true);  // seconds too: the JSON keeps them exactly
      EXPECT_EQ(csv_of(ran.result.rows), csv_of(read.result.rows));
      shards.push_back(read);
      names.push_back("shard-" + std::to_string(k) + ".json");
    }
    std::vector<std::size_t> order(shards.size());
    for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
    std::shuffle(order.begin(), order.end(), shuffle);
    std::vector<StudyShard> shuffled;
    std::vector<std::string> shuffled_names;
    for (const std::size_t k : order) {
      shuffled.push_back(shards[k]);
      shuffled_names.push_back(names[k]);
    }
    const MergedStudy merged = merge_shards(shuffled, shuffled_names);
    ASSERT_TRUE(merged.error.empty()) << merged.error;
    EXPECT_TRUE(same_spec(merged.spec, spec));
    expect_same_rows(merged.result.rows, single.rows, false);
    EXPECT_EQ(merged.result.instances, single.instances);
    EXPECT_EQ(merged.result.exact_optimal, single.exact_optimal);
    EXPECT_EQ(merged.result.exact_unallocatable, single.exact_unallocatable);
    EXPECT_EQ(merged.result.exact_limit, single.exact_limit);
    EXPECT_EQ(merged.result.unreadable, single.unreadable);
    ASSERT_EQ(merged.result.misbehaviours.size(), single.misbehaviours.size());
    // The CSV but its seconds column, the table and the plot.
    const auto without_seconds = [](std::vector<StudyRow> rows) {
      for (StudyRow& r : rows) r.run.seconds = 0.0;
      return csv_of(rows);
    };
    EXPECT_EQ(without_seconds(merged.result.rows), without_seconds(single.rows));
    EXPECT_EQ(figures_of(merged.result.rows, spec.methods), figures_of(single.rows, spec.methods));
    const std::vector<MethodSummary> a = summarise(merged.result.rows, spec.methods), b = summarise(single.rows, spec.methods);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t m = 0; m < a.size(); ++m) {
      EXPECT_EQ(a[m].gaps, b[m].gaps);
      EXPECT_EQ(a[m].valid, b[m].valid);
      EXPECT_EQ(a[m].candidate_absent, b[m].candidate_absent);
    }
  }
}

TEST(Shard, FilesUnreadableAndMisbehavioursSurviveTheRoundTrip) {
  StudySpec spec;
  spec.methods = {exact_method()};
  spec.files = {"a.json", "b.json", "c.json"};
  spec.count = 3;
  spec.seed = 4;
  StudyShard shard{2, 2, shard_range(3, 2, 2), spec, {}};  // instance c.json
  shard.result.unreadable = {"c.json: at /tree: missing"};
  const StudyShard read = round_trip(shard, "s.json");
  EXPECT_EQ(read.result.unreadable, shard.result.unreadable);
  EXPECT_EQ(read.spec.files, spec.files);
  EXPECT_FALSE(read.spec.generate.has_value());

  // A misbehaving row comes back as a misbehaviour of its method.
  StudyShard bad{1, 2, shard_range(3, 1, 2), spec, {}};  // a.json, b.json
  bad.result.instances = 2;
  for (const char* key : {"a.json", "b.json"}) {
    StudyRow row;
    row.instance = key;
    row.seed = 4;
    row.method = "exact";
    row.outcome = std::string(key) == "b.json" ? Outcome::Invalid : Outcome::NoAllocation;
    row.run.cost = std::numeric_limits<double>::infinity();
    row.run.lower_bound = -std::numeric_limits<double>::infinity();
    row.detail = "fails verification: x";
    bad.result.rows.push_back(row);
  }
  const StudyShard back = round_trip(bad, "bad.json");
  ASSERT_EQ(back.result.misbehaviours.size(), 1U);
  EXPECT_EQ(back.result.misbehaviours[0].instance.key, "b.json");
  EXPECT_EQ(back.result.misbehaviours[0].method.name, "exact");
  EXPECT_EQ(back.result.misbehaviours[0].what, "fails verification: x");
  EXPECT_TRUE(std::isinf(back.result.rows[0].run.cost) && back.result.rows[0].run.cost > 0);
  EXPECT_TRUE(std::isinf(back.result.rows[0].run.lower_bound) && back.result.rows[0].run.lower_bound < 0);
  const MergedStudy merged = merge_shards({read, back}, {"s.json", "bad.json"});
  ASSERT_TRUE(merged.error.empty()) << merged.error;
  EXPECT_EQ(merged.result.rows.size(), 2U);
  EXPECT_EQ(merged.result.unreadable.size(), 1U);
  EXPECT_EQ(merged.result.misbehaviours.size(), 1U);
}

class ShardRefusals : public ::testing::Test {
 protected:
  void SetUp() override {
    spec = generated_spec(9);
    for (int k = 1; k <= 3; ++k) shards.push_back(run_shard(spec, k, 3, source_of(spec), options_of(spec)));
  }
  std::string merge_error(const std::vector<StudyShard>& s, const std::vector<std::string>& names) {
    return merge_shards(s, names).error;
  }
  /// The message parse_shard gives on shard 2's JSON after `change`.
  template <typename Change>
  std::string read_error(Change change) {
    json doc = shard_to_json(shards[1]);
    change(doc);
    const ShardRead r = parse_shard(doc.dump(), "shard-2.json");
    EXPECT_FALSE(r.shard.has_value());
    return r.error;
  }
  StudySpec spec;
  std::vector<StudyShard> shards;
};

TEST_F(ShardRefusals, MissingRepeatedOrForeignShards) {
  const std::string missing = merge_error({shards[0], shards[2]}, {"a.json", "c.json"});
  EXPECT_EQ(missing, "shard 2 of 3 is missing");
  EXPECT_TRUE(contains(merge_error({shards[0]}, {"a.json"}), "shards 2, 3 of 3 are missing"));
  EXPECT_EQ(merge_error({shards[0], shards[1], shards[1], shards[2]}, {"a.json", "b.json", "b2.json", "c.json"}),
            "shard 2 of 3 is given twice: b.json and b2.json");
  EXPECT_EQ(merge_error({}, {}), "no shard given");

  StudySpec other = spec;
  other.time_limit = 5;
  StudyShard foreign = run_shard(other, 2, 3, source_of(other), options_of(other));
  EXPECT_EQ(merge_error({shards[0], foreign, shards[2]}, {"a.json", "x.json", "c.json"}),
            "a.json and x.json are shards of different studies (their spec differs at /spec/time_limit)");
  other = spec;
  other.methods.erase(other.methods.begin());
  foreign = run_shard(other, 2, 3, source_of(other), options_of(other));
  EXPECT_TRUE(contains(merge_error({shards[0], foreign, shards[2]}, {"a.json", "x.json", "c.json"}), "/spec/methods")) ;
  const StudyShard of_four = run_shard(spec, 2, 4, source_of(spec), options_of(spec));
  EXPECT_EQ(merge_error({shards[0], of_four}, {"a.json", "y.json"}),
            "y.json is shard 2 of 4, but a.json is shard 1 of 3: not shards of one split");
}

TEST_F(ShardRefusals, EveryCorruptionNamesTheFileAndThePointer) {
  EXPECT_EQ(read_error([](json& d) { d["result"]["rows"][3]["outcome"] = 7; }),
            "shard-2.json: at /result/rows/3/outcome: expected a string, got number");
  EXPECT_TRUE(contains(read_error([](json& d) { d["result"]["rows"][3]["outcome"] = "great"; }),
                       "shard-2.json: at /result/rows/3/outcome: expected one of valid, no-allocation"));
  EXPECT_EQ(read_error([](json& d) { d["result"]["rows"][0]["run"].erase("cost"); }),
            "shard-2.json: at /result/rows/0/run/cost: missing");
  EXPECT_EQ(read_error([](json& d) { d["result"]["rows"][0]["run"]["cost"] = "cheap"; }),
            "shard-2.json: at /result/rows/0/run/cost: expected a number, \"inf\", \"-inf\" or \"nan\", got \"cheap\"");
  EXPECT_EQ(read_error([](json& d) { d["result"]["rows"][1]["extra"] = 1; }), "shard-2.json: at /result/rows/1/extra: unknown field");
  EXPECT_EQ(read_error([](json& d) { d["format"] = "coba-sweep-shard"; }),
            "shard-2.json: at /format: expected \"coba-gap-shard\", got \"coba-sweep-shard\"");
  EXPECT_TRUE(contains(read_error([](json& d) { d["version"] = 2; }), "shard-2.json: at /version: expected 1"));
  EXPECT_TRUE(contains(read_error([](json& d) { d["shard"]["index"] = 4; }), "shard-2.json: at /shard/index: expected an integer in [1, 3]"));
  EXPECT_TRUE(contains(read_error([](json& d) { d["shard"]["first"] = 0; }), "shard-2.json: at /shard: shard 2 of 3 of 9 instances is [3, 6)"));
  EXPECT_TRUE(contains(read_error([](json& d) { d["result"]["rows"].erase(0); }), "shard-2.json: at /result/rows: expected 9 rows"));
  EXPECT_TRUE(contains(read_error([](json& d) { d["result"]["rows"][0]["method"] = "greedy"; }),
                       "shard-2.json: at /result/rows/0/method: expected \"coba\""));
  EXPECT_TRUE(contains(read_error([](json& d) { d["spec"]["methods"][0]["kind"] = "magic"; }), "at /spec/methods/0/kind"));
  EXPECT_TRUE(contains(read_error([](json& d) { d["spec"]["methods"][0]["name"] = "nosuch"; }), "at /spec/methods/0/name"));
  EXPECT_TRUE(contains(read_error([](json& d) { d["spec"]["generate"]["robots"] = 0; }), "at /spec/generate"));
  EXPECT_TRUE(contains(read_error([](json& d) { d["spec"]["seed"] = -1; }), "at /spec/seed"));
  EXPECT_TRUE(contains(read_error([](json& d) { d = json::array(); }), "shard-2.json: at /: expected an object"));

  const ShardRead truncated = parse_shard(shard_to_json(shards[1]).dump().substr(0, 100), "t.json");
  EXPECT_FALSE(truncated.shard.has_value());
  EXPECT_TRUE(contains(truncated.error, "t.json")) << truncated.error;
  const ShardRead repeated = parse_shard(R"({"format": "coba-gap-shard", "format": "x"})", "r.json");
  EXPECT_TRUE(contains(repeated.error, "r.json")) << repeated.error;
  EXPECT_TRUE(contains(repeated.error, "/format")) << repeated.error;
}

}  // namespace

namespace {

TEST(PackedShard, EqualsTheJsonShardRowForRow) {
  const StudySpec spec = generated_spec(40);
  for (const int of : {1, 3}) {
    for (int k = 1; k <= of; ++k) {
      const StudyShard ran = run_shard(spec, k, of, source_of(spec), options_of(spec));
      const ShardRead packed = parse_packed_shard(shard_to_packed(ran), "packed");
      ASSERT_TRUE(packed.shard.has_value()) << packed.error;
      const StudyShard from_json = round_trip(ran, "json");
      expect_same_rows(packed.shard->result.rows, from_json.result.rows, true);
      EXPECT_EQ(csv_of(packed.shard->result.rows), csv_of(ran.result.rows));
      EXPECT_EQ(packed.shard->result.misbehaviours.size(), from_json.result.misbehaviours.size());
      EXPECT_EQ(packed.shard->result.instances, ran.result.instances);
      EXPECT_TRUE(same_spec(packed.shard->spec, ran.spec));
    }
  }
}

TEST(PackedShard, EveryCorruptionIsRefusedNeverACrash) {
  const StudySpec spec = generated_spec(6);
  const std::string good = shard_to_packed(run_shard(spec, 1, 1, source_of(spec), options_of(spec)));
  ASSERT_TRUE(parse_packed_shard(good, "p").shard.has_value());
  const auto refused = [](const std::string& bytes, const std::string& expected) {
    const ShardRead read = parse_packed_shard(bytes, "p.bin");
    EXPECT_FALSE(read.shard.has_value());
    EXPECT_NE(read.error.find(expected), std::string::npos) << read.error;
  };
  refused("{}", "does not start with");
  refused(good.substr(0, 30), "header's length");
  refused(good.substr(0, good.size() - 3), "truncated");
  refused(good + "x", "left after the last row");
  // Every prefix and every single-byte change: a clear refusal or a shard, never a crash.
  for (std::size_t n = 0; n < good.size(); n += 7) {
    EXPECT_FALSE(parse_packed_shard(good.substr(0, n), "p").shard.has_value()) << n;
    std::string flipped = good;
    flipped[n] = static_cast<char>(flipped[n] ^ 0x5A);
    const ShardRead read = parse_packed_shard(flipped, "p");
    EXPECT_TRUE(read.shard.has_value() != !read.error.empty());
  }
}

}  // namespace
