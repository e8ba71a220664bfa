# The fuzz targets' entry points (fuzz/fuzz_*.cpp), compiled normally and
# replayed over their regression inputs (tests/regress/fuzz/<target>/) and the
# seeds of their corpora, so that a crash a fuzzer once found stays fixed in
# every build, the sanitized one included. scripts/fuzz.sh seeds from the same folders.
set(fuzz_dir ${PROJECT_SOURCE_DIR}/fuzz)
set(regress ${PROJECT_SOURCE_DIR}/tests/regress/fuzz)
set(seeds_instance ${PROJECT_SOURCE_DIR}/data/examples ${PROJECT_SOURCE_DIR}/tests/data/model/malformed)
set(seeds_allocation ${PROJECT_SOURCE_DIR}/data/examples ${PROJECT_SOURCE_DIR}/tests/data/model/malformed-allocations)
set(seeds_gqr ${PROJECT_SOURCE_DIR}/data/temporal ${PROJECT_SOURCE_DIR}/tests/data/temporal ${PROJECT_SOURCE_DIR}/tests/regress/temporal)
set(seeds_temporal_json ${PROJECT_SOURCE_DIR}/tests/data/temporal)
set(seeds_proof ${fuzz_dir}/seeds/proof)
set(seeds_sim_config ${fuzz_dir}/seeds/sim_config ${PROJECT_SOURCE_DIR}/data/paper/table1.json
  ${PROJECT_SOURCE_DIR}/data/paper/table1-saturated.json)
set(seeds_certificate ${fuzz_dir}/seeds/certificate)
foreach(name instance allocation gqr temporal_json proof sim_config certificate)
  add_executable(replay_${name} replay_main.cpp ${fuzz_dir}/fuzz_${name}.cpp)
  target_include_directories(replay_${name} PRIVATE ${fuzz_dir})
  target_link_libraries(replay_${name} PRIVATE coba::model coba::proofs coba::temporal nlohmann_json::nlohmann_json)
  if(name STREQUAL "sim_config")
    target_link_libraries(replay_${name} PRIVATE coba::sim)
  endif()
  target_compile_definitions(replay_${name} PRIVATE COBA_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/data/examples")
  coba_warnings(replay_${name})
  add_test(NAME fuzz_replay_${name} COMMAND replay_${name} ${regress}/${name} ${seeds_${name}})
endforeach()
