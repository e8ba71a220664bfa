#include "coba/io/number.hpp"

#include <cmath>
#include <fmt/format.h>

namespace coba::io {

std::string human_number(double value, double resolution) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  if (std::fabs(value) >= 1e15) return fmt::format("{}", value);
  if (!(resolution > 0.0) || !std::isfinite(resolution)) resolution = kDefaultResolution;
  int decimals = 0;
  for (; decimals < 15; ++decimals) {
    const double scale = std::pow(10.0, decimals);
    if (std::fabs(std::round(value * scale) / scale - value) <= resolution / 2) break;
  }
  std::string s = fmt::format("{:.{}f}", value, decimals);
  if (s.find('.') != std::string::npos) {
    while (s.back() == '0') s.pop_back();
    if (s.back() == '.') s.pop_back();
  }
  if (s == "-0") s = "0";
  return s;
}

std::string count_of(long long count, const std::string& singular, const std::string& plural) {
  return fmt::format("{} {}", count, count == 1 ? singular : plural);
}

}  // namespace coba::io
