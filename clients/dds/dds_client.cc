#include "clients/dds/dds_client.h"

#include <dds/dds.h>

#include <cstdlib>
#include <cstring>
#include <random>
#include <thread>

#include "proto/dds/qos.h"
#include "proto/dds/wire.h"
#include "vertiplan_dds.h"

namespace vertiplan::clients::dds {
namespace pdds = ::vertiplan::proto::dds;
using ::vertiplan::proto::dds::CheckLoopbackConfig;
using ::vertiplan::proto::dds::CopyBounded;

namespace {

DdsClient::Result ToResult(const vertiplan_dds_PlanResult& s) {
  DdsClient::Result r;
  r.status_code = s.status_code;
  r.status = s.status;
  r.response = nlohmann::json::parse(s.response_json ? s.response_json : "",
                                     nullptr, false);
  if (r.response.is_discarded()) {
    r.response = {{"request_id", s.request_id},
                  {"status", s.status},
                  {"message", s.message}};
  }
  return r;
}

// Readers of results in one site's partition; transient-local, so results
// published before we joined are delivered too.
dds_entity_t ResultReader(dds_entity_t participant, const std::string& site) {
  pdds::Qos res_qos = pdds::ResultQos(DDS_SECS(120));
  dds_entity_t topic =
      dds_create_topic(participant, &vertiplan_dds_PlanResult_desc,
                       pdds::kResultTopic, res_qos.get(), nullptr);
  pdds::Qos part = pdds::PartitionQos({pdds::SitePartition(site)});
  dds_entity_t sub = dds_create_subscriber(participant, part.get(), nullptr);
  if (topic < 0 || sub < 0) return -1;
  return dds_create_reader(sub, topic, res_qos.get(), nullptr);
}

}  // namespace

std::string NewRequestId() {
  std::random_device rd;
  std::mt19937_64 gen((static_cast<uint64_t>(rd()) << 32) ^ rd());
  uint64_t a = gen(), b = gen();
  a = (a & 0xFFFFFFFFFFFF0FFFULL) | 0x0000000000004000ULL;  // version 4
  b = (b & 0x3FFFFFFFFFFFFFFFULL) | 0x8000000000000000ULL;  // variant 10
  char buf[37];
  std::snprintf(
      buf, sizeof buf, "%08x-%04x-%04x-%04x-%012llx",
      static_cast<unsigned>(a >> 32), static_cast<unsigned>((a >> 16) & 0xFFFF),
      static_cast<unsigned>(a & 0xFFFF), static_cast<unsigned>(b >> 48),
      static_cast<unsigned long long>(b & 0xFFFFFFFFFFFFULL));
  return buf;
}

std::optional<DdsClient> DdsClient::Create(std::string* error) {
  std::string refused = CheckLoopbackConfig(std::getenv("CYCLONEDDS_URI"));
  if (!refused.empty()) {
    *error = refused;
    return std::nullopt;
  }
  DdsClient c;
  c.participant_ = dds_create_participant(DDS_DOMAIN_DEFAULT, nullptr, nullptr);
  if (c.participant_ < 0) {
    *error = std::string("dds_create_participant: ") +
             dds_strretcode(c.participant_);
    return std::nullopt;
  }
  return c;
}

DdsClient::DdsClient(DdsClient&& other) noexcept
    : participant_(other.participant_) {
  other.participant_ = 0;
}

DdsClient::~DdsClient() {
  if (participant_ > 0) dds_delete(participant_);
}

std::optional<DdsClient::Result> DdsClient::Request(
    nlohmann::json body, std::chrono::milliseconds timeout,
    const std::string& client_id, std::string* error) {
  using Clock = std::chrono::steady_clock;
  const auto until = Clock::now() + timeout;
  if (!body.is_object()) {
    *error = "request body must be a JSON object";
    return std::nullopt;
  }
  if (!body.contains("request_id") || !body["request_id"].is_string()) {
    body["request_id"] = NewRequestId();
  }
  const std::string request_id = body["request_id"].get<std::string>();
  const std::string site =
      body.contains("site_id") && body["site_id"].is_string()
          ? body["site_id"].get<std::string>()
          : std::string("unknown");
  std::string kind;
  if (body.contains("mission") && body["mission"].is_object() &&
      body["mission"].contains("kind") && body["mission"]["kind"].is_string()) {
    kind = body["mission"]["kind"].get<std::string>();
  }

  dds_entity_t reader = ResultReader(participant_, site);
  pdds::Qos req_qos =
      pdds::RequestQos(static_cast<int64_t>(timeout.count()) * 1000000);
  dds_entity_t topic =
      dds_create_topic(participant_, &vertiplan_dds_PlanRequest_desc,
                       pdds::kRequestTopic, req_qos.get(), nullptr);
  pdds::Qos part = pdds::PartitionQos({pdds::SitePartition(site)});
  dds_entity_t pub = dds_create_publisher(participant_, part.get(), nullptr);
  dds_entity_t writer =
      pub < 0 ? pub : dds_create_writer(pub, topic, req_qos.get(), nullptr);
  if (reader < 0 || topic < 0 || writer < 0) {
    *error = "cannot create DDS entities";
    return std::nullopt;
  }
  // Wait for a service to match before the first write; otherwise the
  // volatile request is lost.
  for (;;) {
    dds_publication_matched_status_t st{};
    dds_get_publication_matched_status(writer, &st);
    if (st.current_count > 0) break;
    if (Clock::now() >= until) {
      *error = "no vertiplan service serves site '" + site + "' (no match)";
      return std::nullopt;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  // Give the reliable reader side a moment to complete the handshake.
  std::this_thread::sleep_for(std::chrono::milliseconds(50));

  std::string body_text = body.dump();
  vertiplan_dds_PlanRequest req{};
  CopyBounded(req.request_id, request_id);
  CopyBounded(req.site_id, site);
  CopyBounded(req.client_id, client_id);
  CopyBounded(req.mission_kind, kind);
  req.priority =
      body.contains("priority") && body["priority"].is_number_integer()
          ? body["priority"].get<int32_t>()
          : 0;
  req.deadline_ns = 0;
  req.body_json = body_text.data();
  dds_return_t rc = dds_write(writer, &req);
  if (rc != DDS_RETCODE_OK) {
    *error = std::string("dds_write: ") + dds_strretcode(rc);
    return std::nullopt;
  }

  void* samples[8] = {nullptr};
  dds_sample_info_t infos[8];
  while (Clock::now() < until) {
    dds_return_t n = dds_take(reader, samples, infos, 8, 8);
    for (int i = 0; i < n; ++i) {
      const auto* s = static_cast<const vertiplan_dds_PlanResult*>(samples[i]);
      if (infos[i].valid_data && request_id == s->request_id) {
        Result r = ToResult(*s);
        dds_return_loan(reader, samples, n);
        return r;
      }
    }
    if (n > 0) dds_return_loan(reader, samples, n);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  *error = "no result for request '" + request_id + "' within the timeout";
  return std::nullopt;
}

int DdsClient::Watch(const std::string& site_id,
                     std::chrono::milliseconds timeout,
                     const std::function<bool(const Result&)>& on_result) {
  using Clock = std::chrono::steady_clock;
  const auto until = Clock::now() + timeout;
  dds_entity_t reader = ResultReader(participant_, site_id);
  if (reader < 0) return -1;
  int seen = 0;
  void* samples[8] = {nullptr};
  dds_sample_info_t infos[8];
  while (Clock::now() < until) {
    dds_return_t n = dds_take(reader, samples, infos, 8, 8);
    bool go_on = true;
    for (int i = 0; i < n && go_on; ++i) {
      if (!infos[i].valid_data) continue;
      ++seen;
      go_on = on_result(
          ToResult(*static_cast<const vertiplan_dds_PlanResult*>(samples[i])));
    }
    if (n > 0) dds_return_loan(reader, samples, n);
    if (!go_on) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return seen;
}

}  // namespace vertiplan::clients::dds
