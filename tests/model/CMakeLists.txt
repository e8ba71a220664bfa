coba_test(test_model SOURCES test_model.cpp DEPS coba::model coba::proofs)
coba_test(test_model_schedule SOURCES test_schedule.cpp DEPS coba::model)

find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_test(NAME model_schemas COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_schemas.py
  ${PROJECT_SOURCE_DIR} $<TARGET_FILE:coba> ${CMAKE_CURRENT_BINARY_DIR}/schema-scratch)
