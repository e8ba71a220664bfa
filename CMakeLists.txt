cmake_minimum_required(VERSION 3.22)
project(coba VERSION 0.1.0 DESCRIPTION "Temporal constraints and verified multi-robot task allocation" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(COBA_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(COBA_BUILD_TESTS "Build the tests" ON)
option(COBA_BUILD_BENCH "Build the benchmarks" ON)
option(COBA_WERROR "Treat warnings as errors" ON)
option(COBA_FUZZ "Build the libFuzzer targets of fuzz/ (clang only; scripts/fuzz.sh)" OFF)

include(GNUInstallDirs)
include(cmake/CobaTarget.cmake)

find_package(nlohmann_json 3.11 REQUIRED)
find_package(fmt 9 REQUIRED)

# Relation sets are bitsets: popcount must be one instruction, not a libgcc call.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-mpopcnt COBA_HAS_POPCNT)
  if(COBA_HAS_POPCNT)
    add_compile_options(-mpopcnt)
  endif()
endif()

if(COBA_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Modules, bottom up; a module links only modules listed before it.
add_subdirectory(io)
add_subdirectory(temporal)
add_subdirectory(model)
add_subdirectory(verify)
add_subdirectory(proofs)  # uses model and verify
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/solver/CMakeLists.txt)
  add_subdirectory(solver)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/heuristic/CMakeLists.txt)
  add_subdirectory(heuristic)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/study/CMakeLists.txt)
  add_subdirectory(study)  # uses solver, heuristic, verify
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/sim/CMakeLists.txt)
  add_subdirectory(sim)  # uses everything above
endif()
add_subdirectory(apps)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/python/CMakeLists.txt)
  add_subdirectory(python)  # layer 6 beside apps: binds every module
endif()

if(COBA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(COBA_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(COBA_FUZZ)
  add_subdirectory(fuzz)
endif()

# The CMake package: find_package(coba) gives coba::temporal, coba::proofs.
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/cobaConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/cobaConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/coba)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/cobaConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(EXPORT cobaTargets NAMESPACE coba:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/coba)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/cobaConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/cobaConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/coba)
