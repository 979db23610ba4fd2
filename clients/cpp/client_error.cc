#include "clients/cpp/client_error.h"

#include <charconv>

namespace vertiplan::client {

using nlohmann::json;

std::string ClientError::ToString() const {
  std::string out = code.empty() ? "error" : code;
  if (http_status > 0) out += " (HTTP " + std::to_string(http_status) + ")";
  if (!detail.empty()) {
    out += ": " + detail;
  } else if (!title.empty()) {
    out += ": " + title;
  }
  if (!request_id.empty()) out += " [request_id " + request_id + "]";
  for (const auto& e : errors) {
    out += "\n  " + (e.pointer.empty() ? std::string("/") : e.pointer) + ": " +
           e.code + (e.detail.empty() ? "" : " - " + e.detail);
  }
  if (retry_after_s >= 0) {
    out += "\n  retry after " + std::to_string(retry_after_s) + " s";
  }
  return out;
}

namespace {

std::string StringMember(const json& j, const char* key) {
  const auto it = j.find(key);
  return it != j.end() && it->is_string() ? it->get<std::string>() : "";
}

}  // namespace

ClientError ErrorFromResponse(int http_status, const std::string& body,
                              const std::string& retry_after_header) {
  ClientError e;
  e.http_status = http_status;
  if (!retry_after_header.empty()) {
    int v = -1;
    const char* end = retry_after_header.data() + retry_after_header.size();
    if (std::from_chars(retry_after_header.data(), end, v).ptr == end) {
      e.retry_after_s = v;
    }
  }
  const json j = json::parse(body, nullptr, /*allow_exceptions=*/false);
  if (j.is_object() && j.contains("code")) {
    e.code = StringMember(j, "code");
    e.title = StringMember(j, "title");
    e.detail = StringMember(j, "detail");
    e.request_id = StringMember(j, "request_id");
    if (auto it = j.find("errors"); it != j.end() && it->is_array()) {
      for (const auto& f : *it) {
        if (!f.is_object()) continue;
        e.errors.push_back({StringMember(f, "pointer"), StringMember(f, "code"),
                            StringMember(f, "detail")});
      }
    }
    return e;
  }
  e.code = "http_" + std::to_string(http_status);
  e.detail = body.substr(0, 200);
  return e;
}

ClientError LocalError(std::string code, std::string detail) {
  ClientError e;
  e.code = std::move(code);
  e.detail = std::move(detail);
  return e;
}

}  // namespace vertiplan::client
