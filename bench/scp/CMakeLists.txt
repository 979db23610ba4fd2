# SCP benchmarks: ./build/<dir>/bench/scp/scp_bench (see docs/scp.md).
add_executable(scp_bench scp_bench.cc)
target_link_libraries(scp_bench PRIVATE vertiplan_solver benchmark::benchmark)
