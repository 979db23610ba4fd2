# vertiplan-dds: the fleet-manager client over Cyclone DDS.
add_executable(vertiplan-dds vertiplan_dds_client.cc dds_client.cc)
target_link_libraries(vertiplan-dds PRIVATE vertiplan_options vertiplan_dds_types
  nlohmann_json::nlohmann_json CLI11::CLI11)
