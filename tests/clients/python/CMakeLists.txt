# The Python client's tests run on the Debian interpreter when there is one
# (install-deps.sh installs python3 there), else on python3 from PATH.
find_program(VERTIPLAN_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT VERTIPLAN_PYTHON3)
  find_program(VERTIPLAN_PYTHON3 NAMES python3 REQUIRED)
endif()
add_test(NAME clients.python.unit
  COMMAND ${VERTIPLAN_PYTHON3} -m unittest -v test_client
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(clients.python.unit PROPERTIES TIMEOUT 60 LABELS clients)
add_test(NAME clients.python.live_daemon
  COMMAND ${VERTIPLAN_PYTHON3} -m unittest -v test_live_daemon
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(clients.python.live_daemon PROPERTIES TIMEOUT 120
  LABELS clients
  ENVIRONMENT "VERTIPLAN_DAEMON=$<TARGET_FILE:vertiplan>")
