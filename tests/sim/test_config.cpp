// sim/config: Table 1's defaults, the JSON format, errors that name the file
// and the JSON path.
#include <gtest/gtest.h>

#include <limits>

#include "coba/sim/config.hpp"

namespace coba::sim {
namespace {

const std::string kTable1 = std::string(COBA_SOURCE_DIR) + "/data/paper/table1.json";

std::string first_error(const std::string& text) {
  const ConfigRead r = parse_config(text, "cfg.json");
  EXPECT_FALSE(r.ok());
  return r.describe();
}

TEST(SimConfig, Table1FileHoldsTheDefaults) {
  const ConfigRead r = read_config_file(kTable1);
  ASSERT_TRUE(r.ok()) << r.describe();
  const SimConfig defaults;
  EXPECT_EQ(write_config(r.config), write_config(defaults));
  // Table 1 itself.
  EXPECT_EQ(r.config.robot_count(), 20);
  EXPECT_EQ(r.config.types[0].count, 8);
  EXPECT_EQ(r.config.types[1].count, 8);
  EXPECT_EQ(r.config.types[2].count, 4);
  EXPECT_EQ(r.config.arrivals.lambda, 8.0);
  EXPECT_EQ(r.config.acquaintance.mu1, 300.0);
  EXPECT_EQ(r.config.acquaintance.sigma1, 20.0);
  EXPECT_EQ(r.config.comm.mu2, 120.0);
  EXPECT_EQ(r.config.comm.sigma2_squared, 10.0);
  EXPECT_EQ(r.config.width, 400.0);
  EXPECT_EQ(r.config.steps, 100000);
}

TEST(SimConfig, TheDefaultsAreTheReadingsAndBeforeReadingsTurnsEachOff) {
  const SimConfig read;
  EXPECT_EQ(read.site.urgent_fraction, 1.0);
  EXPECT_EQ(read.site.urgent_wait, 0);
  EXPECT_TRUE(read.coordination.busy_bidders && read.coordination.busy_relays && read.coordination.auctioneer_relays &&
              read.coordination.inner_bids);
  EXPECT_EQ(read.comm.sections, (std::array<int, 2>{1, 1}));
  const ConfigRead r = read_config_file(std::string(COBA_SOURCE_DIR) + "/data/paper/before-readings.json");
  ASSERT_TRUE(r.ok()) << r.describe();
  SimConfig expected;
  expected.site.urgent_fraction = 0.0;
  expected.coordination.busy_bidders = false;
  expected.coordination.busy_relays = false;
  expected.coordination.auctioneer_relays = false;
  expected.coordination.inner_bids = false;
  EXPECT_EQ(write_config(r.config), write_config(expected));
}

TEST(SimConfig, WrittenConfigReadsBackTheSame) {
  SimConfig c;
  c.types[2].count = 16;
  c.comm.mu2 = 87.25;
  c.site.push = {1.5, 2.5};
  c.seed = 18446744073709551615ULL;
  c.approach = Approach::Cobos;
  const ConfigRead r = parse_config(write_config(c), "mem");
  ASSERT_TRUE(r.ok()) << r.describe();
  EXPECT_EQ(write_config(r.config), write_config(c));
  EXPECT_EQ(r.config.seed, c.seed);
}

TEST(SimConfig, MembersAreOptional) {
  const ConfigRead r = parse_config(R"({"format": "coba-sim-config 1", "arrivals": {"lambda": 4}})", "mem");
  ASSERT_TRUE(r.ok()) << r.describe();
  EXPECT_EQ(r.config.arrivals.lambda, 4.0);
  EXPECT_EQ(r.config.arrivals.period, SimConfig{}.arrivals.period);
  EXPECT_EQ(r.config.robot_count(), 20);
}

TEST(SimConfig, ShapeErrorsNameTheJsonPath) {
  EXPECT_EQ(first_error(R"({"arena": {}})"), "cfg.json: at /: missing member \"format\" (\"coba-sim-config 1\")");
  EXPECT_EQ(first_error(R"({"format": "coba-sim-config 2"})"), "cfg.json: at /format: expected \"coba-sim-config 1\"");
  EXPECT_EQ(first_error(R"({"format": "coba-sim-config 1", "robot_types": {"TYPE2": {"speed": "fast"}}})"),
            "cfg.json: at /robot_types/TYPE2/speed: expected a number, found a string");
  EXPECT_EQ(first_error(R"({"format": "coba-sim-config 1", "robot_types": {"TYPE4": {}}})"),
            "cfg.json: at /robot_types/TYPE4: unknown member \"TYPE4\" (expected one of: TYPE1, TYPE2, TYPE3, meta)");
  EXPECT_EQ(first_error(R"({"format": "coba-sim-config 1", "site": {"durations": {"find": [1]}}})"),
            "cfg.json: at /site/durations/find: expected a range [min, max]");
  EXPECT_EQ(first_error(R"({"format": "coba-sim-config 1", "run": {"steps": 1.5}})"),
            "cfg.json: at /run/steps: expected an integer, found a number");
  EXPECT_EQ(first_error(R"({"format": "coba-sim-config 1", "run": {"seed": -1}})"),
            "cfg.json: at /run/seed: expected a non-negative integer, found a number");
  EXPECT_EQ(first_error(R"({"format": "coba-sim-config 1", "robot_types": {"TYPE1": {"count": -2}}})"),
            "cfg.json: at /robot_types/TYPE1/count: expected an integer in [0, 100000]");
  EXPECT_EQ(first_error(R"({"format": "coba-sim-config 1", "run": {"approach": "auction"}})"),
            "cfg.json: at /run/approach: expected \"coba\", \"traderbots\" or \"cobos\"");
  EXPECT_EQ(first_error("[1, 2]"), "cfg.json: at /: expected an object, found an array");
}

TEST(SimConfig, SyntaxErrorsNameTheLine) {
  const ConfigRead r = parse_config("{\n  \"format\": \"coba-sim-config 1\",\n  \"arena\": {\"width\": }\n}", "cfg.json");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error.line, 3);
  EXPECT_NE(r.describe().find("cfg.json:3: malformed JSON"), std::string::npos) << r.describe();
}

TEST(SimConfig, ValuesOutOfRangeAreAllReportedWithTheirPaths) {
  const ConfigRead r = parse_config(R"({"format": "coba-sim-config 1",
    "communication": {"sigma2_squared": 0},
    "acquaintance": {"tau": 1},
    "robot_types": {"TYPE1": {"count": 0}, "TYPE2": {"count": 0}, "TYPE3": {"count": 0, "speed": -1}},
    "site": {"durations": {"push": [5, 4]}}})",
                                    "cfg.json");
  ASSERT_TRUE(r.error.message.empty());
  EXPECT_EQ(r.describe(),
            "cfg.json: at /robot_types/TYPE3/speed: must be > 0\n"
            "cfg.json: at /robot_types: the team needs at least one robot\n"
            "cfg.json: at /communication/sigma2_squared: must be > 0\n"
            "cfg.json: at /acquaintance/tau: must lie in (0, 1)\n"
            "cfg.json: at /site/durations/push/1: must be >= the minimum");
}

