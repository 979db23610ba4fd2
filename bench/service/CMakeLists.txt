# Service overhead and load shedding: a small load generator over real HTTP
# on 127.0.0.1 against the same solves in-process. Run with
#   build/test/bench/service/vertiplan_service_bench
# (options: --help). Not part of ctest: it measures, it does not assert.
add_executable(vertiplan_service_bench service_load_bench.cc)
target_compile_definitions(vertiplan_service_bench PRIVATE
  VERTIPLAN_BENCH_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(vertiplan_service_bench PRIVATE vertiplan_service)
