#include "proto/dds/qos.h"

namespace vertiplan::proto::dds {

Qos RequestQos(int64_t lifespan_ns) {
  Qos q(dds_create_qos());
  dds_qset_reliability(q.get(), DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_durability(q.get(), DDS_DURABILITY_VOLATILE);
  dds_qset_history(q.get(), DDS_HISTORY_KEEP_LAST, 1);
  dds_qset_lifespan(q.get(), lifespan_ns);
  return q;
}

Qos ResultQos(int64_t lifespan_ns) {
  Qos q(dds_create_qos());
  dds_qset_reliability(q.get(), DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_durability(q.get(), DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_history(q.get(), DDS_HISTORY_KEEP_LAST, 1);
  dds_qset_lifespan(q.get(), lifespan_ns);
  // Unregistering must not dispose: a late joiner should still be able to
  // read a result until its lifespan ends.
  dds_qset_writer_data_lifecycle(q.get(), false);
  return q;
}

Qos StatusQos() {
  Qos q(dds_create_qos());
  dds_qset_reliability(q.get(), DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_durability(q.get(), DDS_DURABILITY_VOLATILE);
  dds_qset_history(q.get(), DDS_HISTORY_KEEP_LAST, 1);
  dds_qset_lifespan(q.get(), DDS_SECS(30));
  return q;
}

Qos ServiceStatusQos(int64_t deadline_ns, int64_t lease_ns) {
  Qos q(dds_create_qos());
  dds_qset_reliability(q.get(), DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_durability(q.get(), DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_history(q.get(), DDS_HISTORY_KEEP_LAST, 1);
  dds_qset_deadline(q.get(), deadline_ns);
  dds_qset_liveliness(q.get(), DDS_LIVELINESS_AUTOMATIC, lease_ns);
  return q;
}

Qos PartitionQos(const std::vector<std::string>& partitions) {
  Qos q(dds_create_qos());
  std::vector<const char*> names;
  names.reserve(partitions.size());
  for (const auto& p : partitions) names.push_back(p.c_str());
  dds_qset_partition(q.get(), static_cast<uint32_t>(names.size()),
                     names.data());
  return q;
}

std::string SitePartition(const std::string& site_id) {
  return "vp/" + site_id;
}

}  // namespace vertiplan::proto::dds
