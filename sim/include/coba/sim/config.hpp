// The simulation's parameters (paper §5.1, Table 1), read from JSON
// (docs/sim.md, data/paper/table1.json). Where Table 1 is silent (speeds,
// sensing ranges, site durations and deadlines, the time unit of λ) the
// defaults below are this project's choices, documented in docs/sim.md.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "coba/model/validate.hpp"
#include "coba/temporal/io.hpp"

namespace coba::sim {

/// The limits validate() enforces (docs/sim.md "Limits"): past them a run
/// would not end in reasonable time or would not fit in memory, so they are
/// refused before anything is allocated.
inline constexpr int kMaxRobots = 1000;                ///< the whole team (radio links: n_r² per step)
inline constexpr double kMaxArenaSide = 1e6;           ///< arena.width, arena.height
inline constexpr double kMaxSitesPerStep = 100.0;      ///< arrivals.lambda / arrivals.period
inline constexpr double kMaxExpectedSites = 100000.0;  ///< lambda × run.steps / period: sites a run keeps
inline constexpr std::int64_t kMaxSteps = 1000000000;  ///< run.steps (about an hour a run at Table 1)
inline constexpr int kMaxRuns = 1000000;               ///< `coba sim --runs` (streamed: bounds the time, not memory)

/// The three robot types of §5.1 (Talon, P2AT, Soryu), in Table 1's order.
inline constexpr int kTypeCount = 3;
inline constexpr std::array<const char*, kTypeCount> kTypeIds = {"TYPE1", "TYPE2", "TYPE3"};

/// Invariants: count >= 0; speed > 0 (arena units per step); sensing_range > 0
/// (a site is discovered by a robot within it); work_factor > 0 (a leaf's
/// execution time is its nominal duration times this factor).
struct RobotTypeConfig {
  int count = 0;
  double speed = 1.0;
  double sensing_range = 20.0;
  double work_factor = 1.0;
};

/// Eq. 10: N(t+τ) − N(t) ~ Poisson(λτ), τ measured in units of `period` steps
/// (the paper gives no unit; λ = 8 per 10,000 steps issues ~80 sites per
/// 100,000-step run). Invariants: lambda >= 0, period > 0.
struct ArrivalConfig {
  double lambda = 8.0;
  double period = 10000.0;
};

/// The communication reliability factor (μ₂, σ₂²) of Table 1: packet loss at
/// distance d is Φ((d − μ₂)/σ₂) (docs/sim.md). Invariants: mu2 > 0,
/// sigma2_squared > 0; 1 <= sections[k] <= kMaxSections.
///
/// Sections (docs/sim.md, reading C1, an ablation): the arena cut into a grid
/// of sections[0] columns × sections[1] rows that no link crosses; a robot is
/// in the section its position lies in. [1, 1] is one section, the radio
/// clusters of the chosen reading.
struct CommConfig {
  double mu2 = 120.0;
  double sigma2_squared = 10.0;
  std::array<int, 2> sections = {1, 1};
};
inline constexpr int kMaxSections = 100;  ///< per side of the sections' grid

/// The acquaintance relationship parameter (μ₁, σ₁) of Table 1 and the
/// give-up threshold τ (eqs. 3-4). Invariants: mu1 > 0, sigma1 > 0, 0 < tau < 1.
struct AcquaintanceConfig {
  double mu1 = 300.0;
  double sigma1 = 20.0;
  double tau = 0.2;
};

/// How the robots coordinate: CoBA, or the paper's two baselines.
enum class Approach { Coba, TraderBots, Cobos };
[[nodiscard]] const char* to_string(Approach approach);
/// Parses "coba", "traderbots", "cobos"; false on anything else.
[[nodiscard]] bool parse_approach(const std::string& text, Approach& approach);

/// A nominal leaf duration is drawn uniformly from [min, max] per site.
/// Invariant: 0 < min <= max.
struct DurationRange {
  double min = 1.0;
  double max = 1.0;
};

/// One site's task tree (docs/sim.md): AND{find, clear, transport}, clear =
/// OR{sweep = AND{garbage, obstacles}, push}. Invariants: deadline > 0 (steps
/// after arrival); scatter >= 0 (leaf locations lie within it of the centre);
/// every range as DurationRange says; 0 <= urgent_fraction <= 1;
/// urgent_wait >= 0.
///
/// Urgency (docs/sim.md, readings A2, M2; an ablation switch, 0 for the
/// model before issue 19): each site is urgent with probability
/// urgent_fraction, drawn last from its own stream so that no other draw of
/// the site changes. An urgent site whose allocation round is candidate
/// absent (Def. 3) at or after discovered_at + urgent_wait fails at
/// allocation; a non-urgent one is auctioned again, as every site was before.
struct SiteConfig {
  double deadline = 3000.0;
  double scatter = 10.0;
  double urgent_fraction = 1.0;      ///< share of sites that are urgent (reading A2: all); 0: none, the model before issue 19
  std::int64_t urgent_wait = 0;      ///< steps after discovery before a candidate-absent round fails an urgent site
  DurationRange find{40.0, 80.0};
  DurationRange garbage{80.0, 160.0};
  DurationRange obstacles{80.0, 160.0};
  DurationRange push{200.0, 300.0};
  DurationRange transport{100.0, 200.0};
};

/// How the coordinator bids and retries (docs/sim.md). Invariant:
/// reauction_interval >= 1.
///
/// Busy robots (readings A4–A7, ablation switches): with busy_bidders a robot
/// that holds work bids too (directly, as an indirect bid's executor, and the
/// auctioneer's reserve), priced on inserting the leaf after its commitments:
/// travel from where its last commitment ends, the earliest start when that
/// commitment is planned to end. With busy_relays a robot that holds work may
/// relay an indirect bid. Both false: only idle robots bid or relay, the
/// model before issue 19.
///
/// With auctioneer_relays (reading A7; CoBA only) the auctioneer, its own
/// acquaintance (a_ii = 1), bids indirectly through its acquaintances on
/// each leaf it cannot do; false: it never relays, the model before issue 19.
struct CoordinationConfig {
  std::int64_t reauction_interval = 50;  ///< steps between auctions of a site nobody could take
  bool busy_bidders = true;       ///< reading A4 (false: the model before issue 19)
  bool busy_relays = true;        ///< reading A5
  bool auctioneer_relays = true;  ///< reading A7
  /// Reading A9 (CoBA only): a robot also bids on an inner node, doing a
  /// solution subtree of it alone, its leaves one after another (eq. 1's
  /// c^val, model::serial_plan_of); false: leaves only, the model before.
  bool inner_bids = true;
};

/// Invariants: 0 < width, height <= kMaxArenaSide; 0 <= steps <= kMaxSteps;
/// each part as documented there; 1 to kMaxRobots robots; at most
/// kMaxSitesPerStep sites a step and kMaxExpectedSites a run expected.
struct SimConfig {
  double width = 400.0;
  double height = 400.0;
  std::array<RobotTypeConfig, kTypeCount> types = {
      RobotTypeConfig{8, 1.0, 30.0, 1.0},  // TYPE1 Talon: fast scout, finds victims
      RobotTypeConfig{8, 0.8, 20.0, 1.0},  // TYPE2 P2AT: clears garbage and obstacles
      RobotTypeConfig{4, 0.5, 10.0, 1.2},  // TYPE3 Soryu: transports, also clears obstacles
  };
  ArrivalConfig arrivals;
  CommConfig comm;
  AcquaintanceConfig acquaintance;
  SiteConfig site;
  CoordinationConfig coordination;
  std::int64_t steps = 100000;
  std::uint64_t seed = 1;
  Approach approach = Approach::Coba;

