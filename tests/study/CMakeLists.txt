find_package(Threads REQUIRED)  # the concurrency test runs run_process from several threads
# The engine; the external-method tests run shell commands, and one runs
# `coba allocate` as an external allocator.
coba_test(test_study SOURCES test_process.cpp test_study.cpp test_shard.cpp DEPS coba::study Threads::Threads)
target_compile_definitions(test_study PRIVATE COBA_EXE="$<TARGET_FILE:coba>")
add_dependencies(test_study coba)
