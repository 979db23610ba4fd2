vertiplan_add_gtest(NAME service_config_test SOURCES config_test.cc
  LIBS vertiplan_service TIMEOUT 60)
vertiplan_add_gtest(NAME service_serve_cli_test SOURCES serve_cli_test.cc
  LIBS vertiplan_service TIMEOUT 60)
vertiplan_add_gtest(NAME service_daemon_process_test
  SOURCES daemon_process_test.cc LIBS vertiplan_service TIMEOUT 120)
# The process tests run the real executable.
add_dependencies(service_daemon_process_test vertiplan)
vertiplan_add_gtest(NAME service_job_queue_test SOURCES job_queue_test.cc
  LIBS vertiplan_service TIMEOUT 60)
vertiplan_add_gtest(NAME service_warm_start_cache_test
  SOURCES warm_start_cache_test.cc LIBS vertiplan_service TIMEOUT 60)
vertiplan_add_gtest(NAME service_scheduler_test SOURCES scheduler_test.cc
  LIBS vertiplan_service TIMEOUT 120)
vertiplan_add_gtest(NAME service_http_api_test SOURCES http_api_test.cc
  LIBS vertiplan_service TIMEOUT 120)
# Real cruise_descent solves through the real binary.
vertiplan_add_gtest(NAME service_plans_process_test
  SOURCES plans_process_test.cc LIBS vertiplan_service TIMEOUT 300)
add_dependencies(service_plans_process_test vertiplan)
vertiplan_add_gtest(NAME service_conic_command_process_test
  SOURCES conic_command_process_test.cc LIBS nlohmann_json::nlohmann_json
  TIMEOUT 60)
add_dependencies(service_conic_command_process_test vertiplan)
