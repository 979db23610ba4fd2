#include "service/dds/dds_transport.h"

#include <cstdlib>
#include <cstring>

#include "proto/dds/qos.h"
#include "proto/dds/wire.h"
#include "service/dds/result_sample.h"
#include "vertiplan_dds.h"

namespace vertiplan::service::dds {
using ::vertiplan::proto::dds::kRequestTopic;
using ::vertiplan::proto::dds::kResultTopic;
using ::vertiplan::proto::dds::kServicePartition;
using ::vertiplan::proto::dds::kServiceStatusTopic;
using ::vertiplan::proto::dds::kStatusTopic;
using ::vertiplan::proto::dds::PartitionQos;
using ::vertiplan::proto::dds::Qos;
using ::vertiplan::proto::dds::RequestQos;
using ::vertiplan::proto::dds::ResultQos;
using ::vertiplan::proto::dds::ServiceStatusQos;
using ::vertiplan::proto::dds::SitePartition;
using ::vertiplan::proto::dds::StatusQos;

using ::vertiplan::proto::dds::CheckLoopbackConfig;
using ::vertiplan::proto::dds::CopyBounded;

namespace {

constexpr int kMaxTake = 16;

std::string DdsError(const char* what, dds_return_t rc) {
  return std::string(what) + ": " + dds_strretcode(rc);
}

int64_t Nanos(std::chrono::milliseconds ms) {
  return static_cast<int64_t>(ms.count()) * 1000000;
}

}  // namespace

std::string DdsOptions::Validate() const {
  if (instance_id.empty() || instance_id.size() > 64) {
    return "dds.instance_id: must be 1..64 characters";
  }
  for (const auto& s : sites) {
    if (s.empty() || s.size() > 64 ||
        s.find_first_of("*?[]/") != std::string::npos) {
      return "dds.sites: '" + s +
             "' must be 1..64 characters without * ? [ ] /";
    }
  }
  if (request_lifespan.count() <= 0) return "dds.request_lifespan: must be > 0";
  if (result_lifespan.count() <= 0) return "dds.result_lifespan: must be > 0";
  if (unregister_after.count() <= 0) return "dds.unregister_after: must be > 0";
  if (status_period.count() <= 0) return "dds.status_period: must be > 0";
  return "";
}

DdsTransport::DdsTransport(const DdsOptions& options, DdsIntake* intake)
    : options_(options), intake_(intake) {}

std::unique_ptr<DdsTransport> DdsTransport::Create(const DdsOptions& options,
                                                   DdsIntake* intake,
                                                   std::string* error) {
  std::string err = options.Validate();
  if (err.empty()) err = CheckLoopbackConfig(std::getenv("CYCLONEDDS_URI"));
  if (!err.empty()) {
    *error = err;
    return nullptr;
  }
  std::unique_ptr<DdsTransport> t(new DdsTransport(options, intake));
  if (!t->Init(error)) return nullptr;
  return t;
}

bool DdsTransport::Init(std::string* error) {
  participant_ = dds_create_participant(DDS_DOMAIN_DEFAULT, nullptr, nullptr);
  if (participant_ < 0) {
    *error = DdsError("dds_create_participant", participant_);
    participant_ = 0;
    return false;
  }
  Qos req_qos = RequestQos(Nanos(options_.request_lifespan));
  Qos res_qos = ResultQos(Nanos(options_.result_lifespan));
  Qos st_qos = StatusQos();
  Qos svc_qos =
      ServiceStatusQos(3 * Nanos(options_.status_period), DDS_SECS(10));
  request_topic_ =
      dds_create_topic(participant_, &vertiplan_dds_PlanRequest_desc,
                       kRequestTopic, req_qos.get(), nullptr);
  result_topic_ = dds_create_topic(participant_, &vertiplan_dds_PlanResult_desc,
                                   kResultTopic, res_qos.get(), nullptr);
  status_topic_ = dds_create_topic(participant_, &vertiplan_dds_PlanStatus_desc,
                                   kStatusTopic, st_qos.get(), nullptr);
  service_topic_ =
      dds_create_topic(participant_, &vertiplan_dds_ServiceStatus_desc,
                       kServiceStatusTopic, svc_qos.get(), nullptr);
  if (request_topic_ < 0 || result_topic_ < 0 || status_topic_ < 0 ||
      service_topic_ < 0) {
    *error = "dds_create_topic failed";
    return false;
  }
  std::vector<std::string> partitions;
  if (options_.sites.empty()) {
    partitions.push_back(SitePartition("*"));
  } else {
    for (const auto& s : options_.sites) partitions.push_back(SitePartition(s));
  }
  Qos sub_qos = PartitionQos(partitions);
  dds_entity_t sub =
      dds_create_subscriber(participant_, sub_qos.get(), nullptr);
  if (sub < 0) {
    *error = DdsError("dds_create_subscriber", sub);
    return false;
  }
  request_reader_ =
      dds_create_reader(sub, request_topic_, req_qos.get(), nullptr);
  if (request_reader_ < 0) {
    *error = DdsError("dds_create_reader", request_reader_);
    return false;
  }
  read_condition_ = dds_create_readcondition(request_reader_, DDS_ANY_STATE);
  guard_ = dds_create_guardcondition(participant_);
  waitset_ = dds_create_waitset(participant_);
  if (read_condition_ < 0 || guard_ < 0 || waitset_ < 0 ||
      dds_waitset_attach(waitset_, read_condition_, read_condition_) < 0 ||
      dds_waitset_attach(waitset_, guard_, guard_) < 0) {
    *error = "dds waitset setup failed";
    return false;
  }
  Qos svc_pub_qos = PartitionQos({kServicePartition});
  dds_entity_t svc_pub =
      dds_create_publisher(participant_, svc_pub_qos.get(), nullptr);
  service_writer_ =
      dds_create_writer(svc_pub, service_topic_, svc_qos.get(), nullptr);
  if (svc_pub < 0 || service_writer_ < 0) {
    *error = "dds service-status writer setup failed";
    return false;
  }
  return true;
}

DdsTransport::~DdsTransport() { Stop(); }

void DdsTransport::Start() {
  ready_ = true;
  WriteServiceStatus();
  thread_ = std::thread([this] { Run(); });
}

void DdsTransport::StopIntake() { intake_open_ = false; }

void DdsTransport::Stop() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (stopped_) return;
    stopped_ = true;
  }
  stop_ = true;
  intake_open_ = false;
  if (guard_ > 0) dds_set_guardcondition(guard_, true);
  if (thread_.joinable()) thread_.join();
  {
    std::lock_guard<std::mutex> lock(mu_);
    vertiplan_dds_PlanResult key{};
    key.response_json = const_cast<char*>("");
    for (const auto& p : published_) {
      CopyBounded(key.request_id, p.request_id);
      dds_unregister_instance(p.writer, &key);
    }
    published_.clear();
  }
  if (service_writer_ > 0) {
    vertiplan_dds_ServiceStatus s{};
    CopyBounded(s.instance_id, options_.instance_id);
    dds_unregister_instance(service_writer_, &s);
  }
  if (participant_ > 0) dds_delete(participant_);
  participant_ = 0;
}

