vertiplan_add_gtest(NAME nlp_collocation_derivatives_test
  SOURCES collocation_derivatives_test.cc LIBS vertiplan_solver vertiplan_options)
vertiplan_add_gtest(NAME nlp_solver_test
  SOURCES nlp_solver_test.cc LIBS vertiplan_solver vertiplan_options)
vertiplan_add_gtest(NAME nlp_cruise_descent_test
  SOURCES cruise_descent_nlp_test.cc LIBS vertiplan_solver vertiplan_options TIMEOUT 240)
vertiplan_add_gtest(NAME nlp_vs_scp_test
  SOURCES nlp_vs_scp_test.cc LIBS vertiplan_solver vertiplan_options TIMEOUT 240)
vertiplan_add_gtest(NAME nlp_dual_transfer_test
  SOURCES dual_transfer_test.cc LIBS vertiplan_solver vertiplan_options)
