#pragma once

#include <chrono>
#include <functional>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

namespace vertiplan::clients::dds {

// A fleet manager's view of the vertiplan DDS topics.
class DdsClient {
 public:
  // Refuses (nullopt, *error) without a loopback-only CYCLONEDDS_URI.
  static std::optional<DdsClient> Create(std::string* error);
  DdsClient(DdsClient&& other) noexcept;
  DdsClient& operator=(DdsClient&&) = delete;
  ~DdsClient();

  // Publishes the v1 request `body` (request_id is generated when absent) in
  // the site's partition and waits for its result. Returns the full v1
  // response and the wire status code, or nullopt on timeout (*error set).
  struct Result {
    nlohmann::json response;
    int status_code = 0;
    std::string status;
  };
  std::optional<Result> Request(nlohmann::json body,
                                std::chrono::milliseconds timeout,
                                const std::string& client_id,
                                std::string* error);

  // Calls `on_result` for every result of a site as it arrives (including
  // recent ones still held by the service), until it returns false or
  // `timeout` passes. Returns the number of results seen.
  int Watch(const std::string& site_id, std::chrono::milliseconds timeout,
            const std::function<bool(const Result&)>& on_result);

 private:
  DdsClient() = default;
  int participant_ = 0;
};

std::string NewRequestId();

}  // namespace vertiplan::clients::dds
