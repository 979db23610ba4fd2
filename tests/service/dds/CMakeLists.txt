vertiplan_add_gtest(NAME dds_unit_test
  SOURCES loopback_config_test.cc result_sample_test.cc
  LIBS vertiplan_service)
vertiplan_add_gtest(NAME dds_transport_test
  SOURCES dds_transport_test.cc
  LIBS vertiplan_service
  TIMEOUT 120)
add_dependencies(dds_transport_test vertiplan-dds)
