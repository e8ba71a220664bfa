// Numbers for people: the shortest decimal that still tells apart values that
// differ by more than a report's resolution (its tolerance), instead of the 17
// significant digits that round-trip a double. Machine output (JSON, the
// instance and allocation formats) keeps full precision and does not use this.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace coba::io {

/// The resolution reports use when they have no tolerance of their own.
inline constexpr double kDefaultResolution = 1e-6;

/// `value` with the fewest decimals (at most 15) that put it within
/// resolution / 2 of the exact value, trailing zeros dropped: 14.577379737 →
/// "14.57738" at 1e-6, "14.58" at 0.01; -15.000499999999999 → "-15.0005".
/// Magnitudes of 1e15 and more print in the shortest round-trip form; "inf",
/// "-inf" and "nan" as such; never "-0".
[[nodiscard]] std::string human_number(double value, double resolution = kDefaultResolution);

/// "1 robot", "2 robots": `count` and the noun, plural unless count is 1.
[[nodiscard]] std::string count_of(long long count, const std::string& singular, const std::string& plural);

/// A size in bytes as people write it: digits and an optional K, M or G
/// (binary: 2^10, 2^20, 2^30; either case). nullopt for anything else, for
/// 0, and for sizes beyond 2^64 − 1.
[[nodiscard]] std::optional<std::uint64_t> parse_byte_size(std::string_view text);

}  // namespace coba::io