void DdsTransport::Run() {
  auto next_status = std::chrono::steady_clock::now();
  while (!stop_) {
    dds_attach_t triggered[2];
    dds_waitset_wait(waitset_, triggered, 2, DDS_MSECS(100));
    if (stop_) break;
    TakeRequests();
    auto now = std::chrono::steady_clock::now();
    Housekeeping(now);
    if (now >= next_status) {
      WriteServiceStatus();
      next_status = now + options_.status_period;
    }
  }
}

void DdsTransport::TakeRequests() {
  void* samples[kMaxTake] = {nullptr};
  dds_sample_info_t infos[kMaxTake];
  for (;;) {
    dds_return_t n =
        dds_take(request_reader_, samples, infos, kMaxTake, kMaxTake);
    if (n <= 0) return;
    for (int i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      const auto* s = static_cast<const vertiplan_dds_PlanRequest*>(samples[i]);
      DdsRequest req;
      req.request_id = s->request_id;
      req.site_id = s->site_id;
      req.client_id = s->client_id;
      req.mission_kind = s->mission_kind;
      req.body_json = s->body_json ? s->body_json : "";
      req.priority = s->priority;
      req.deadline_ns = s->deadline_ns;
      ++requests_taken_;
      // A draining instance stays silent rather than answering "draining":
      // another replica serving the site may answer, and a client takes the
      // first result it sees for its id.
      if (!intake_open_) {
        ++requests_dropped_;
        continue;
      }
      std::optional<nlohmann::json> now = intake_->Submit(req);
      if (now) PublishResult(req.request_id, req.site_id, *now);
    }
    dds_return_loan(request_reader_, samples, n);
    if (n < kMaxTake) return;
  }
}

