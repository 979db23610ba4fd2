vertiplan_add_gtest(NAME rcam_model_test SOURCES rcam_model_test.cc
  LIBS vertiplan_solver)
vertiplan_add_gtest(NAME rcam_foh_test SOURCES foh_test.cc
  LIBS vertiplan_solver)
