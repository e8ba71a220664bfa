coba_test(test_cli SOURCES test_cli.cpp DEPS coba::temporal)
target_compile_definitions(test_cli PRIVATE COBA_EXE="$<TARGET_FILE:coba>")
add_dependencies(test_cli coba)
# coba verify over many allocations: several files, --pairs lists, --json and --jsonl.
coba_test(test_verify_batch SOURCES test_verify_batch.cpp DEPS nlohmann_json::nlohmann_json)
target_compile_definitions(test_verify_batch PRIVATE COBA_EXE="$<TARGET_FILE:coba>")
add_dependencies(test_verify_batch coba)
# coba allocate and coba gap, run as a user would (the engine: tests/study/).
coba_test(test_gap_cli SOURCES test_gap_cli.cpp DEPS nlohmann_json::nlohmann_json)
target_compile_definitions(test_gap_cli PRIVATE COBA_EXE="$<TARGET_FILE:coba>")
add_dependencies(test_gap_cli coba)
# The example allocators of data/examples/allocators/ through coba gap --method NAME=cmd:...
coba_test(test_external_allocators SOURCES test_external_allocators.cpp)
target_compile_definitions(test_external_allocators PRIVATE COBA_EXE="$<TARGET_FILE:coba>")
add_dependencies(test_external_allocators coba)
# The front `coba` and the full executable it execs (apps/coba/dispatch.hpp).
coba_test(test_dispatch SOURCES test_dispatch.cpp)
target_compile_definitions(test_dispatch PRIVATE COBA_EXE="$<TARGET_FILE:coba>" COBA_FULL_EXE="$<TARGET_FILE:coba-full>"
  COBA_FULL_EXE_NAME="$<TARGET_FILE_NAME:coba-full>"
  COBA_LIBEXEC_FROM_BINDIR="$<TARGET_PROPERTY:coba,COBA_LIBEXEC_FROM_BINDIR>")
add_dependencies(test_dispatch coba)
# Bad and hostile inputs to every command, as a table (issue 16).
coba_test(test_hostile_inputs SOURCES test_hostile_inputs.cpp)
target_compile_definitions(test_hostile_inputs PRIVATE COBA_EXE="$<TARGET_FILE:coba>")
add_dependencies(test_hostile_inputs coba)
# run_app itself: exceptions that escape a command, as exit codes.
coba_test(test_app SOURCES test_app.cpp DEPS coba_light_commands)
# coba gap/sweep --shard and coba merge (docs/distributed.md); the shard format is tested in tests/study/.
coba_test(test_shard_cli SOURCES test_shard_cli.cpp)
target_compile_definitions(test_shard_cli PRIVATE COBA_EXE="$<TARGET_FILE:coba>")
add_dependencies(test_shard_cli coba)
