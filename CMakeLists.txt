cmake_minimum_required(VERSION 3.25)
project(vertiplan VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set_property(CACHE CMAKE_BUILD_TYPE PROPERTY STRINGS Release RelWithDebInfo Debug)

option(VERTIPLAN_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(VERTIPLAN_WERROR "Treat warnings in project code as errors" ON)
option(VERTIPLAN_BUILD_TESTS "Build the test suite" ON)
option(VERTIPLAN_BUILD_BENCH "Build the benchmarks" ON)

include(cmake/Dependencies.cmake)
include(cmake/ProjectOptions.cmake)

# Layering: solver <- api <- service. Each layer links only the one below it.
add_subdirectory(proto)
add_subdirectory(solver)
add_subdirectory(api)
add_subdirectory(service)
add_subdirectory(clients)

if(VERTIPLAN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(VERTIPLAN_BUILD_BENCH)
  add_subdirectory(bench)
endif()
