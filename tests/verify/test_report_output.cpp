// The report's JSON form and the Gantt chart drawn from it.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "coba/verify/gantt.hpp"
#include "coba/verify/json.hpp"
#include "fixtures.hpp"

namespace coba::verify {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using namespace coba::verify::testing;

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t pos = text.find(what); pos != std::string::npos; pos = text.find(what, pos + what.size())) ++n;
  return n;
}

TEST(ReportJson, CarriesVerdictViolationsIntervalsAndMilestones) {
  const model::Instance in = relay_instance();
  model::Allocation a = relay_valid();
  award(a, "B").start = 8;
  const nlohmann::ordered_json doc = report_json(check_allocation(in, a));
  EXPECT_EQ(doc["valid"], false);
  EXPECT_EQ(doc["epsilon"], 1e-6);
  EXPECT_EQ(doc["computed_total_cost"], 50.0);
  ASSERT_EQ(doc["violations"].size(), 1U);
  EXPECT_EQ(doc["violations"][0]["rule"], "allen");
  EXPECT_EQ(doc["violations"][0]["message"], "A [0, 10] and B [8, 13]: required {< m}, actual o");
  EXPECT_EQ(doc["violations"][0]["nodes"], nlohmann::ordered_json({"A", "B"}));
  bool root = false;
  for (const auto& i : doc["intervals"]) {
    if (i["node"] == "T") {
      root = true;
      EXPECT_EQ(i["award"], nullptr);
      EXPECT_EQ(i["start"], 0.0);
      EXPECT_EQ(i["end"], 35.0);
    }
  }
  EXPECT_TRUE(root);
  ASSERT_FALSE(doc["milestones"].empty());
  EXPECT_EQ(doc["milestones"][0]["owner"], "T");
}

TEST(ReportJson, UnknownTotalIsNull) {
  const model::Instance in = relay_instance();
  model::Allocation a = relay_valid();
  award(a, "A").robot = "r4";
  EXPECT_EQ(report_json(check_allocation(in, a))["computed_total_cost"], nullptr);
}

TEST(Gantt, ValidChartHasLanesBarsAndTitle) {
  const model::Instance in = relay_instance();
  const model::Allocation a = relay_valid();
  const std::string svg = render_gantt_svg(in, a, check_allocation(in, a));
  EXPECT_EQ(svg.rfind("<svg xmlns=\"http://www.w3.org/2000/svg\"", 0), 0U);
  EXPECT_THAT(svg, HasSubstr("</svg>"));
  EXPECT_THAT(svg, HasSubstr(">relay handover</text>"));
  EXPECT_THAT(svg, HasSubstr(">VALID</tspan>"));
  EXPECT_THAT(svg, HasSubstr("total cost 50"));
  EXPECT_THAT(svg, HasSubstr(">C via r2</text>"));         // executed by r7, relayed by r2
  EXPECT_THAT(svg, HasSubstr(">r7 (TYPE2)</text>"));       // the executor's lane
  EXPECT_THAT(svg, Not(HasSubstr(">r2 (TYPE2)</text>")));  // a relay executes nothing
  EXPECT_THAT(svg, HasSubstr(">r0 auctioneer (reserve)</text>"));
  EXPECT_THAT(svg, HasSubstr(">T (AND)</text>"));
  EXPECT_THAT(svg, HasSubstr("window of B: [5, 40]"));
  EXPECT_THAT(svg, HasSubstr("No violations"));
  EXPECT_EQ(count(svg, "stroke=\"#d62728\" stroke-width=\"2.5\""), 1U);  // no red outline but the key's sample
  EXPECT_EQ(count(svg, "<g>"), count(svg, "</g>"));
  EXPECT_EQ(count(svg, "<text"), count(svg, "</text>"));
}

TEST(Gantt, ViolationsInRedAndListed) {
  const model::Instance in = relay_instance();
  model::Allocation a = relay_valid();
  award(a, "B").start = 8;   // 1. allen A-B
  award(a, "C").start = 55;  // 2. interval-point, time 60
  const Report r = check_allocation(in, a);
  ASSERT_EQ(r.violations.size(), 2U);
  const std::string svg = render_gantt_svg(in, a, r);
  EXPECT_THAT(svg, HasSubstr("INVALID: 2 violations"));
  EXPECT_EQ(count(svg, "stroke=\"#d62728\" stroke-width=\"2.5\""), 3U + 1U);  // A, B, C and the key's sample
  EXPECT_THAT(svg, HasSubstr("1. allen: A [0, 10] and B [8, 13]: required {&lt; m}, actual o"));
  EXPECT_THAT(svg, HasSubstr("2: t=60"));                   // the time point of violation 2
  EXPECT_THAT(svg, HasSubstr("stroke-dasharray=\"6,3\""));  // the connector of violation 1
}

TEST(Gantt, EscapesTextAndListsUndrawnAwards) {
  model::Instance in = relay_instance();
  in.name = "a <b> & \"c\"";
  model::Allocation a = relay_valid();
  award(a, "A").robot = "r4";  // no such bid: no interval
  const std::string svg = render_gantt_svg(in, a, check_allocation(in, a));
  EXPECT_THAT(svg, HasSubstr("a &lt;b&gt; &amp; &quot;c&quot;"));
  EXPECT_THAT(svg, HasSubstr("award #0 on A (no interval"));
  EXPECT_THAT(svg, HasSubstr("total cost unknown"));
}

TEST(Gantt, OverlappingBarsOfOneLaneGetTheirOwnSubRows) {
  const model::Instance in = relay_instance();
  model::Allocation a = relay_valid();
  remove_award(a, "D");
  a.awards.push_back(reserve("E1", 12));  // over B [10, 15] in the auctioneer's lane
  a.awards.push_back(reserve("E2", 40));
  const std::string svg = render_gantt_svg(in, a, check_allocation(in, a));
  // The bars' y positions: B and E1 differ.
  auto bar_y = [&](const std::string& label) {
    const std::size_t text = svg.find(">" + label + "</text>");
    EXPECT_NE(text, std::string::npos) << label;
    const std::size_t rect = svg.rfind("<rect", text);
    const std::size_t y = svg.find("y=\"", rect);
    return std::stod(svg.substr(y + 3));
  };
  EXPECT_NE(bar_y("B"), bar_y("E1"));
  EXPECT_EQ(bar_y("B"), bar_y("E2"));  // E2 fits after B on the first line
}

}  // namespace
}  // namespace coba::verify
