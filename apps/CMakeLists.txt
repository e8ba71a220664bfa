find_package(CLI11 2.1 CONFIG REQUIRED)

configure_file(coba/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/coba/version.hpp @ONLY)

# Two executables from the same command sources. `coba`, the front, links only
# the light modules and runs their commands itself: loading the solvers' and
# NLopt's 29 shared libraries made `coba --version` take 13.5 ms, not 4.8 ms.
# For any other command line it execs `coba-full`, which is the whole tool.
set(coba_full_name coba-full)
# Where the front looks for coba-full when it is not beside it: relative to
# bin/, so that an installed tree can be moved.
file(RELATIVE_PATH coba_libexec_from_bindir ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_LIBEXECDIR}/coba)

# The light commands, compiled once for both executables.
add_library(coba_light_commands OBJECT
  coba/app.cpp coba/atomic_file.cpp coba/options.cpp coba/temporal_commands.cpp coba/proof_commands.cpp
  coba/check_commands.cpp coba/gen_commands.cpp coba/verify_commands.cpp)
target_include_directories(coba_light_commands PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(coba_light_commands PUBLIC coba::temporal coba::model coba::proofs coba::verify
  CLI11::CLI11 fmt::fmt)
coba_warnings(coba_light_commands)

add_executable(${coba_full_name}
  coba/full_main.cpp coba/solve_commands.cpp coba/repair_commands.cpp
  coba/allocate_commands.cpp coba/gap_commands.cpp
  coba/sim_commands.cpp coba/sweep_commands.cpp coba/sweep_shard.cpp coba/tune_commands.cpp coba/merge_commands.cpp)
target_link_libraries(${coba_full_name} PRIVATE coba_light_commands)
foreach(module solver heuristic study sim)
  if(TARGET coba_${module})
    target_link_libraries(${coba_full_name} PRIVATE coba::${module})
  endif()
endforeach()
coba_warnings(${coba_full_name})

add_executable(coba coba/main.cpp coba/dispatch.cpp)
target_link_libraries(coba PRIVATE coba_light_commands)
target_compile_definitions(coba PRIVATE COBA_FULL_EXE_NAME="${coba_full_name}"
  COBA_LIBEXEC_FROM_BINDIR="${coba_libexec_from_bindir}")
# For the tests, which build the install layout themselves.
set_target_properties(coba PROPERTIES COBA_LIBEXEC_FROM_BINDIR ${coba_libexec_from_bindir})
coba_warnings(coba)
# Building coba builds what it execs.
add_dependencies(coba ${coba_full_name})

install(TARGETS coba RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS ${coba_full_name} RUNTIME DESTINATION ${CMAKE_INSTALL_LIBEXECDIR}/coba)
