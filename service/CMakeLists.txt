# The daemon: config, lifecycle, transports, scheduler, job store, metrics, logs.
file(GLOB_RECURSE SERVICE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
list(FILTER SERVICE_SOURCES EXCLUDE REGEX "/service/app/")

# Build facts served by GET /v1/version.
execute_process(COMMAND git rev-parse --short=12 HEAD
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  OUTPUT_VARIABLE VERTIPLAN_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE
  ERROR_QUIET)
if(NOT VERTIPLAN_GIT_COMMIT)
  set(VERTIPLAN_GIT_COMMIT "unknown")
endif()
set(VERTIPLAN_DEP_EIGEN "${Eigen3_VERSION}")
set(VERTIPLAN_DEP_IPOPT "${IPOPT_VERSION}")
set(VERTIPLAN_DEP_HTTPLIB "${HTTPLIB_VERSION}")
set(VERTIPLAN_DEP_NLOHMANN "${nlohmann_json_VERSION}")
set(VERTIPLAN_DEP_SPDLOG "${spdlog_VERSION}")
set(VERTIPLAN_DEP_PROMETHEUS "${prometheus-cpp_VERSION}")
set(VERTIPLAN_DEP_CYCLONEDDS "${CycloneDDS_VERSION}")
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/build_info.h.in
  ${PROJECT_BINARY_DIR}/generated/service/build_info.h @ONLY)

add_library(vertiplan_service STATIC ${SERVICE_SOURCES})
target_link_libraries(vertiplan_service
  PUBLIC vertiplan_api spdlog::spdlog fmt::fmt prometheus-cpp::core
         PkgConfig::HTTPLIB CycloneDDS::ddsc vertiplan_dds_types Threads::Threads)

file(GLOB APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/app/*.cc)
add_executable(vertiplan ${APP_SOURCES})
target_link_libraries(vertiplan PRIVATE vertiplan_service CLI11::CLI11)
