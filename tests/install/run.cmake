# Installs the build tree into a scratch prefix, then builds and runs the
# consumer project against it with find_package(coba).
# -DBUILD_DIR=... -DSOURCE_DIR=... -DSCRATCH=...
file(REMOVE_RECURSE ${SCRATCH})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${SCRATCH}/prefix RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "install failed")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE_DIR}/tests/install/consumer -B ${SCRATCH}/build
  -DCMAKE_PREFIX_PATH=${SCRATCH}/prefix -DCMAKE_BUILD_TYPE=Release RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "configuring the consumer failed")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${SCRATCH}/build RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "building the consumer failed")
endif()
execute_process(COMMAND ${SCRATCH}/build/consumer RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "the consumer gave a wrong answer")
endif()

# The installed front runs the light commands itself and execs the installed
# full executable (libexec/coba/) for the rest; moved elsewhere, the tree still
# works, since the front finds it relative to bin/.
file(RENAME ${SCRATCH}/prefix ${SCRATCH}/moved-prefix)
set(front ${SCRATCH}/moved-prefix/bin/coba)
execute_process(COMMAND ${front} --version RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc OR NOT out MATCHES "^coba ")
  message(FATAL_ERROR "installed coba --version: exit ${rc}\n${out}${err}")
endif()
execute_process(COMMAND ${front} --help RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc OR NOT out MATCHES "\n  solve " OR NOT out MATCHES "\n  temporal ")
  message(FATAL_ERROR "installed coba --help does not list solve and temporal (exit ${rc}):\n${out}${err}")
endif()
execute_process(COMMAND ${front} solve ${SOURCE_DIR}/data/examples/fig3/instance.json
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc OR NOT out MATCHES "optimal, cost 240")
  message(FATAL_ERROR "installed coba solve, through the front: exit ${rc}\n${out}${err}")
endif()
