# Pure numerics. Must not include api/ or service/ (tests/layering checks it).
vertiplan_glob_sources(SOLVER_SOURCES ${CMAKE_CURRENT_SOURCE_DIR})
add_library(vertiplan_solver STATIC ${SOLVER_SOURCES})
target_link_libraries(vertiplan_solver
  PUBLIC vertiplan_options Eigen3::Eigen PkgConfig::IPOPT)
