# libFuzzer targets, one per reader (README.md beside this file; scripts/fuzz.sh
# builds and runs them). Only in a clang build of its own, configured with
# -DCOBA_FUZZ=ON; the normal build replays their regression inputs through the
# same entry points instead (tests/fuzz/).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "COBA_FUZZ=ON needs clang: configure with CC=clang CXX=clang++")
endif()
if(COBA_SANITIZE)
  message(FATAL_ERROR "COBA_FUZZ=ON brings its own sanitizers: configure with COBA_SANITIZE=OFF")
endif()

set(COBA_FUZZ_SANITIZERS -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
# Coverage feedback and the sanitizers inside the libraries under test (and
# those they link: proofs/ uses verify/; sim/ holds the sim config reader).
foreach(lib coba_io coba_temporal coba_model coba_verify coba_proofs coba_sim)
  if(TARGET ${lib})
    target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link ${COBA_FUZZ_SANITIZERS})
  endif()
endforeach()

set(COBA_FUZZ_TARGETS instance allocation gqr temporal_json proof sim_config certificate CACHE INTERNAL "")
foreach(name IN LISTS COBA_FUZZ_TARGETS)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE coba::model coba::proofs coba::temporal nlohmann_json::nlohmann_json)
  if(name STREQUAL "sim_config")
    target_link_libraries(fuzz_${name} PRIVATE coba::sim)
  endif()
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer ${COBA_FUZZ_SANITIZERS})
  target_compile_definitions(fuzz_${name} PRIVATE COBA_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/data/examples")
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer ${COBA_FUZZ_SANITIZERS})
  coba_warnings(fuzz_${name})
endforeach()
add_custom_target(fuzz_all)
foreach(name IN LISTS COBA_FUZZ_TARGETS)
  add_dependencies(fuzz_all fuzz_${name})
endforeach()
