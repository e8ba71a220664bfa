# Every JSON example in docs/ is checked by the command it documents.
add_test(NAME docs_json_examples COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_doc_examples.py
  ${PROJECT_SOURCE_DIR}/docs $<TARGET_FILE:coba> ${CMAKE_CURRENT_BINARY_DIR}/scratch)

# The example external allocator (docs/external-allocators.md) allocates only what `coba verify` accepts.
add_test(NAME example_allocator_greedy COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_example_allocators.py
  $<TARGET_FILE:coba> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/allocator-scratch)
set_tests_properties(example_allocator_greedy PROPERTIES TIMEOUT 120)

# docs/your-allocator.md's commands run as written and print what it shows
# (the Release build only: its studies run Python allocators for a minute).
add_test(NAME docs_your_allocator COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_doc_commands.py
  ${PROJECT_SOURCE_DIR}/docs/your-allocator.md $<TARGET_FILE_DIR:coba> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/your-allocator)
set_tests_properties(docs_your_allocator PROPERTIES TIMEOUT 600 LABELS no-sanitize)

# docs/distributed.md's Slurm (with a stand-in sbatch), GNU parallel and Dask
# examples run as written, and their merged studies equal single runs (the
# Release build only: the Dask example needs the Python package).
add_test(NAME docs_distributed COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_distributed_doc.py
  ${PROJECT_SOURCE_DIR}/docs/distributed.md $<TARGET_FILE_DIR:coba> ${PROJECT_BINARY_DIR}/python ${CMAKE_CURRENT_BINARY_DIR}/distributed)
set_tests_properties(docs_distributed PROPERTIES TIMEOUT 300 LABELS no-sanitize)
