# Forward-mode derivative cost on the tilt-wing model (docs/tiltwing.md):
#   build/test/bench/autodiff/autodiff_bench [--samples 15] [--reps 200]
add_executable(autodiff_bench autodiff_bench.cc)
target_link_libraries(autodiff_bench PRIVATE vertiplan_solver)
