vertiplan_add_gtest(NAME dds_unit_test
  SOURCES loopback_config_test.cc result_sample_test.cc
  LIBS vertiplan_service)
# The transport, the daemon and the client as separate processes on loopback.
vertiplan_add_gtest(NAME dds_transport_test
  SOURCES dds_transport_test.cc LIBS vertiplan_service TIMEOUT 120)
vertiplan_add_gtest(NAME dds_daemon_test
  SOURCES dds_daemon_test.cc LIBS vertiplan_service TIMEOUT 300)
vertiplan_add_gtest(NAME dds_daemon_queue_test
  SOURCES dds_daemon_queue_test.cc LIBS vertiplan_service TIMEOUT 120)
foreach(t dds_transport_test dds_daemon_test dds_daemon_queue_test)
  add_dependencies(${t} vertiplan-dds vertiplan)
endforeach()
