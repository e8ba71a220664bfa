coba_test(test_cli SOURCES test_cli.cpp DEPS coba::temporal)
target_compile_definitions(test_cli PRIVATE COBA_EXE="$<TARGET_FILE:coba>")
add_dependencies(test_cli coba)
