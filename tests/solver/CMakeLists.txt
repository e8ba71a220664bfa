coba_test(test_solver_repair SOURCES test_repair.cpp DEPS coba::solver coba::model coba::proofs)
# Every repaired allocation must also pass the independent checker.
if(TARGET coba_verify)
  target_link_libraries(test_solver_repair PRIVATE coba::verify)
  target_compile_definitions(test_solver_repair PRIVATE COBA_HAVE_VERIFY=1)
endif()

coba_test(test_solver_branch_and_bound SOURCES test_branch_and_bound.cpp DEPS coba::solver coba::model coba::verify)

# `coba repair` run as a user would (tests/data/solver/).
coba_test(test_solver_repair_cli SOURCES test_repair_cli.cpp DEPS coba::model)
target_compile_definitions(test_solver_repair_cli PRIVATE COBA_EXE="$<TARGET_FILE:coba>")
add_dependencies(test_solver_repair_cli coba)

# The MILP backend (CBC) against a brute-force enumeration (brute_force.hpp)
# and the checker; reads back its LP files with CoinLpIO, hence CBC here too.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CBC REQUIRED IMPORTED_TARGET cbc osi-clp)
coba_test(test_solver_milp SOURCES test_milp.cpp DEPS coba::solver coba::model coba::verify PkgConfig::CBC)
