find_package(benchmark 1.7 REQUIRED)
add_executable(bench_temporal bench_temporal.cpp)
target_link_libraries(bench_temporal PRIVATE coba::temporal benchmark::benchmark_main)
coba_warnings(bench_temporal)
