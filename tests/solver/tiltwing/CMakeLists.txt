vertiplan_add_gtest(NAME tiltwing_model_test SOURCES tiltwing_model_test.cc
  LIBS vertiplan_solver)
vertiplan_add_gtest(NAME tiltwing_indi_test SOURCES indi_test.cc
  LIBS vertiplan_solver)
vertiplan_add_gtest(NAME tiltwing_pilot_schedule_test
  SOURCES pilot_schedule_test.cc LIBS vertiplan_solver)
# Not a test: prints the INDI-flown take-off and landing phases (docs/tiltwing.md).
add_executable(tiltwing_guess_report guess_report.cc)
target_link_libraries(tiltwing_guess_report PRIVATE vertiplan_solver)
