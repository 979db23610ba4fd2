# vertiplan_client: the C++ client library for the HTTP API (v1). It needs
# only nlohmann-json and cpp-httplib, not the engine.
file(GLOB _client_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(vertiplan_client STATIC ${_client_srcs})
target_link_libraries(vertiplan_client
  PUBLIC nlohmann_json::nlohmann_json
  PRIVATE vertiplan_options PkgConfig::HTTPLIB)
target_include_directories(vertiplan_client PUBLIC ${PROJECT_SOURCE_DIR})
