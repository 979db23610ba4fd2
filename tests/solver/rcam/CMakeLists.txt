vertiplan_add_gtest(NAME rcam_model_test SOURCES rcam_model_test.cc
  LIBS vertiplan_solver)
vertiplan_add_gtest(NAME rcam_foh_test SOURCES foh_test.cc
  LIBS vertiplan_solver)
vertiplan_add_gtest(NAME rcam_ptr_landing_test SOURCES ptr_landing_test.cc
  LIBS vertiplan_solver TIMEOUT 300)
vertiplan_add_gtest(NAME rcam_runway_landing_api_test SOURCES runway_landing_api_test.cc
  LIBS vertiplan_api vertiplan_solver)
vertiplan_add_gtest(NAME rcam_landing_study_test SOURCES landing_study_test.cc
  LIBS vertiplan_solver TIMEOUT 300)
