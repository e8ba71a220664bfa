# coba_module(NAME SOURCES... [DEPS ...]): one library per module, exported as coba::NAME,
# with its public headers under NAME/include.
function(coba_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow)
  # GCC 12 reports -Wrestrict false positives inside std::string's operator+
  # at -O2 (GCC bug 105329); nothing in coba calls memcpy on overlapping memory.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    target_compile_options(${target} PRIVATE -Wno-restrict)
    # With the sanitizers, GCC 12 also reports -Wmaybe-uninitialized inside
    # libstdc++'s <regex> and std::function (false positives: the members are
    # set by their constructors); only the sanitized build is affected.
    if(COBA_SANITIZE)
      target_compile_options(${target} PRIVATE -Wno-maybe-uninitialized)
    endif()
  endif()
  if(COBA_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

function(coba_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(coba_${name} STATIC ${ARG_SOURCES})
  add_library(coba::${name} ALIAS coba_${name})
  set_target_properties(coba_${name} PROPERTIES EXPORT_NAME ${name} OUTPUT_NAME coba_${name}
    POSITION_INDEPENDENT_CODE ON)
  target_include_directories(coba_${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_features(coba_${name} PUBLIC cxx_std_20)
  target_link_libraries(coba_${name} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  coba_warnings(coba_${name})
  install(TARGETS coba_${name} EXPORT cobaTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()
