vertiplan_add_gtest(NAME scp_models_test SOURCES ehang184_test.cc
  LIBS vertiplan_solver)
