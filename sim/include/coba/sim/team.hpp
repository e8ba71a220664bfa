// The team's composition and its heterogeneity: Balch's social entropy
// (paper eqs. 11-12), robots grouped by type (same work capacity, same class).
#pragma once

#include <span>

namespace coba::sim {

/// Het(R) = −Σ p_i log₂ p_i with p_i = |c_i| / Σ_j |c_j| (eqs. 11-12); empty
/// classes contribute nothing (p log p → 0). Requires counts >= 0 with a
/// positive sum; 0 for a single class.
[[nodiscard]] double social_entropy(std::span<const int> class_sizes);

}  // namespace coba::sim