TEST(SimConfig, UrgencyMembersAreReadWrittenAndCheckedWithTheirPaths) {
  // Defaults: the reading (every site urgent, no wait).
  EXPECT_EQ(SimConfig{}.site.urgent_fraction, 1.0);
  EXPECT_EQ(SimConfig{}.site.urgent_wait, 0);
  const ConfigRead r = parse_config(R"({"format": "coba-sim-config 1", "site": {"urgent_fraction": 0.25, "urgent_wait": 120}})", "mem");
  ASSERT_TRUE(r.ok()) << r.describe();
  EXPECT_EQ(r.config.site.urgent_fraction, 0.25);
  EXPECT_EQ(r.config.site.urgent_wait, 120);
  const ConfigRead back = parse_config(write_config(r.config), "mem");
  ASSERT_TRUE(back.ok()) << back.describe();
  EXPECT_EQ(back.config.site.urgent_fraction, 0.25);
  EXPECT_EQ(back.config.site.urgent_wait, 120);
  EXPECT_NE(write_config(r.config), write_config(SimConfig{}));  // so the sweep's fingerprint sees them
  // Wrong types.
  EXPECT_EQ(first_error(R"({"format": "coba-sim-config 1", "site": {"urgent_fraction": "all"}})"),
            "cfg.json: at /site/urgent_fraction: expected a number, found a string");
  EXPECT_EQ(first_error(R"({"format": "coba-sim-config 1", "site": {"urgent_fraction": true}})"),
            "cfg.json: at /site/urgent_fraction: expected a number, found a boolean");
  EXPECT_EQ(first_error(R"({"format": "coba-sim-config 1", "site": {"urgent_wait": 1.5}})"),
            "cfg.json: at /site/urgent_wait: expected an integer, found a number");
  EXPECT_EQ(first_error(R"({"format": "coba-sim-config 1", "site": {"urgent_wait": "soon"}})"),
            "cfg.json: at /site/urgent_wait: expected an integer, found a string");
  // Out of range: every one reported.
  EXPECT_EQ(first_error(R"({"format": "coba-sim-config 1", "site": {"urgent_fraction": 1.5, "urgent_wait": -1}})"),
            "cfg.json: at /site/urgent_fraction: must lie in [0, 1]\n"
            "cfg.json: at /site/urgent_wait: must be >= 0");
  EXPECT_EQ(first_error(R"({"format": "coba-sim-config 1", "site": {"urgent_fraction": -0.01}})"),
            "cfg.json: at /site/urgent_fraction: must lie in [0, 1]");
  SimConfig nan;
  nan.site.urgent_fraction = std::numeric_limits<double>::quiet_NaN();
  ASSERT_EQ(validate(nan).size(), 1U);
  EXPECT_EQ(validate(nan)[0].path, "/site/urgent_fraction");
  // The bounds themselves are fine.
  EXPECT_TRUE(parse_config(R"({"format": "coba-sim-config 1", "site": {"urgent_fraction": 1, "urgent_wait": 0}})", "mem").ok());
  EXPECT_TRUE(parse_config(R"({"format": "coba-sim-config 1", "site": {"urgent_fraction": 0}})", "mem").ok());
}

