# Every JSON example in docs/ is checked by the command it documents.
add_test(NAME docs_json_examples COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_doc_examples.py
  ${PROJECT_SOURCE_DIR}/docs $<TARGET_FILE:coba> ${CMAKE_CURRENT_BINARY_DIR}/scratch)