  [[nodiscard]] int robot_count() const;
};

/// `base` with each of issue 19's readings turned back (docs/sim.md, *The
/// paper's model, as read*): nothing urgent, only idle robots bid or relay,
/// the auctioneer never relays, one section. Over the defaults it is
/// data/paper/before-readings.json: the model before the readings.
[[nodiscard]] SimConfig before_readings(SimConfig base);

/// Invariant: ok() ⇔ error.message empty and problems empty; then `config`
/// holds the file's values over the defaults and validates.
struct ConfigRead {
  SimConfig config;
  temporal::InputError error;         ///< the document's shape (syntax, members, types)
  std::vector<model::Problem> problems;  ///< meaning: values out of range, by JSON pointer
  [[nodiscard]] bool ok() const { return error.message.empty() && problems.empty(); }
  /// Every error, one per line, each naming the source and the JSON path.
  [[nodiscard]] std::string describe() const;
};

/// Every value out of range, with the JSON pointer of its member in the
/// config format (e.g. "/robot_types/TYPE2/speed").
[[nodiscard]] std::vector<model::Problem> validate(const SimConfig& config);

/// Parses a config document: every member optional (defaults above), unknown
/// members rejected; then validates.
[[nodiscard]] ConfigRead parse_config(std::string_view text, std::string_view source);
[[nodiscard]] ConfigRead read_config_file(const std::string& path);

/// The document parse_config reads back to the same values (every member).
[[nodiscard]] std::string write_config(const SimConfig& config);

}  // namespace coba::sim
