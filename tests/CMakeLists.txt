find_package(GTest 1.12 CONFIG REQUIRED)
find_package(rapidcheck CONFIG REQUIRED)
include(GoogleTest)

# coba_test(NAME SOURCES... DEPS ...): one gtest executable, tests discovered by CTest.
function(coba_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} rapidcheck_gtest rapidcheck GTest::gtest_main GTest::gmock)
  target_compile_definitions(${name} PRIVATE COBA_SOURCE_DIR="${PROJECT_SOURCE_DIR}" COBA_BINARY_DIR="${PROJECT_BINARY_DIR}")
  coba_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "COBA_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endfunction()

add_subdirectory(temporal)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/model/CMakeLists.txt)
  add_subdirectory(model)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/proofs/CMakeLists.txt)
  add_subdirectory(proofs)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/apps/CMakeLists.txt)
  add_subdirectory(apps)
endif()

# find_package(coba) from an installed tree (sanitized libraries would need the
# consumer to link the sanitizer runtimes, so only the plain build runs it).
if(NOT COBA_SANITIZE)
  add_test(NAME install_consumer COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
    -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DSCRATCH=${PROJECT_BINARY_DIR}/install-test -P ${CMAKE_CURRENT_SOURCE_DIR}/install/run.cmake)
  set_tests_properties(install_consumer PROPERTIES LABELS no-sanitize)
endif()
