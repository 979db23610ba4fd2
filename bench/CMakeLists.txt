# Benchmarks. Each area folder (bench/conic, bench/scp, ...) adds its own CMakeLists.txt.
file(GLOB _bench_dirs LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(_d ${_bench_dirs})
  if(IS_DIRECTORY ${_d} AND EXISTS ${_d}/CMakeLists.txt)
    add_subdirectory(${_d})
  endif()
endforeach()
