// The checker on the bundled disaster example (Google Benchmark; medians with
// --benchmark_repetitions): the C++ side of the Python per-call overhead
// figure of bench/RESULTS.md ("Python package"), which times coba.verify on
// the same files (bench/python_bench.py). Run from the repository root, or
// give the folder: COBA_SOURCE_DIR=... build/bench/bench_verify.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <stdexcept>
#include <string>

#include "coba/model/json_io.hpp"
#include "coba/model/load.hpp"
#include "coba/verify/check.hpp"

namespace {

using namespace coba;

std::string example(const std::string& file) {
  const char* root = std::getenv("COBA_SOURCE_DIR");
  return std::string(root != nullptr ? root : ".") + "/data/examples/disaster/" + file;
}

void BM_VerifyDisaster(benchmark::State& state, const char* allocation_file) {
  const model::LoadResult loaded = model::load_instance(example("instance.json"));
  const model::AllocationRead read = model::read_allocation_file(example(allocation_file));
  if (!loaded.error.message.empty() || !loaded.problems.empty() || !read.ok()) {
    state.SkipWithError("cannot read data/examples/disaster (run from the repository root or set COBA_SOURCE_DIR)");
    return;
  }
  for (auto _ : state) {
    verify::Report report = verify::check_allocation(loaded.instance, read.allocation);
    benchmark::DoNotOptimize(report);
  }
}

BENCHMARK_CAPTURE(BM_VerifyDisaster, valid, "valid.json")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_VerifyDisaster, invalid_schedule, "invalid-schedule.json")->Unit(benchmark::kMicrosecond);

}  // namespace
