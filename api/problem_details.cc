#include "api/problem_details.h"

#include "api/error_codes.h"

namespace vertiplan::api {

using nlohmann::json;

json ProblemDetails::ToJson() const {
  json j = json::object();
  if (extensions.is_object()) {
    for (const auto& [k, v] : extensions.items()) j[k] = v;
  }
  j["type"] = type;
  j["title"] = title;
  j["status"] = status;
  j["code"] = code;
  if (!detail.empty()) j["detail"] = detail;
  if (!instance.empty()) j["instance"] = instance;
  if (!request_id.empty()) j["request_id"] = request_id;
  if (!errors.empty()) {
    json list = json::array();
    for (const auto& e : errors) {
      list.push_back(
          {{"pointer", e.pointer}, {"code", e.code}, {"detail", e.message}});
    }
    j["errors"] = std::move(list);
  }
  return j;
}

std::string ProblemTypeUri(std::string_view code) {
  return "/problems/" + std::string(code);
}

ProblemDetails MakeProblem(std::string_view code, std::string detail,
                           std::string request_id, std::string instance) {
  ProblemDetails p;
  const ErrorCodeInfo* info = FindErrorCode(code);
  if (info == nullptr) {
    detail = "unregistered error code \"" + std::string(code) + "\": " + detail;
    info = &ErrorCodeOrInternal(code);
  }
  p.code = std::string(info->code);
  p.type = ProblemTypeUri(info->code);
  p.title = std::string(info->title);
  p.status = info->http_status;
  p.detail = std::move(detail);
  p.request_id = std::move(request_id);
  p.instance = std::move(instance);
  return p;
}

ProblemDetails MakeValidationProblem(const ValidationErrors& errors,
                                     std::string request_id,
                                     std::string instance) {
  std::string_view code = codes::kInvalidRequest;
  std::string detail = "the request is invalid";
  if (!errors.empty()) {
    bool same = true;
    for (const auto& e : errors) same = same && e.code == errors.front().code;
    if (same && FindErrorCode(errors.front().code) != nullptr) {
      code = errors.front().code;
    }
    if (errors.size() == 1) {
      const auto& e = errors.front();
      detail = e.pointer.empty() ? e.message : e.pointer + ": " + e.message;
    } else {
      detail = std::to_string(errors.size()) +
               " violations of the request contract; see \"errors\"";
    }
  }
  ProblemDetails p = MakeProblem(code, std::move(detail), std::move(request_id),
                                 std::move(instance));
  if (errors.size() > kMaxProblemErrors) {
    p.errors.assign(errors.begin(), errors.begin() + kMaxProblemErrors);
    p.extensions["errors_omitted"] = errors.size() - kMaxProblemErrors;
  } else {
    p.errors = errors;
  }
  return p;
}

std::optional<ProblemDetails> ProblemFromJson(const json& j) {
  if (!j.is_object()) return std::nullopt;
  const auto str = [&](const char* k) {
    return j.contains(k) && j[k].is_string();
  };
  if (!str("type") || !str("title") || !str("code") || !j.contains("status") ||
      !j["status"].is_number_integer()) {
    return std::nullopt;
  }
  ProblemDetails p;
  p.type = j["type"];
  p.title = j["title"];
  p.status = j["status"];
  p.code = j["code"];
  p.detail = j.value("detail", "");
  p.instance = j.value("instance", "");
  p.request_id = j.value("request_id", "");
  if (auto it = j.find("errors"); it != j.end()) {
    if (!it->is_array()) return std::nullopt;
    for (const auto& e : *it) {
      if (!e.is_object() || !e.contains("pointer") ||
          !e["pointer"].is_string() || !e.contains("code") ||
          !e["code"].is_string()) {
        return std::nullopt;
      }
      p.errors.push_back({e["pointer"], e["code"], e.value("detail", "")});
    }
  }
  for (const auto& [k, v] : j.items()) {
    if (k != "type" && k != "title" && k != "status" && k != "code" &&
        k != "detail" && k != "instance" && k != "request_id" &&
        k != "errors") {
      p.extensions[k] = v;
    }
  }
  return p;
}

}  // namespace vertiplan::api
