add_test(NAME layering.source_tree
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_layering.py ${PROJECT_SOURCE_DIR})
add_test(NAME layering.self_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/self_test.sh)
