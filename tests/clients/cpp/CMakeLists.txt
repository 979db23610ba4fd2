vertiplan_add_gtest(NAME clients_cpp_test
  SOURCES plan_client_test.cc geojson_export_test.cc plan_summary_test.cc
          cli_commands_test.cc
  LIBS vertiplan_options vertiplan_client vertiplan_cli_commands
       PkgConfig::HTTPLIB
  LABELS clients
  TIMEOUT 120)
# Against the real daemon and the real vertiplan-cli executable.
vertiplan_add_gtest(NAME clients_cpp_live_test
  SOURCES live_daemon_test.cc
  LIBS vertiplan_options vertiplan_client
  LABELS clients
  TIMEOUT 120)
add_dependencies(clients_cpp_live_test vertiplan vertiplan-cli)
