vertiplan_add_gtest(NAME scp_missions_test SOURCES cruise_descent_test.cc
  LIBS vertiplan_solver TIMEOUT 600)
