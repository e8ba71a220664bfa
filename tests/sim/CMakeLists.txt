coba_test(test_sim SOURCES test_config.cpp test_world.cpp test_comm.cpp test_run.cpp test_coordination.cpp test_sweep.cpp test_tune.cpp test_urgency.cpp DEPS coba::sim coba::model)

# `coba sim` run as a user would.
coba_test(test_sim_cli SOURCES test_sim_cli.cpp test_sweep_cli.cpp test_tune_cli.cpp DEPS coba::sim nlohmann_json::nlohmann_json)
target_compile_definitions(test_sim_cli PRIVATE COBA_EXE="$<TARGET_FILE:coba>")
add_dependencies(test_sim_cli coba)
