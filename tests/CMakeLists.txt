# Tests mirror the source tree: tests/solver/conic/..., tests/api/..., tests/service/...
# Each folder with tests has a CMakeLists.txt calling vertiplan_add_gtest().
include(GoogleTest)

# vertiplan_add_gtest(NAME <name> SOURCES <files...> LIBS <targets...> [LABELS <l>]
#                     [TIMEOUT <s>] [RESOURCE_LOCK <name>])
# RESOURCE_LOCK serialises tests that share something global, e.g. the DDS
# domain: a test daemon serving every site would answer another test's requests.
function(vertiplan_add_gtest)
  cmake_parse_arguments(T "" "NAME;TIMEOUT;RESOURCE_LOCK" "SOURCES;LIBS;LABELS" ${ARGN})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 300)
  endif()
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE ${T_LIBS} GTest::gtest GTest::gmock GTest::gtest_main)
  target_compile_definitions(${T_NAME} PRIVATE
    VERTIPLAN_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data"
    VERTIPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    VERTIPLAN_BINARY_DIR="${PROJECT_BINARY_DIR}")
  set(_props TIMEOUT ${T_TIMEOUT})
  if(T_LABELS)
    # CMake 3.25's gtest_discover_tests flattens list-valued properties, so a
    # second label would silently become a bogus property name: refuse it.
    list(LENGTH T_LABELS _n_labels)
    if(_n_labels GREATER 1)
      message(FATAL_ERROR "vertiplan_add_gtest(${T_NAME}): one label only "
                          "(got '${T_LABELS}'); gtest_discover_tests cannot "
                          "pass several")
    endif()
    list(APPEND _props LABELS "${T_LABELS}")
  endif()
  if(T_RESOURCE_LOCK)
    list(APPEND _props RESOURCE_LOCK ${T_RESOURCE_LOCK})
  endif()
  gtest_discover_tests(${T_NAME} DISCOVERY_TIMEOUT 60 PROPERTIES ${_props})
endfunction()

file(GLOB_RECURSE _test_lists CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/CMakeLists.txt)
foreach(_f ${_test_lists})
  get_filename_component(_d ${_f} DIRECTORY)
  add_subdirectory(${_d})
endforeach()
