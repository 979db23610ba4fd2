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
if(NOT VERTIPLAN_DEP_PROMETHEUS)
  # Debian's prometheus-cpp CMake package has no version file; its .pc does.
  pkg_get_variable(_prom_version prometheus-cpp-core version)
  if(NOT _prom_version)
    execute_process(COMMAND ${PKG_CONFIG_EXECUTABLE} --modversion prometheus-cpp-core
      OUTPUT_VARIABLE _prom_version OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  endif()
  set(VERTIPLAN_DEP_PROMETHEUS "${_prom_version}")
endif()
set(VERTIPLAN_DEP_CYCLONEDDS "${CycloneDDS_VERSION}")
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/build_info.h.in
  ${PROJECT_BINARY_DIR}/generated/service/build_info.h @ONLY)

# The OpenAPI document, embedded so GET /v1/openapi.json needs no file at run
# time. Re-generated whenever the document changes.
set(VERTIPLAN_OPENAPI_FILE ${PROJECT_SOURCE_DIR}/proto/openapi/vertiplan.v1.json)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${VERTIPLAN_OPENAPI_FILE})
file(READ ${VERTIPLAN_OPENAPI_FILE} VERTIPLAN_OPENAPI_JSON)
string(FIND "${VERTIPLAN_OPENAPI_JSON}" ")vpopenapi\"" _bad_delim)
if(NOT _bad_delim EQUAL -1)
  message(FATAL_ERROR "proto/openapi/vertiplan.v1.json contains the raw-string delimiter")
endif()
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/openapi_document.h.in
  ${PROJECT_BINARY_DIR}/generated/service/openapi_document.h @ONLY)

add_library(vertiplan_service STATIC ${SERVICE_SOURCES})
target_link_libraries(vertiplan_service
  PUBLIC vertiplan_api spdlog::spdlog fmt::fmt prometheus-cpp::core
         PkgConfig::HTTPLIB CycloneDDS::ddsc CLI11::CLI11 Threads::Threads)

file(GLOB APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/app/*.cc)
add_executable(vertiplan ${APP_SOURCES})
target_link_libraries(vertiplan PRIVATE vertiplan_service CLI11::CLI11)
