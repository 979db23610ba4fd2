vertiplan_add_gtest(NAME scp_verify_test SOURCES verify_test.cc
  LIBS vertiplan_solver)
