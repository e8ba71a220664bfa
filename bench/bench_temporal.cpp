// Micro-benchmarks of the temporal engine (Google Benchmark; medians with
// --benchmark_repetitions). Whole-process timings against GQR's figures are
// in bench/temporal.sh.
#include <benchmark/benchmark.h>

#include "coba/temporal/generate.hpp"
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

}  // namespace
