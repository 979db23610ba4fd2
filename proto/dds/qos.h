#pragma once

#include <dds/dds.h>

#include <memory>
#include <string>
#include <vector>

namespace vertiplan::proto::dds {

// Owning handle for a dds_qos_t.
struct QosDeleter {
  void operator()(dds_qos_t* q) const { dds_delete_qos(q); }
};
using Qos = std::unique_ptr<dds_qos_t, QosDeleter>;

// Topic and entity QoS (service conventions, DDS table).
// Requests: reliable, volatile (a restarted server must not replay stale
// requests), keep-last 1 per request id, lifespan.
Qos RequestQos(int64_t lifespan_ns);
// Results: reliable, transient-local so late-joining fleet managers get
// recent results, keep-last 1 per request id, lifespan; writers also
// unregister instances after a while to keep memory bounded.
Qos ResultQos(int64_t lifespan_ns);
// Progress: reliable, volatile, keep-last 1 per request id.
Qos StatusQos();
// Service heartbeat: transient-local, deadline and automatic liveliness.
Qos ServiceStatusQos(int64_t deadline_ns, int64_t lease_ns);
// A publisher/subscriber in the given partitions.
Qos PartitionQos(const std::vector<std::string>& partitions);

// Partition of a site: "vp/<site_id>"; "vp/*" matches every site.
std::string SitePartition(const std::string& site_id);
inline constexpr const char* kServicePartition = "vp";

inline constexpr const char* kRequestTopic = "vertiplan/PlanRequest";
inline constexpr const char* kResultTopic = "vertiplan/PlanResult";
inline constexpr const char* kStatusTopic = "vertiplan/PlanStatus";
inline constexpr const char* kServiceStatusTopic = "vertiplan/ServiceStatus";

}  // namespace vertiplan::proto::dds
