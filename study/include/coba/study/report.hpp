// The gap study's figures (docs/gap-study.md "Columns"): the per-method
// summary, the table, the CSV and the SVG plot of the gap distribution.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "coba/study/study.hpp"

namespace coba::study {

/// Per-method figures over a study. Invariants: gaps and seconds sorted;
/// gaps.size() == ties-or-not valid rows with an optimum ≤ allocated_with_optimum
/// ≤ with_optimum ≤ instances; the outcome counts sum to instances.
struct MethodSummary {
  std::string method;
  int instances = 0;
  int with_optimum = 0;            ///< instances where the exact solver proved an optimum
  int allocated_with_optimum = 0;  ///< of those, where the method's allocation is valid
  int ties = 0;                    ///< of those with an optimum
  std::vector<double> gaps;        ///< one per valid row with an optimum
  std::vector<double> gaps_at_most;  ///< one per valid row with a lower bound only
  std::vector<double> seconds;     ///< every instance
  // Outcomes (Outcome), each its own column.
  int valid = 0;
  int candidate_absent = 0, robot_conflict = 0, temporal = 0, limit = 0, other_reason = 0;  ///< NoAllocation, by reason
  int invalid = 0, below = 0, malformed = 0, crashed = 0, timed_out = 0, out_of_memory = 0;
  int rescued = 0;
};

[[nodiscard]] std::vector<MethodSummary> summarise(const std::vector<StudyRow>& rows, const std::vector<MethodSpec>& methods);

/// The q-quantile (nearest rank) of sorted values; 0 when empty.
[[nodiscard]] double quantile(const std::vector<double>& sorted, double q);

/// The readable table.
void write_table(std::ostream& out, const std::vector<MethodSummary>& summaries);
/// One line per row; columns in docs/gap-study.md. `seconds` is the last
/// column: everything before it is the same for the same instances and options.
void write_csv(std::ostream& out, const std::vector<StudyRow>& rows);
/// `text` as one CSV field (quoted when it holds a comma, quote or line break).
[[nodiscard]] std::string csv_field(const std::string& text);
/// The empirical CDF of the gap per method, as a standalone SVG.
void write_gap_svg(std::ostream& out, const std::vector<MethodSummary>& summaries, const std::string& title);

}  // namespace coba::study
