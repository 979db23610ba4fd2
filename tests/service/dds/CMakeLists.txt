# Every DDS test shares one DDS domain on loopback; RESOURCE_LOCK keeps them
# from running at the same time (an all-sites daemon of one test would take
# another test's requests).
vertiplan_add_gtest(NAME dds_unit_test
  SOURCES loopback_config_test.cc result_sample_test.cc
  LIBS vertiplan_service)
# The transport, the daemon and the client as separate processes on loopback.
vertiplan_add_gtest(NAME dds_transport_test
  SOURCES dds_transport_test.cc LIBS vertiplan_service TIMEOUT 120
  RESOURCE_LOCK dds_domain)
vertiplan_add_gtest(NAME dds_daemon_test
  SOURCES dds_daemon_test.cc LIBS vertiplan_service TIMEOUT 300
  RESOURCE_LOCK dds_domain)
vertiplan_add_gtest(NAME dds_daemon_queue_test
  SOURCES dds_daemon_queue_test.cc LIBS vertiplan_service TIMEOUT 120
  RESOURCE_LOCK dds_domain)
foreach(t dds_transport_test dds_daemon_test dds_daemon_queue_test)
  add_dependencies(${t} vertiplan-dds vertiplan)
endforeach()
