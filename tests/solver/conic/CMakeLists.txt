# Conic solver tests: ctest -L conic; the CBLIB instances (conic_cbf_test)
# carry the label "slow" instead (the harness takes one label per target). The Ipopt baseline (bench/conic/ipopt_socp.cc) is
# compiled into the agreement test; Ipopt arrives through vertiplan_solver.
add_library(conic_test_support STATIC test_support.cc random_problems.cc
  ${PROJECT_SOURCE_DIR}/bench/conic/ipopt_socp.cc
  ${PROJECT_SOURCE_DIR}/bench/conic/ocp_problems.cc)
target_link_libraries(conic_test_support PUBLIC vertiplan_solver)

vertiplan_add_gtest(NAME conic_unit_test
  SOURCES cone_set_test.cc kkt_system_test.cc kkt_bounds_test.cc
    sparse_ldl_test.cc
  LIBS conic_test_support
  LABELS conic)
vertiplan_add_gtest(NAME conic_testsets_test
  SOURCES testsets_test.cc
  LIBS conic_test_support
  LABELS conic)
vertiplan_add_gtest(NAME conic_random_test
  SOURCES random_problems_test.cc
  LIBS conic_test_support
  LABELS conic)
vertiplan_add_gtest(NAME conic_api_test
  SOURCES solver_api_test.cc
  LIBS conic_test_support
  LABELS conic)
vertiplan_add_gtest(NAME conic_no_allocation_test
  SOURCES no_allocation_test.cc
  LIBS conic_test_support
  LABELS conic)
vertiplan_add_gtest(NAME conic_ipopt_agreement_test
  SOURCES ipopt_agreement_test.cc
  LIBS conic_test_support
  LABELS conic)
vertiplan_add_gtest(NAME conic_cbf_test
  SOURCES cbf_reader_test.cc
  LIBS conic_test_support
  LABELS slow)
vertiplan_add_gtest(NAME conic_cbf_writer_test
  SOURCES cbf_writer_test.cc
  LIBS conic_test_support
  LABELS conic)
vertiplan_add_gtest(NAME conic_qpsoc_writer_test
  SOURCES qpsoc_writer_test.cc
  LIBS conic_test_support
  LABELS conic)
vertiplan_add_gtest(NAME conic_scp_subproblems_test
  SOURCES scp_subproblems_test.cc
  LIBS conic_test_support
  LABELS conic)
vertiplan_add_gtest(NAME conic_rcam_subproblems_test
  SOURCES rcam_subproblems_test.cc
  LIBS conic_test_support
  LABELS conic)
