vertiplan_add_gtest(NAME tiltwing_model_test SOURCES tiltwing_model_test.cc
  LIBS vertiplan_solver)
vertiplan_add_gtest(NAME tiltwing_indi_test SOURCES indi_test.cc
  LIBS vertiplan_solver)
