# Conic solver benchmark: ours vs Ipopt (same problems, same run, medians).
# Run: build/test/bench/conic/conic_bench [--reps N] [--ipopt-reps N]
#      [--no-ipopt] [--detail] [--filter SUBSTRING]
#      [--refinement-fraction F] [--kernels]
add_executable(conic_bench conic_bench.cc ipopt_socp.cc kernel_timing.cc
  ocp_problems.cc)
target_link_libraries(conic_bench PRIVATE vertiplan_solver)
target_compile_definitions(conic_bench PRIVATE
  VERTIPLAN_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
