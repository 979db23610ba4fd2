#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "clients/cpp/client_error.h"
#include "clients/cpp/client_options.h"
#include "clients/cpp/job.h"

namespace httplib {
class Client;
}

namespace vertiplan::client {

// A value or the error that prevented it. Calls never throw.
template <typename T>
struct Outcome {
  std::optional<T> value;
  ClientError error;

  bool ok() const { return value.has_value(); }
  static Outcome Ok(T v) { return Outcome{std::move(v), {}}; }
  static Outcome Fail(ClientError e) {
    return Outcome{std::nullopt, std::move(e)};
  }
};

// What POST /v1/plans answered.
struct Submission {
  Job job;
  int http_status = 0;   // 200 finished within the wait, 202 accepted
  std::string location;  // Location header of a 202 ("/v1/plans/<id>")
};

// Body-less answers (health, metrics, ...).
struct RawResponse {
  int http_status = 0;
  std::string content_type;
  std::string body;
};

// The vertiplan HTTP API (v1) over cpp-httplib. One Client is one keep-alive
// connection: use it from one thread at a time.
class Client {
 public:
  explicit Client(ClientOptions options = {});
  ~Client();
  Client(const Client&) = delete;
  Client& operator=(const Client&) = delete;

  const ClientOptions& options() const { return options_; }

  // POST /v1/plans. wait_s > 0 sends `Prefer: wait=<wait_s>`: the daemon
  // answers 200 with the finished job if it finishes in time, else 202.
  Outcome<Submission> Submit(const nlohmann::json& request, int wait_s = 0);
  // GET /v1/plans/{id}.
  Outcome<Job> Get(const std::string& id);
  // DELETE /v1/plans/{id}; the job as the daemon reports it afterwards.
  Outcome<Job> Cancel(const std::string& id);
  // GET /v1/plans?site=&state= (empty filters are left out).
  Outcome<std::vector<Job>> List(const std::string& site = "",
                                 const std::string& state = "");
  // GET /v1/missions, /v1/version: the JSON bodies.
  Outcome<nlohmann::json> Missions();
  Outcome<nlohmann::json> Version();
  // Any GET, error statuses included (for /health/*, /metrics).
  Outcome<RawResponse> GetRaw(const std::string& path);

  // Polls GET /v1/plans/{id} with exponential backoff until the job is in a
  // terminal state. on_update sees every poll whose state or progress
  // changed. A 503 is retried after its Retry-After.
  Outcome<Job> Wait(const std::string& id, const WaitOptions& wait = {},
                    const std::function<void(const Job&)>& on_update = {});

 private:
  Outcome<Job> JobFrom(int status, const std::string& body,
                       const std::string& retry_after);

  ClientOptions options_;
  std::string options_error_;
  std::unique_ptr<httplib::Client> http_;
};

}  // namespace vertiplan::client
