vertiplan_add_gtest(NAME tiltwing_nlp_endpoint_cost_test
  SOURCES ocp_endpoint_cost_test.cc LIBS vertiplan_solver)
vertiplan_add_gtest(NAME tiltwing_nlp_problem_test
  SOURCES vtol_problem_test.cc LIBS vertiplan_solver)
# Not a test: prints the VTOL optimisation results (docs/tiltwing.md).
add_executable(tiltwing_vtol_report vtol_report.cc)
target_link_libraries(tiltwing_vtol_report PRIVATE vertiplan_solver)
vertiplan_add_gtest(NAME tiltwing_nlp_interpolant_rows_test
  SOURCES interpolant_rows_test.cc LIBS vertiplan_solver)
vertiplan_add_gtest(NAME tiltwing_nlp_hessian_test
  SOURCES vtol_hessian_test.cc LIBS vertiplan_solver)
# The landing end to end on a coarse mesh and the certified take-off
# (refined): a minute or two.
vertiplan_add_gtest(NAME tiltwing_nlp_regression_test
  SOURCES vtol_regression_test.cc LIBS vertiplan_solver
  LABELS slow TIMEOUT 900)
