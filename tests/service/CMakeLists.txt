vertiplan_add_gtest(NAME service_config_test SOURCES config_test.cc
  LIBS vertiplan_service TIMEOUT 60)
vertiplan_add_gtest(NAME service_serve_cli_test SOURCES serve_cli_test.cc
  LIBS vertiplan_service TIMEOUT 60)
vertiplan_add_gtest(NAME service_daemon_process_test
  SOURCES daemon_process_test.cc LIBS vertiplan_service TIMEOUT 120)
# The process tests run the real executable.
add_dependencies(service_daemon_process_test vertiplan)
