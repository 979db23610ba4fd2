vertiplan_add_gtest(NAME scp_engine_test SOURCES scp_test.cc subproblem_accuracy_test.cc
  LIBS vertiplan_solver)
