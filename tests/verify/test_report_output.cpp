// The report's JSON form and the Gantt chart drawn from it.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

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

/// The numeric value of attribute `name` in the first tag at or after `from`.
double attribute(const std::string& svg, std::size_t from, const std::string& name) {
  const std::size_t at = svg.find(" " + name + "=\"", from);
  EXPECT_NE(at, std::string::npos) << name;
  return std::stod(svg.substr(at + name.size() + 3));
}

/// The subtitle's lines: the 13px text elements, their tags removed.
std::vector<std::string> subtitle_lines(const std::string& svg) {
  std::vector<std::string> out;
  for (std::size_t pos = svg.find("font-size=\"13\">"); pos != std::string::npos; pos = svg.find("font-size=\"13\">", pos + 1)) {
    const std::size_t end = svg.find("</text>", pos);
    std::string text;
    bool tag = false;
    for (std::size_t k = svg.find('>', pos) + 1; k < end; ++k) {
      if (svg[k] == '<') tag = true;
      if (!tag) text += svg[k];
      if (svg[k] == '>') tag = false;
    }
    out.push_back(text);
  }
  return out;
}

TEST(Gantt, ALongMethodTextWrapsToTheChartWidth) {
  const model::Instance in = relay_instance();
  model::Allocation a = relay_valid();
  std::string method = "by hand:";
  for (int k = 0; k < 40; ++k) method += " step" + std::to_string(k);
  method += " " + std::string(300, 'x');  // one word wider than the chart
  a.method = method;
  const std::string svg = render_gantt_svg(in, a, check_allocation(in, a));
  const double width = attribute(svg, 0, "width");
  const std::vector<std::string> lines = subtitle_lines(svg);
  ASSERT_GE(lines.size(), 3U) << svg.substr(0, 2000);
  std::string joined;
  for (const std::string& line : lines) {
    EXPECT_LE(16 + 7.2 * static_cast<double>(line.size()), width) << line;  // kMargin + the 13px characters
    joined += line;
  }
  EXPECT_THAT(joined, HasSubstr("step39"));
  EXPECT_EQ(count(joined, "x"), 300U);
  // The rows start below the last line.
  const double last_line_y = attribute(svg, svg.rfind("<text", svg.rfind("font-size=\"13\"")), "y");
  const std::size_t first_row = svg.find(">T (AND)</text>");
  EXPECT_GT(attribute(svg, svg.rfind("<text", first_row), "y"), last_line_y + 10);
}

TEST(Gantt, TheSubtitleNamesTheMethodOnce) {
  // The bundled allocations say "by hand"; the subtitle once read "by by hand".
  const model::Instance in = relay_instance();
  model::Allocation a = relay_valid();
  a.method = "by hand";
  const std::string svg = render_gantt_svg(in, a, check_allocation(in, a));
  EXPECT_THAT(svg, HasSubstr(" · method: by hand</text>"));
  EXPECT_THAT(svg, Not(HasSubstr("by by")));
  a.method = "coba";
  EXPECT_THAT(render_gantt_svg(in, a, check_allocation(in, a)), HasSubstr(" · method: coba</text>"));
  a.method.clear();
  EXPECT_THAT(render_gantt_svg(in, a, check_allocation(in, a)), Not(HasSubstr("method")));
}

TEST(Gantt, AnEarlyStartMarksTheEarliestAllowedStartOnTheBar) {
  const model::Instance in = relay_instance();
  model::Allocation a = relay_valid();
  award(a, "D").start = 24;  // r3's bid on D starts at 25 at the earliest
  const Report r = check_allocation(in, a);
  ASSERT_FALSE(r.violations.empty());
  ASSERT_EQ(r.violations[0].rule, "early-start");
  EXPECT_EQ(r.violations[0].points, std::vector<double>{25.0});
  const std::string svg = render_gantt_svg(in, a, r);
  const std::size_t tick = svg.find("<g class=\"earliest-start\">");
  ASSERT_NE(tick, std::string::npos);
  EXPECT_THAT(svg, HasSubstr("<title>D: earliest start 25 (1. early-start)</title>"));
  // On D's bar: right of its start (24), a vertical line spanning the bar.
  const std::size_t label = svg.find(">D</text>");
  const std::size_t bar = svg.rfind("<rect", label);
  const double bar_x = attribute(svg, bar, "x"), bar_y = attribute(svg, bar, "y");
  const std::size_t line = svg.find("<line", tick);
  const double x1 = attribute(svg, line, "x1"), x2 = attribute(svg, line, "x2");
  EXPECT_EQ(x1, x2);
  EXPECT_GT(x1, bar_x);
  EXPECT_LT(attribute(svg, line, "y1"), bar_y);
  EXPECT_GT(attribute(svg, line, "y2"), bar_y + 16);
  // Without the violation there is no tick.
  EXPECT_THAT(render_gantt_svg(in, relay_valid(), check_allocation(in, relay_valid())), Not(HasSubstr("earliest-start")));
}

}  // namespace
}  // namespace coba::verify
