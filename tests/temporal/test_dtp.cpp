// Disjunctive temporal problems: solve_dtp agrees with trying every
// combination of alternatives through solve_stn, and its schedules hold.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include "coba/temporal/dtp.hpp"

#include <chrono>
#include <limits>

namespace coba::temporal {
namespace {

bool holds(const DifferenceConstraint& c, const std::vector<double>& t, double gap) {
  const double diff = t[static_cast<std::size_t>(c.to)] - t[static_cast<std::size_t>(c.from)];
  return c.strict ? diff <= c.bound - gap + 1e-12 : diff <= c.bound + 1e-12;
}

bool brute_force(const Dtp& dtp) {
  std::vector<std::size_t> pick(dtp.disjunctions.size(), 0);
  while (true) {
    Stn stn{dtp.nodes, dtp.always};
    for (std::size_t k = 0; k < pick.size(); ++k) {
      const auto& alt = dtp.disjunctions[k].alternatives[pick[k]];
      stn.constraints.insert(stn.constraints.end(), alt.begin(), alt.end());
    }
    if (solve_stn(stn).consistent) return true;
    std::size_t k = 0;
    while (k < pick.size() && ++pick[k] == dtp.disjunctions[k].alternatives.size()) pick[k++] = 0;
    if (k == pick.size()) return false;
  }
}

DifferenceConstraint random_constraint(int nodes) {
  const int from = *rc::gen::inRange(0, nodes);
  int to = *rc::gen::inRange(0, nodes - 1);
  if (to >= from) ++to;
  return {from, to, static_cast<double>(*rc::gen::inRange(-6, 7)), *rc::gen::inRange(0, 4) == 0};
}

RC_GTEST_PROP(Dtp, AgreesWithEveryCombinationThroughStn, ()) {
  Dtp dtp;
  dtp.nodes = *rc::gen::inRange(2, 6);
  const int always = *rc::gen::inRange(0, 5);
  for (int k = 0; k < always; ++k) dtp.always.push_back(random_constraint(dtp.nodes));
  const int disjunctions = *rc::gen::inRange(0, 5);
  for (int k = 0; k < disjunctions; ++k) {
    Disjunction d;
    const int alts = *rc::gen::inRange(1, 4);
    for (int a = 0; a < alts; ++a) {
      Conjunction conj;
      const int size = *rc::gen::inRange(1, 3);
      for (int c = 0; c < size; ++c) conj.push_back(random_constraint(dtp.nodes));
      d.alternatives.push_back(conj);
    }
    dtp.disjunctions.push_back(d);
  }
  DtpOptions options;
  options.min_gap = 1e-9;  // integer data: every strict gap found is a power of two
  const DtpResult r = solve_dtp(dtp, options);
  RC_ASSERT(r.status != SolveStatus::Unknown);
  RC_ASSERT((r.status == SolveStatus::Consistent) == brute_force(dtp));
  if (r.status != SolveStatus::Consistent) return;
  RC_ASSERT(r.times.size() == static_cast<std::size_t>(dtp.nodes));
  for (const auto& c : dtp.always) RC_ASSERT(holds(c, r.times, r.gap));
  for (std::size_t k = 0; k < dtp.disjunctions.size(); ++k) {
    for (const auto& c : dtp.disjunctions[k].alternatives[static_cast<std::size_t>(r.choice[k])]) {
      RC_ASSERT(holds(c, r.times, r.gap));
    }
  }
  for (const double t : r.times) RC_ASSERT(t >= 0.0);
}

// A seconds limit becomes a point on the steady clock only through
// Deadline::after(), which saturates: `now + 1e10 s` overflowed the clock's
// nanoseconds and came out in the past ("stop at once"), and NaN cast to
// ticks is undefined. Huge, infinite, zero, negative and NaN limits: none.
TEST(Deadline, SaturatesInsteadOfOverflowing) {
  const double inf = std::numeric_limits<double>::infinity();
  for (const double s : {0.0, -1.0, -inf, inf, std::numeric_limits<double>::quiet_NaN(), 9.3e9, 1e10, 1e300,
                         std::numeric_limits<double>::max()}) {
    const Deadline d = Deadline::after(s);
    EXPECT_TRUE(d.none()) << s;
    EXPECT_FALSE(d.passed()) << s;
    EXPECT_EQ(d.seconds_left(), inf) << s;
    EXPECT_EQ(d.at(), Deadline::Clock::time_point::max()) << s;
  }
  const auto now = Deadline::Clock::now();
  const Deadline hour = Deadline::after(3600.0, now);
  EXPECT_FALSE(hour.none());
  EXPECT_FALSE(hour.passed(now));
  EXPECT_TRUE(hour.passed(now + std::chrono::hours(2)));
  EXPECT_NEAR(hour.seconds_left(now), 3600.0, 1e-6);
  EXPECT_EQ(hour.seconds_left(now + std::chrono::hours(2)), 0.0);
  // A century is still a deadline; the earlier of two wins.
  const Deadline century = Deadline::after(3.2e9, now);
  EXPECT_FALSE(century.none());
  EXPECT_GT(century.at(), now);
  EXPECT_EQ(Deadline::earlier(century, hour).at(), hour.at());
  EXPECT_EQ(Deadline::earlier(Deadline{}, hour).at(), hour.at());
}

// A DTP search under a huge limit runs to its answer.
TEST(Deadline, AHugeLimitDoesNotStopADtpSearch) {
  Dtp dtp;
  dtp.nodes = 3;
  dtp.disjunctions.push_back({{{{1, 2, -1.0, false}}, {{2, 1, -1.0, false}}}});
  DtpOptions o;
  o.deadline = Deadline::after(1e10);
  EXPECT_EQ(solve_dtp(dtp, o).status, SolveStatus::Consistent);
}

TEST(Dtp, ChoosesTheOrderThatFitsAWindow) {
  // Two tasks of length 5 with a travel gap of 2 between them, in either
  // order; the first must end by 6, so only a-then-b fits.
  // Nodes: 1 = a start, 2 = a end, 3 = b start, 4 = b end.
  Dtp dtp;
  dtp.nodes = 5;
  dtp.always = {{1, 2, 5, false}, {2, 1, -5, false}, {3, 4, 5, false}, {4, 3, -5, false}, {0, 2, 6, false}};
  dtp.disjunctions.push_back({{{{3, 2, -2, false}}, {{1, 4, -2, false}}}});  // a + 2 <= b, or b + 2 <= a
  const DtpResult r = solve_dtp(dtp);
  ASSERT_EQ(r.status, SolveStatus::Consistent);
  EXPECT_EQ(r.choice[0], 0);
  EXPECT_DOUBLE_EQ(r.times[1], 0.0);
  EXPECT_DOUBLE_EQ(r.times[3], 7.0);
  dtp.always.push_back({0, 4, 6, false});  // b must also end by 6: impossible
  EXPECT_EQ(solve_dtp(dtp).status, SolveStatus::Inconsistent);
}

TEST(Dtp, StrictSeparationBelowTheMinimumGapIsNoSchedule) {
  // t1 < t2 < t1 + 1e-7: only a separation the checker cannot see.
  Dtp dtp;
  dtp.nodes = 3;
  dtp.always = {{1, 2, 0, true}, {2, 1, 1e-7, false}};
  EXPECT_EQ(solve_dtp(dtp).status, SolveStatus::Inconsistent);
  DtpOptions fine;
  fine.min_gap = 1e-9;
  EXPECT_EQ(solve_dtp(dtp, fine).status, SolveStatus::Consistent);
}

}  // namespace
}  // namespace coba::temporal
