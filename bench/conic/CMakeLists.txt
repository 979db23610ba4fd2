# Conic solver benchmark: ours vs Ipopt (same problems, same run, medians).
# Run: build/test/bench/conic/conic_bench [--reps N] [--ipopt-reps N]
#      [--no-ipopt] [--detail] [--filter SUBSTRING]
#      [--refinement-fraction F] [--kernels]
add_executable(conic_bench conic_bench.cc ipopt_socp.cc kernel_timing.cc
  ocp_problems.cc)
target_link_libraries(conic_bench PRIVATE vertiplan_solver)
target_compile_definitions(conic_bench PRIVATE
  VERTIPLAN_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")

# Orderings for the LDL' kernels (AMD vs METIS nested dissection, through
# CHOLMOD from libsuitesparse-dev): build/test/bench/conic/conic_ordering_bench
# [N nx nu] [--reps R]
find_library(VERTIPLAN_CHOLMOD_LIB cholmod REQUIRED)
find_path(VERTIPLAN_CHOLMOD_INCLUDE cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
add_executable(conic_ordering_bench ordering_bench.cc ocp_problems.cc)
target_include_directories(conic_ordering_bench SYSTEM PRIVATE
  ${VERTIPLAN_CHOLMOD_INCLUDE})
target_link_libraries(conic_ordering_bench PRIVATE vertiplan_solver
  ${VERTIPLAN_CHOLMOD_LIB})
