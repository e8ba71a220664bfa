// What the fuzz targets share: the input cap, the oracle failure, and the
// entry point's declaration. Each fuzz_*.cpp defines LLVMFuzzerTestOneInput;
// built with -fsanitize=fuzzer it is driven by libFuzzer (scripts/fuzz.sh), built
// normally it is driven by tests/fuzz/replay_main.cpp over the regression inputs.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace coba::fuzz {

/// Inputs beyond this are skipped: the targets measure robustness, not patience.
inline constexpr std::size_t kMaxInput = 64 * 1024;

/// Inputs whose networks would hold more relation cells than this (n² summed
/// over what the reader allocates) are skipped for the same reason: the
/// readers accept up to 20000 variables per network, 800 MB of relations.
inline constexpr std::uint64_t kMaxCells = std::uint64_t{1} << 22;

/// Networks (or compiled task trees) up to this size are also solved and
/// their proofs checked.
inline constexpr int kMaxSolvedVariables = 10;

inline std::string_view text_of(const std::uint8_t* data, std::size_t size) {
  return size == 0 ? std::string_view() : std::string_view(reinterpret_cast<const char*>(data), size);
}

/// An oracle found a bug: say which, and crash so that the fuzzer keeps the input.
[[noreturn]] inline void fail(const std::string& what) {
  std::fprintf(stderr, "fuzz oracle failed: %s\n", what.c_str());
  std::fflush(stderr);
  std::abort();
}

}  // namespace coba::fuzz
