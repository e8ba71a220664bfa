// Micro-benchmarks of the temporal engine (Google Benchmark; medians with
// --benchmark_repetitions). Whole-process timings against GQR's figures are
// in bench/temporal.sh.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "coba/temporal/generate.hpp"
#include "coba/temporal/io.hpp"
#include "coba/temporal/local_search.hpp"
#include "coba/temporal/path_consistency.hpp"
#include "coba/temporal/random.hpp"
#include "coba/temporal/solve.hpp"

namespace {

using namespace coba::temporal;

void BM_ComposeAllen(benchmark::State& state) {
  Rng rng(1);
  std::vector<Relation> rels(4096);
  for (Relation& r : rels) r = {static_cast<std::uint16_t>(rng.below(8192))};
  const Algebra& alg = algebra();
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(alg.compose_allen(rels[k & 4095], rels[(k * 7 + 1) & 4095]));
    ++k;
  }
}
BENCHMARK(BM_ComposeAllen);

void BM_PathConsistency(benchmark::State& state) {
  const Network input = random_network({static_cast<int>(state.range(0)), 9.5, 6.5, 1}, "bench");
  for (auto _ : state) {
    Network net = input;
    benchmark::DoNotOptimize(enforce_path_consistency(net).consistent);
  }
}
BENCHMARK(BM_PathConsistency)->Arg(100)->Arg(250)->Arg(500)->Arg(1000)->Unit(benchmark::kMillisecond);

void BM_SolvePlanted(benchmark::State& state) {
  const Network input = planted_network({static_cast<int>(state.range(0)), 9.5, 6.5, 1}, "bench");
  for (auto _ : state) benchmark::DoNotOptimize(solve(input).status);
}
BENCHMARK(BM_SolvePlanted)->Arg(50)->Arg(100)->Arg(200)->Unit(benchmark::kMillisecond);

// Min-conflicts moves on a closed A(n, 9.5, 6.5) network (the solver's
// first local-search budget); time per 4096 moves.
void BM_LocalSearchMoves(benchmark::State& state) {
  Network net = random_network({static_cast<int>(state.range(0)), 9.5, 6.5, 1}, "bench");
  if (!enforce_path_consistency(net).consistent) {
    state.SkipWithError("the network is refuted by path consistency");
    return;
  }
  for (auto _ : state) {
    LocalSearch search(net);
    benchmark::DoNotOptimize(search.run(4096));
  }
}
BENCHMARK(BM_LocalSearchMoves)->Arg(100)->Arg(500)->Unit(benchmark::kMillisecond);

// Reading five A(1000, 9.5, 6.5) networks in GQR format from a file: the
// command's path (io's guards, the whole file in memory, then the reader)
// against the reader straight on an ifstream (the path before io/), so that
// what the guards cost is measured, not assumed.
class GqrFile : public benchmark::Fixture {
 public:
  void SetUp(const benchmark::State&) override {
    path_ = (std::filesystem::temp_directory_path() / "coba-bench-a1000x5.gqr").string();
    std::ofstream out(path_);
    for (int k = 0; k < 5; ++k) write_gqr(out, random_network({1000, 9.5, 6.5, static_cast<std::uint64_t>(k + 1)}, "bench"));
  }
  void TearDown(const benchmark::State&) override { std::remove(path_.c_str()); }

 protected:
  std::string path_;
};

BENCHMARK_DEFINE_F(GqrFile, ReadThroughIoGuards)(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(read_network_file_lists(path_).networks.size());
}
BENCHMARK_REGISTER_F(GqrFile, ReadThroughIoGuards)->Unit(benchmark::kMillisecond);

BENCHMARK_DEFINE_F(GqrFile, ReadStraightFromIfstream)(benchmark::State& state) {
  for (auto _ : state) {
    std::ifstream in(path_, std::ios::binary);
    benchmark::DoNotOptimize(read_gqr_lists(in, path_).networks.size());
  }
}
BENCHMARK_REGISTER_F(GqrFile, ReadStraightFromIfstream)->Unit(benchmark::kMillisecond);

}  // namespace
