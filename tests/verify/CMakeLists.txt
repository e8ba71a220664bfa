coba_test(test_verify
  SOURCES test_relations.cpp test_check.cpp test_property.cpp test_report_output.cpp test_rules_documented.cpp
  DEPS coba::verify coba::model)

coba_test(test_verify_cli SOURCES test_verify_cli.cpp DEPS nlohmann_json::nlohmann_json)
target_compile_definitions(test_verify_cli PRIVATE COBA_EXE="$<TARGET_FILE:coba>")
add_dependencies(test_verify_cli coba)