TEST(SimConfig, MissingFileIsAnInputError) {
  const ConfigRead r = read_config_file("/nonexistent/sim.json");
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.describe(), "/nonexistent/sim.json: cannot open: No such file or directory");
}

}  // namespace
}  // namespace coba::sim

namespace coba::sim {
namespace {

/// The pointers of validate()'s problems.
std::vector<std::string> problem_paths(const SimConfig& c) {
  std::vector<std::string> out;
  for (const model::Problem& p : validate(c)) out.push_back(p.path);
  return out;
}

TEST(SimConfig, SizesAndRatesBeyondTheLimitsAreRefused) {
  using Paths = std::vector<std::string>;
  EXPECT_TRUE(validate(SimConfig{}).empty());
  SimConfig c;
  c.arrivals.lambda = 1e308;  // once a hang: a Poisson draw of mean 1e304 never ends
  EXPECT_EQ(problem_paths(c), Paths{"/arrivals/lambda"});
  c = {};
  c.arrivals.period = 1e-300;  // λ / period overflows to infinity
  EXPECT_EQ(problem_paths(c), Paths{"/arrivals/lambda"});
  c = {};
  c.arrivals.lambda = kMaxSitesPerStep * c.arrivals.period;  // at the limit: a site a step ×100, 100 steps
  c.steps = 100;
  EXPECT_TRUE(validate(c).empty());
  c.steps = 1001;  // 100,100 sites expected
  EXPECT_EQ(problem_paths(c), Paths{"/arrivals/lambda"});
  c = {};
  c.types = {RobotTypeConfig{400, 1, 1, 1}, RobotTypeConfig{400, 1, 1, 1}, RobotTypeConfig{200, 1, 1, 1}};
  EXPECT_TRUE(validate(c).empty());  // kMaxRobots
  c.types[2].count = 201;
  EXPECT_EQ(problem_paths(c), Paths{"/robot_types"});
  c.types = {RobotTypeConfig{2147483647, 1, 1, 1}, RobotTypeConfig{2147483647, 1, 1, 1}, RobotTypeConfig{1, 1, 1, 1}};  // no overflow
  EXPECT_EQ(problem_paths(c), Paths{"/robot_types"});
  c = {};
  c.width = kMaxArenaSide;
  c.height = 2 * kMaxArenaSide;
  EXPECT_EQ(problem_paths(c), Paths{"/arena/height"});
  c = {};
  c.arrivals.lambda = 0;  // no sites: any number of steps is cheap to validate
  c.steps = kMaxSteps + 1;
  EXPECT_EQ(problem_paths(c), Paths{"/run/steps"});

  // Through the reader: the file and the JSON pointer.
  const ConfigRead r = parse_config(R"({"format": "coba-sim-config 1", "arrivals": {"lambda": 1e308}})", "big.json");
  EXPECT_EQ(r.describe(), "big.json: at /arrivals/lambda: lambda 1e+308 per 10000 steps is too high: at most 100 sites a step "
                          "(the limit of docs/sim.md)");
  // The sample configs keep well within.
  for (const char* name : {"table1.json", "table1-saturated.json", "before-readings.json"}) {
    const ConfigRead sample = read_config_file(std::string(COBA_SOURCE_DIR) + "/data/paper/" + name);
    EXPECT_TRUE(sample.ok()) << sample.describe();
  }
}

}  // namespace
}  // namespace coba::sim