void DdsTransport::Housekeeping(std::chrono::steady_clock::time_point now) {
  std::lock_guard<std::mutex> lock(mu_);
  vertiplan_dds_PlanResult key{};
  key.response_json = const_cast<char*>("");
  while (!published_.empty() &&
         now - published_.front().at >= options_.unregister_after) {
    CopyBounded(key.request_id, published_.front().request_id);
    dds_unregister_instance(published_.front().writer, &key);
    published_.pop_front();
  }
}

DdsTransport::SiteWriters* DdsTransport::WritersFor(const std::string& site) {
  auto it = writers_.find(site);
  if (it != writers_.end()) return &it->second;
  SiteWriters w;
  Qos pub_qos = PartitionQos({SitePartition(site)});
  w.publisher = dds_create_publisher(participant_, pub_qos.get(), nullptr);
  if (w.publisher < 0) return nullptr;
  Qos res_qos = ResultQos(Nanos(options_.result_lifespan));
  Qos st_qos = StatusQos();
  w.result_writer =
      dds_create_writer(w.publisher, result_topic_, res_qos.get(), nullptr);
  w.status_writer =
      dds_create_writer(w.publisher, status_topic_, st_qos.get(), nullptr);
  if (w.result_writer < 0 || w.status_writer < 0) return nullptr;
  return &writers_.emplace(site, w).first->second;
}

void DdsTransport::PublishResult(const std::string& request_id,
                                 const std::string& site_id,
                                 const nlohmann::json& response) {
  ResultSample sample(request_id, site_id, response);
  std::lock_guard<std::mutex> lock(mu_);
  if (stopped_ || participant_ <= 0) return;
  SiteWriters* w = WritersFor(site_id.empty() ? "unknown" : site_id);
  if (w == nullptr) return;
  if (dds_write(w->result_writer, sample.get()) == DDS_RETCODE_OK) {
    published_.push_back(
        {std::chrono::steady_clock::now(), w->result_writer, request_id});
  }
}

void DdsTransport::PublishStatus(const std::string& request_id,
                                 const std::string& site_id,
                                 const std::string& state, int iteration,
                                 double objective) {
  vertiplan_dds_PlanStatus s{};
  CopyBounded(s.request_id, request_id);
  CopyBounded(s.state, state);
  s.iteration = iteration;
  s.objective = objective;
  std::lock_guard<std::mutex> lock(mu_);
  if (stopped_ || participant_ <= 0) return;
  SiteWriters* w = WritersFor(site_id.empty() ? "unknown" : site_id);
  if (w != nullptr) dds_write(w->status_writer, &s);
}

void DdsTransport::SetServiceState(int queue_depth, bool ready) {
  queue_depth_ = queue_depth;
  ready_ = ready;
}

void DdsTransport::WriteServiceStatus() {
  vertiplan_dds_ServiceStatus s{};
  CopyBounded(s.instance_id, options_.instance_id);
  CopyBounded(s.version, options_.version);
  s.queue_depth = queue_depth_;
  s.workers = options_.workers;
  s.ready = ready_ && intake_open_;
  using Name = char[65];
  std::vector<Name> names(options_.sites.size());
  for (size_t i = 0; i < names.size(); ++i) {
    CopyBounded(names[i], options_.sites[i]);
  }
  s.sites._maximum = static_cast<uint32_t>(names.size());
  s.sites._length = static_cast<uint32_t>(names.size());
  s.sites._buffer = names.empty() ? nullptr : names.data();
  s.sites._release = false;
  dds_write(service_writer_, &s);
}

int DdsTransport::matched_request_writers() const {
  dds_subscription_matched_status_t st{};
  if (request_reader_ <= 0 ||
      dds_get_subscription_matched_status(request_reader_, &st) < 0) {
    return 0;
  }
  return static_cast<int>(st.current_count);
}

int DdsTransport::matched_result_readers() const {
  std::lock_guard<std::mutex> lock(mu_);
  int total = 0;
  for (const auto& [site, w] : writers_) {
    dds_publication_matched_status_t st{};
    if (dds_get_publication_matched_status(w.result_writer, &st) >= 0) {
      total += static_cast<int>(st.current_count);
    }
  }
  return total;
}

}  // namespace vertiplan::service::dds
