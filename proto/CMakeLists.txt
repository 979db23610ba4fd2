# Wire contracts. DDS types are generated from proto/dds/*.idl by idlc
# (Debian package cyclonedds-tools) into the build directory, and compiled once
# into vertiplan_dds_types, which the service and the DDS client link.
idlc_generate(TARGET vertiplan_proto_dds
  FILES ${CMAKE_CURRENT_SOURCE_DIR}/dds/vertiplan_dds.idl
  WARNINGS no-implicit-extensibility)
set_source_files_properties(${CMAKE_CURRENT_BINARY_DIR}/vertiplan_dds.c
  PROPERTIES GENERATED TRUE)
add_library(vertiplan_dds_types STATIC ${CMAKE_CURRENT_BINARY_DIR}/vertiplan_dds.c
  ${CMAKE_CURRENT_SOURCE_DIR}/dds/qos.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/dds/loopback_config.cc)
add_dependencies(vertiplan_dds_types vertiplan_proto_dds_generate)
target_include_directories(vertiplan_dds_types PUBLIC ${CMAKE_CURRENT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
target_link_libraries(vertiplan_dds_types PUBLIC CycloneDDS::ddsc)
