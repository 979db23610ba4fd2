#include "clients/cpp/plan_client.h"

#include <httplib.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <thread>

namespace vertiplan::client {

using nlohmann::json;

namespace {

ClientError TransportError(const httplib::Result& r, const std::string& url) {
  return LocalError("transport", "cannot reach " + url + ": " +
                                     httplib::to_string(r.error()));
}

std::string PathEscape(const std::string& s) {
  static const char* kHex = "0123456789ABCDEF";
  std::string out;
  for (unsigned char c : s) {
    if (std::isalnum(c) || c == '-' || c == '_' || c == '.' || c == '~') {
      out += static_cast<char>(c);
    } else {
      out += '%';
      out += kHex[c >> 4];
      out += kHex[c & 15];
    }
  }
  return out;
}

}  // namespace

Client::Client(ClientOptions options) : options_(std::move(options)) {
  options_error_ = options_.Validate();
  if (!options_error_.empty()) return;
  std::string base = options_.url;
  if (!base.empty() && base.back() == '/') base.pop_back();
  http_ = std::make_unique<httplib::Client>(base);
  http_->set_connection_timeout(options_.connect_timeout_s, 0);
  http_->set_read_timeout(options_.read_timeout_s, 0);
  http_->set_write_timeout(options_.read_timeout_s, 0);
  http_->set_keep_alive(true);
  http_->set_default_headers(
      {{"User-Agent", options_.user_agent}, {"Accept", "application/json"}});
}

Client::~Client() = default;

Outcome<Job> Client::JobFrom(int status, const std::string& body,
                             const std::string& retry_after) {
  if (status >= 400) {
    return Outcome<Job>::Fail(ErrorFromResponse(status, body, retry_after));
  }
  const json j = json::parse(body, nullptr, false);
  std::string why;
  auto job = ParseJob(j, &why);
  if (!job) {
    return Outcome<Job>::Fail(LocalError(
        "bad_response", "HTTP " + std::to_string(status) + ": " + why));
  }
  return Outcome<Job>::Ok(std::move(*job));
}

Outcome<Submission> Client::Submit(const json& request, int wait_s) {
  using O = Outcome<Submission>;
  if (!http_) return O::Fail(LocalError("invalid_argument", options_error_));
  if (wait_s < 0) {
    return O::Fail(LocalError("invalid_argument", "wait_s: must be >= 0"));
  }
  httplib::Headers headers;
  if (wait_s > 0) {
    headers.emplace("Prefer", "wait=" + std::to_string(wait_s));
    // The daemon holds the answer up to wait_s: read at least that long.
    http_->set_read_timeout(options_.read_timeout_s + wait_s, 0);
  }
  auto r =
      http_->Post("/v1/plans", headers, request.dump(), "application/json");
  http_->set_read_timeout(options_.read_timeout_s, 0);
  if (!r) return O::Fail(TransportError(r, options_.url));
  auto job = JobFrom(r->status, r->body, r->get_header_value("Retry-After"));
  if (!job.ok()) return O::Fail(job.error);
  Submission s;
  s.job = std::move(*job.value);
  s.http_status = r->status;
  s.location = r->get_header_value("Location");
  return O::Ok(std::move(s));
}

Outcome<Job> Client::Get(const std::string& id) {
  if (!http_)
    return Outcome<Job>::Fail(LocalError("invalid_argument", options_error_));
  auto r = http_->Get("/v1/plans/" + PathEscape(id));
  if (!r) return Outcome<Job>::Fail(TransportError(r, options_.url));
  return JobFrom(r->status, r->body, r->get_header_value("Retry-After"));
}

Outcome<Job> Client::Cancel(const std::string& id) {
  if (!http_)
    return Outcome<Job>::Fail(LocalError("invalid_argument", options_error_));
  auto r = http_->Delete("/v1/plans/" + PathEscape(id));
  if (!r) return Outcome<Job>::Fail(TransportError(r, options_.url));
  if (r->status < 400 && r->body.empty()) return Get(id);
  return JobFrom(r->status, r->body, r->get_header_value("Retry-After"));
}

Outcome<std::vector<Job>> Client::List(const std::string& site,
                                       const std::string& state) {
  using O = Outcome<std::vector<Job>>;
  if (!http_) return O::Fail(LocalError("invalid_argument", options_error_));
  std::string path = "/v1/plans";
  std::string sep = "?";
  if (!site.empty()) {
    path += sep + "site=" + PathEscape(site);
    sep = "&";
  }
  if (!state.empty()) path += sep + "state=" + PathEscape(state);
  auto r = http_->Get(path);
  if (!r) return O::Fail(TransportError(r, options_.url));
  if (r->status >= 400) {
    return O::Fail(ErrorFromResponse(r->status, r->body,
                                     r->get_header_value("Retry-After")));
  }
  const json j = json::parse(r->body, nullptr, false);
  // Either a bare array or {"jobs": [...]}.
  const json* arr = &j;
  if (j.is_object()) {
    for (const char* key : {"jobs", "plans", "items"}) {
      if (j.contains(key)) {
        arr = &j[key];
        break;
      }
    }
  }
  if (!arr->is_array()) {
    return O::Fail(LocalError("bad_response", "plan list is not an array"));
  }
  std::vector<Job> jobs;
  for (const auto& item : *arr) {
    std::string why;
    auto job = ParseJob(item, &why);
    if (!job) return O::Fail(LocalError("bad_response", why));
    jobs.push_back(std::move(*job));
  }
  return O::Ok(std::move(jobs));
}

Outcome<RawResponse> Client::GetRaw(const std::string& path) {
  using O = Outcome<RawResponse>;
  if (!http_) return O::Fail(LocalError("invalid_argument", options_error_));
  auto r = http_->Get(path);
  if (!r) return O::Fail(TransportError(r, options_.url));
  return O::Ok(
      RawResponse{r->status, r->get_header_value("Content-Type"), r->body});
}

namespace {

Outcome<json> JsonFrom(Outcome<RawResponse> raw) {
  if (!raw.ok()) return Outcome<json>::Fail(raw.error);
  if (raw.value->http_status >= 400) {
    return Outcome<json>::Fail(
        ErrorFromResponse(raw.value->http_status, raw.value->body, ""));
  }
  json j = json::parse(raw.value->body, nullptr, false);
  if (j.is_discarded()) {
    return Outcome<json>::Fail(LocalError("bad_response", "body is not JSON"));
  }
  return Outcome<json>::Ok(std::move(j));
}

}  // namespace

Outcome<json> Client::Missions() { return JsonFrom(GetRaw("/v1/missions")); }
Outcome<json> Client::Version() { return JsonFrom(GetRaw("/v1/version")); }

Outcome<Job> Client::Wait(const std::string& id, const WaitOptions& wait,
                          const std::function<void(const Job&)>& on_update) {
  if (auto why = wait.Validate(); !why.empty()) {
    return Outcome<Job>::Fail(LocalError("invalid_argument", why));
  }
  using Clock = std::chrono::steady_clock;
  const auto give_up =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(
                         std::chrono::duration<double>(wait.timeout_s));
  double pause = wait.initial_interval_s;
  std::optional<Job> last;
  while (true) {
    auto got = Get(id);
    double next_pause = pause;
    if (got.ok()) {
      const Job& job = *got.value;
      const bool changed = !last || last->state != job.state ||
                           last->iteration != job.iteration ||
                           last->objective != job.objective;
      if (changed && on_update) on_update(job);
      if (job.done()) return got;
      last = job;
      pause = std::min(pause * wait.backoff_factor, wait.max_interval_s);
    } else if (got.error.http_status == 503) {
      next_pause = got.error.retry_after_s > 0 ? got.error.retry_after_s
                                               : wait.max_interval_s;
    } else {
      return got;
    }
    if (Clock::now() + std::chrono::duration_cast<Clock::duration>(
                           std::chrono::duration<double>(next_pause)) >
        give_up) {
      std::string detail = "job " + id + " not finished after " +
                           std::to_string(wait.timeout_s) + " s";
      if (last)
        detail += " (last state " + std::string(ToString(last->state)) + ")";
      return Outcome<Job>::Fail(LocalError("client_timeout", detail));
    }
    std::this_thread::sleep_for(std::chrono::duration<double>(next_pause));
  }
}

}  // namespace vertiplan::client
