#pragma once

#include <atomic>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "service/config.h"
#include "service/dds/dds_transport.h"
#include "service/job.h"
#include "service/service_context.h"

namespace vertiplan::service {

// Joins the DDS transport to the daemon: requests go through the same
// admission, job store and scheduler as HTTP; results of DDS-requested jobs
// are published when the scheduler finishes them; a heartbeat publishes
// ServiceStatus and the progress of running DDS jobs.
class DdsBridge : public dds::DdsIntake {
 public:
  explicit DdsBridge(ServiceContext* ctx);
  ~DdsBridge() override;

  // Creates the transport (refused without a loopback-only CYCLONEDDS_URI)
  // and starts ingress. "" or why not.
  std::string Start(const ServiceConfig& config, const std::string& version);
  // Draining: new requests are left unanswered (another replica may serve
  // them); results of admitted jobs still flow.
  void StopIntake();
  // Unregisters everything and leaves the DDS domain. Idempotent.
  void Stop();

  // Scheduler finish observer.
  void OnJobFinished(const std::shared_ptr<Job>& job);

  std::optional<nlohmann::json> Submit(const dds::DdsRequest& request) override;

 private:
  void Heartbeat();
  static nlohmann::json ResponseOf(const Job& job);

  ServiceContext* ctx_;
  std::unique_ptr<dds::DdsTransport> transport_;
  std::thread heartbeat_;
  std::atomic<bool> stop_{false};
  std::mutex mu_;
  // DDS-requested jobs not yet answered: id -> (job, site partition).
  std::map<std::string, std::pair<std::shared_ptr<Job>, std::string>> waiting_;
};

}  // namespace vertiplan::service
