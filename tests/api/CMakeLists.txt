vertiplan_add_gtest(NAME api_unit_tests
  SOURCES error_codes_test.cc request_validation_test.cc plan_codec_test.cc
          problem_details_test.cc run_plan_test.cc schema_test.cc
          trajectory_csv_test.cc run_plan_fuzz_test.cc mini_json_schema.cc
  LIBS vertiplan_api)

vertiplan_add_gtest(NAME api_vtol_handlers_test
  SOURCES vtol_handlers_test.cc mini_json_schema.cc
  LIBS vertiplan_api)

# Drives the real executable, so it must be built first.
vertiplan_add_gtest(NAME api_solve_command_test
  SOURCES solve_command_test.cc
  LIBS vertiplan_api)
add_dependencies(api_solve_command_test vertiplan)
