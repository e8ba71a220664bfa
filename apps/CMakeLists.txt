find_package(CLI11 2.1 CONFIG REQUIRED)

configure_file(coba/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/coba/version.hpp @ONLY)

add_executable(coba
  coba/main.cpp coba/atomic_file.cpp coba/temporal_commands.cpp coba/proof_commands.cpp
  coba/check_commands.cpp coba/gen_commands.cpp coba/solve_commands.cpp coba/verify_commands.cpp coba/repair_commands.cpp
  coba/allocate_commands.cpp coba/gap_commands.cpp coba/gap_study.cpp
  coba/sim_commands.cpp coba/sweep_commands.cpp coba/tune_commands.cpp)
target_include_directories(coba PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(coba PRIVATE coba::temporal coba::model coba::proofs CLI11::CLI11 fmt::fmt)
foreach(module verify solver heuristic sim)
  if(TARGET coba_${module})
    target_link_libraries(coba PRIVATE coba::${module})
  endif()
endforeach()
coba_warnings(coba)
install(TARGETS coba RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
