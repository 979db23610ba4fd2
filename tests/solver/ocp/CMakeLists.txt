vertiplan_add_gtest(NAME ocp_autodiff_test SOURCES autodiff_test.cc
  LIBS vertiplan_solver)
vertiplan_add_gtest(NAME ocp_problem_capacity_test
  SOURCES problem_capacity_test.cc LIBS vertiplan_solver)
vertiplan_add_gtest(NAME ocp_reverse_ad_test SOURCES reverse_ad_test.cc
  LIBS vertiplan_solver)
