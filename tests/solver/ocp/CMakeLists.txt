vertiplan_add_gtest(NAME ocp_autodiff_test SOURCES autodiff_test.cc
  LIBS vertiplan_solver)
