#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <dds/dds.h>
#include <nlohmann/json.hpp>

namespace vertiplan::service::dds {

// One request as it came off the wire.
struct DdsRequest {
  std::string request_id;
  std::string site_id;
  std::string client_id;
  std::string mission_kind;
  std::string body_json;
  int32_t priority = 0;
  int64_t deadline_ns = 0;  // absolute, Unix epoch; 0: none
};

// The service side of the transport: admission and the job store. Submit is
// called on the waitset thread and must not block on a solve.
class DdsIntake {
 public:
  virtual ~DdsIntake() = default;
  // Returns a response to publish at once (rejection, input error, or the
  // known result of a repeated request id), or nullopt when the request was
  // queued; its result comes later through DdsTransport::PublishResult.
  virtual std::optional<nlohmann::json> Submit(const DdsRequest& request) = 0;
};

struct DdsOptions {
  std::string instance_id = "vertiplan";
  std::string version;
  // Sites this instance serves (partitions vp/<site>); empty: all (vp/*).
  std::vector<std::string> sites;
  int workers = 0;
  std::chrono::milliseconds request_lifespan{std::chrono::seconds(60)};
  std::chrono::milliseconds result_lifespan{std::chrono::seconds(120)};
  // Result instances are unregistered this long after publication, which
  // bounds the writer's history; late joiners get results until then.
  std::chrono::milliseconds unregister_after{std::chrono::seconds(60)};
  std::chrono::milliseconds status_period{std::chrono::seconds(1)};

  std::string Validate() const;
};

// Cyclone DDS transport: one ingress thread on a waitset that takes
// requests and hands them to the intake; result and status writers are
// thread-safe and called from workers.
class DdsTransport {
 public:
  // Fails (nullptr, *error set) without a loopback-only CYCLONEDDS_URI or
  // when DDS entities cannot be created.
  static std::unique_ptr<DdsTransport> Create(const DdsOptions& options,
                                              DdsIntake* intake,
                                              std::string* error);
  ~DdsTransport();
  DdsTransport(const DdsTransport&) = delete;
  DdsTransport& operator=(const DdsTransport&) = delete;

  void Start();
  // Stops intake, unregisters every result instance and the service status,
  // and deletes the participant. Idempotent.
  void Stop();
  // Draining: requests are no longer admitted (and not answered, so that
  // another replica may); results of admitted jobs are still published.
  void StopIntake();

  void PublishResult(const std::string& request_id, const std::string& site_id,
                     const nlohmann::json& response);
  void PublishStatus(const std::string& request_id, const std::string& site_id,
                     const std::string& state, int iteration, double objective);
  // Queue depth and readiness for the ServiceStatus heartbeat.
  void SetServiceState(int queue_depth, bool ready);

  int matched_request_writers() const;
  int matched_result_readers() const;
  int64_t requests_taken() const { return requests_taken_.load(); }
  // Requests taken while draining and left for another replica.
  int64_t requests_dropped() const { return requests_dropped_.load(); }

 private:
  DdsTransport(const DdsOptions& options, DdsIntake* intake);
  bool Init(std::string* error);
  void Run();
  void TakeRequests();
  void Housekeeping(std::chrono::steady_clock::time_point now);
  void WriteServiceStatus();
  struct SiteWriters {
    dds_entity_t publisher = 0;
    dds_entity_t result_writer = 0;
    dds_entity_t status_writer = 0;
  };
  SiteWriters* WritersFor(const std::string& site_id);

  DdsOptions options_;
  DdsIntake* intake_;
  dds_entity_t participant_ = 0;
  dds_entity_t request_topic_ = 0, result_topic_ = 0, status_topic_ = 0,
               service_topic_ = 0;
  dds_entity_t request_reader_ = 0, read_condition_ = 0, guard_ = 0,
               waitset_ = 0;
  dds_entity_t service_writer_ = 0;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> intake_open_{true};
  std::atomic<int64_t> requests_taken_{0};
  std::atomic<int64_t> requests_dropped_{0};
  std::atomic<int> queue_depth_{0};
  std::atomic<bool> ready_{false};

  mutable std::mutex mu_;  // guards writers_ and published_
  std::map<std::string, SiteWriters> writers_;
  struct Published {
    std::chrono::steady_clock::time_point at;
    dds_entity_t writer;
    std::string request_id;
  };
  std::deque<Published> published_;
  bool stopped_ = false;
};

}  // namespace vertiplan::service::dds
