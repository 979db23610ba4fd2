# Deployment checks: manifests cross-checked against the real daemon, and a
# real Prometheus scraping it. Both start `vertiplan serve` on 127.0.0.1.
find_program(VERTIPLAN_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT VERTIPLAN_PYTHON3)
  find_program(VERTIPLAN_PYTHON3 NAMES python3 REQUIRED)
endif()
add_test(NAME deploy.manifests
  COMMAND ${VERTIPLAN_PYTHON3} -m unittest -v test_manifests
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
add_test(NAME deploy.prometheus_scrape
  COMMAND ${VERTIPLAN_PYTHON3} -m unittest -v test_prometheus_scrape
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(deploy.manifests deploy.prometheus_scrape PROPERTIES
  TIMEOUT 120
  LABELS deploy
  ENVIRONMENT "VERTIPLAN_DAEMON=$<TARGET_FILE:vertiplan>")
