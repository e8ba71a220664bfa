// A disaster site (paper §5.1): where it is, when it arrived and must be done
// by, and its task tree (docs/sim.md):
//
//   site  AND [arrival, deadline]      find {<, m} clear, clear {<, m} transport
//   ├── find       LEAF  TYPE1         locate the victim
//   ├── clear      OR
//   │   ├── sweep  AND                 garbage and obstacles, in any order or together
//   │   │   ├── garbage    LEAF TYPE2
//   │   │   └── obstacles  LEAF TYPE2 | TYPE3
//   │   └── push   LEAF  TYPE2         one robot shoves everything aside (slower)
//   └── transport  LEAF  TYPE3         carry the victim out
//
// Every solution tree needs all three types (find: TYPE1; garbage or push:
// TYPE2; transport: TYPE3), as §5.1 requires.
#pragma once

#include <array>
#include <cstdint>
#include <random>
#include <string>

#include "coba/model/instance.hpp"
#include "coba/sim/config.hpp"

namespace coba::sim {

enum class Leaf { Find, Garbage, Obstacles, Push, Transport };
inline constexpr int kLeafCount = 5;
[[nodiscard]] const char* to_string(Leaf leaf);

/// Which types can do a leaf (type indices into kTypeIds).
[[nodiscard]] bool type_can(int type, Leaf leaf);

enum class SiteStatus {
  Waiting,     ///< issued, not yet discovered by any robot
  Discovered,  ///< a robot found it; its tree is being allocated or executed
  Completed,   ///< its tree was done before the deadline (counts toward NCT)
  Failed,      ///< its deadline passed first, or (urgent) its allocation failed (counts toward NFT)
};
[[nodiscard]] const char* to_string(SiteStatus status);

/// Invariants: arrival <= deadline; leaf locations within scatter of centre,
/// inside the arena; durations > 0; finder >= 0 ⇔ discovered_at >= 0 (always
/// for Discovered and Completed, never for Waiting; a Failed site may never
/// have been found); closed_at >= 0 ⇔ status is Completed or Failed.
struct Site {
  int id = 0;
  model::Point2 centre;
  std::int64_t arrival = 0;
  double deadline = 0.0;  ///< absolute time: arrival + SiteConfig::deadline
  std::array<model::Point2, kLeafCount> location{};
  std::array<double, kLeafCount> duration{};
  SiteStatus status = SiteStatus::Waiting;
  int finder = -1;
  std::int64_t discovered_at = -1;
  std::int64_t closed_at = -1;
  bool urgent = false;  ///< SiteConfig::urgent_fraction: a candidate-absent round fails it (docs/sim.md)
};

/// A new site arriving at step `now`, drawn from `rng` (its own stream).
/// Whether it is urgent is drawn last, so the centre, leaves and durations
/// are the same whatever SiteConfig::urgent_fraction is.
[[nodiscard]] Site make_site(int id, std::int64_t now, const SimConfig& config, std::mt19937_64& rng);

/// The site's task tree with times relative to `now` (the auction's time
/// origin): the root's window is [max(0, arrival − now), deadline − now].
/// Node ids are "site", "find", ... (one site per auction instance).
[[nodiscard]] model::TaskTree site_task_tree(const Site& site, double now);

}  // namespace coba::sim
