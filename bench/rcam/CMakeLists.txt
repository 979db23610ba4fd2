# RCAM landing by xPTR: the Monte Carlo (Table 4) and the scenario table with
# timings (see docs/rcam.md for the commands).
add_executable(rcam_monte_carlo rcam_monte_carlo.cc)
target_link_libraries(rcam_monte_carlo PRIVATE vertiplan_solver)
add_executable(rcam_scenarios rcam_scenarios.cc)
target_link_libraries(rcam_scenarios PRIVATE vertiplan_solver)
add_executable(rcam_foh_bench rcam_foh_bench.cc)
target_link_libraries(rcam_foh_bench PRIVATE vertiplan_solver)
