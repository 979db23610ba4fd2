# SCP benchmarks: ./build/<dir>/bench/scp/scp_bench (see docs/scp.md).
add_executable(scp_bench scp_bench.cc ipopt_conic.cc)
target_link_libraries(scp_bench PRIVATE vertiplan_solver benchmark::benchmark)
# Per-iteration trace of one solve (docs/scp.md).
add_executable(scp_trace scp_trace.cc)
target_link_libraries(scp_trace PRIVATE vertiplan_solver)
