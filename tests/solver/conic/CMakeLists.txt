vertiplan_add_gtest(NAME conic_testsets_test
  SOURCES testsets_test.cc test_support.cc
  LIBS vertiplan_solver)
