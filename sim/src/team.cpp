#include "coba/sim/team.hpp"

#include <cmath>

namespace coba::sim {

double social_entropy(std::span<const int> class_sizes) {
  double total = 0.0;
  for (const int c : class_sizes) total += c;
  double het = 0.0;
  for (const int c : class_sizes) {
    if (c == 0) continue;
    const double p = c / total;
    het -= p * std::log2(p);
  }
  return het;
}

}  // namespace coba::sim
