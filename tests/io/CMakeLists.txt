coba_test(test_io SOURCES test_input.cpp test_json.cpp test_number.cpp DEPS coba::io)
