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

std::optional<std::uint64_t> parse_byte_size(std::string_view text) {
  std::uint64_t n = 0;
  std::size_t k = 0;
  for (; k < text.size() && text[k] >= '0' && text[k] <= '9'; ++k) {
    const auto digit = static_cast<std::uint64_t>(text[k] - '0');
    if (n > (UINT64_MAX - digit) / 10) return std::nullopt;
    n = n * 10 + digit;
  }
  if (k == 0 || n == 0) return std::nullopt;
  std::uint64_t scale = 1;
  if (k < text.size()) {
    switch (text[k]) {
      case 'K': case 'k': scale = 1ULL << 10U; break;
      case 'M': case 'm': scale = 1ULL << 20U; break;
      case 'G': case 'g': scale = 1ULL << 30U; break;
      default: return std::nullopt;
    }
    if (k + 1 != text.size()) return std::nullopt;
  }
  if (n > UINT64_MAX / scale) return std::nullopt;
  return n * scale;
}

}  // namespace coba::io
