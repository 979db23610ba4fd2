# Request/response types, codec, validation, problem building. No sockets.
vertiplan_glob_sources(API_SOURCES ${CMAKE_CURRENT_SOURCE_DIR})
add_library(vertiplan_api STATIC ${API_SOURCES})
target_link_libraries(vertiplan_api
  PUBLIC vertiplan_solver nlohmann_json::nlohmann_json)
