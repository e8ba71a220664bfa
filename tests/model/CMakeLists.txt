# Malformed and meaningless instance and allocation files (tests/data/model/),
# each with its exact message, read in-process and through `coba check` / `coba verify`.
coba_test(test_model_malformed SOURCES test_malformed.cpp DEPS coba::model)
target_compile_definitions(test_model_malformed PRIVATE COBA_EXE="$<TARGET_FILE:coba>")
add_dependencies(test_model_malformed coba)
