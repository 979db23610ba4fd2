vertiplan_add_gtest(NAME guess_remesh_test SOURCES remesh_test.cc
  LIBS vertiplan_solver TIMEOUT 60)
