#include "service/http_routes.h"

#include <httplib.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>

#include "api/error_codes.h"
#include "api/uuid.h"
#include "service/admission.h"
#include "service/build_info_json.h"
#include "service/logging.h"
#include "service/openapi.h"
#include "service/problem.h"
#include "service/request_id.h"
#include "service/service_context.h"

namespace vertiplan::service {
namespace {

constexpr const char* kJson = "application/json";

void SendJson(httplib::Response& res, int status, const nlohmann::json& j) {
  res.status = status;
  res.set_content(
      j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace), kJson);
}

void SendProblem(httplib::Response& res, const nlohmann::json& problem) {
  res.status = problem.value("status", 500);
  res.set_content(
      problem.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace),
      kProblemContentType);
  if (problem.contains("request_id") && problem["request_id"].is_string()) {
    res.set_header("X-Request-ID", problem["request_id"].get<std::string>());
  }
}

std::string HeaderRequestId(const httplib::Request& req) {
  std::string id = req.get_header_value("X-Request-ID");
  return IsValidRequestId(id) ? id : std::string();
}

// The client's X-Request-ID, else a fresh one: every answer carries an id.
std::string RequestIdFor(const httplib::Request& req) {
  std::string id = HeaderRequestId(req);
  return id.empty() ? api::GenerateUuidV4() : id;
}

void SendJob(httplib::Response& res, int status, const Job& job,
             bool with_result) {
  SendJson(res, status, job.ToJson(with_result));
  res.set_header("X-Request-ID", job.id);
  if (status == 202) res.set_header("Location", "/v1/plans/" + job.id);
}

void NotFound(httplib::Response& res, const std::string& id,
              const std::string& path) {
  SendProblem(res, ServiceProblem(api::codes::kNotFound,
                                  "no job with id \"" + id +
                                      "\" (unknown, or dropped from the job "
                                      "store after its TTL)",
                                  id, path));
}

void PostPlan(ServiceContext& ctx, const httplib::Request& req,
              httplib::Response& res) {
  Admission a = Admit(ctx, req.body, HeaderRequestId(req), "http");
  if (!a.job) {
    SendProblem(res, a.problem);
    if (a.retry_after) {
      res.set_header("Retry-After", std::to_string(ctx.config.retry_after_s));
    }
    return;
  }
  std::optional<double> wait = ParsePreferWait(req.get_header_value("Prefer"));
  // Waits park connection threads; keep two free for health probes and
  // polling, and answer 202 at once (preference not applied) beyond that.
  int max_waiting = std::max(1, ctx.config.http_threads - 2);
  bool may_wait = wait && *wait > 0 && ctx.waiting.fetch_add(1) < max_waiting;
  if (wait && *wait > 0 && !may_wait) ctx.waiting.fetch_sub(1);
  if (may_wait) {
    double w = std::min(*wait, ctx.config.max_wait_s);
    // Blocks this connection thread on the job's condition variable only:
    // the solve itself runs on a worker.
    bool done = a.job->WaitTerminal(
        std::chrono::steady_clock::now() +
        std::chrono::duration_cast<std::chrono::steady_clock::duration>(
            std::chrono::duration<double>(w)));
    ctx.waiting.fetch_sub(1);
    char applied[32];
    std::snprintf(applied, sizeof applied, "wait=%g", w);
    res.set_header("Preference-Applied", applied);
    SendJob(res, done ? 200 : 202, *a.job, done);
    return;
  }
  // A new job is 202 at once even if a worker already finished it; a known
  // finished job (idempotent repeat) is answered with its result.
  bool done = a.duplicate && IsTerminal(a.job->CurrentState());
  SendJob(res, done ? 200 : 202, *a.job, done);
}

void GetPlan(ServiceContext& ctx, const httplib::Request& req,
             httplib::Response& res) {
  std::string id = req.matches[1];
  auto job = ctx.store.Find(id);
  if (!job) return NotFound(res, id, req.path);
  SendJob(res, 200, *job, true);
}

void DeletePlan(ServiceContext& ctx, const httplib::Request& req,
                httplib::Response& res) {
  std::string id = req.matches[1];
  auto job = ctx.store.Find(id);
  if (!job) return NotFound(res, id, req.path);
  bool cancelled = ctx.scheduler.Cancel(job, "cancelled by client");
  logging::Info("cancel requested", {{"request_id", id},
                                     {"site", job->site},
                                     {"mission", job->mission},
                                     {"accepted", cancelled}});
  // 202: the cancel is under way (a running solve stops at its next
  // iteration); 200: the job had already finished.
  SendJob(res, cancelled ? 202 : 200, *job, true);
  res.set_header("Location", "/v1/plans/" + id);
}

void ListPlans(ServiceContext& ctx, const httplib::Request& req,
               httplib::Response& res) {
  std::optional<std::string> site;
  std::optional<JobState> state;
  std::size_t limit = 100;
  if (req.has_param("site")) site = req.get_param_value("site");
  if (req.has_param("state")) {
    JobState s;
    std::string text = req.get_param_value("state");
    if (!ParseJobState(text, &s)) {
      // Query parameters have no JSON document; the pointer names the
      // parameter as if the query were an object.
      return SendProblem(
          res, ServiceProblem(api::codes::kInvalidValue,
                              "state must be one of queued, running, "
                              "succeeded, failed, cancelled, expired (got \"" +
                                  text + "\")",
                              RequestIdFor(req), req.path, "/state"));
    }
    state = s;
  }
  if (req.has_param("limit")) {
    std::string text = req.get_param_value("limit");
    char* end = nullptr;
    long v = std::strtol(text.c_str(), &end, 10);
    if (text.empty() || *end != '\0' || v < 1 || v > 1000) {
      return SendProblem(
          res, ServiceProblem(api::codes::kOutOfRange,
                              "limit must be an integer in [1, 1000] (got \"" +
                                  text + "\")",
                              RequestIdFor(req), req.path, "/limit"));
    }
    limit = static_cast<std::size_t>(v);
  }
  nlohmann::json jobs = nlohmann::json::array();
  for (const auto& job : ctx.store.List(site, state, limit)) {
    jobs.push_back(job->ToJson(false));
  }
  SendJson(res, 200, {{"jobs", jobs}, {"count", jobs.size()}});
}

bool IsQuietPath(const std::string& path) {
  return path == "/metrics" || path.rfind("/health/", 0) == 0;
}

}  // namespace

std::optional<double> ParsePreferWait(std::string_view prefer) {
  // Preferences are comma-separated tokens; parameters after ';' ignored.
  std::size_t pos = 0;
  while (pos <= prefer.size()) {
    std::size_t end = prefer.find(',', pos);
    if (end == std::string_view::npos) end = prefer.size();
    std::string_view tok = prefer.substr(pos, end - pos);
    std::size_t semi = tok.find(';');
    if (semi != std::string_view::npos) tok = tok.substr(0, semi);
    while (!tok.empty() &&
           std::isspace(static_cast<unsigned char>(tok.front())))
      tok.remove_prefix(1);
    while (!tok.empty() && std::isspace(static_cast<unsigned char>(tok.back())))
      tok.remove_suffix(1);
    if (tok.size() > 5 &&
        (tok.substr(0, 5) == "wait=" || tok.substr(0, 5) == "WAIT=")) {
      std::string num(tok.substr(5));
      char* e = nullptr;
      double v = std::strtod(num.c_str(), &e);
      if (e != num.c_str() && *e == '\0' && v >= 0) return v;
      return std::nullopt;
    }
    pos = end + 1;
  }
  return std::nullopt;
}

void InstallHttpRoutes(httplib::Server& svr, ServiceContext& ctx) {
  svr.Get("/health/live", [&](const httplib::Request&, httplib::Response& res) {
    SendJson(res, 200, {{"status", "live"}});
  });
  svr.Get("/health/ready",
          [&](const httplib::Request&, httplib::Response& res) {
            bool ready = ctx.Ready();
            nlohmann::json j = {{"ready", ready}};
            if (!ready)
              j["reason"] = ctx.draining.load() ? "draining" : "starting";
            j["queue_depth"] = ctx.queue.size();
            j["inflight_solves"] = ctx.scheduler.inflight();
            SendJson(res, ready ? 200 : 503, j);
          });
  svr.Get("/v1/version", [&](const httplib::Request&, httplib::Response& res) {
    SendJson(res, 200, BuildInfoJson());
  });
  svr.Get("/v1/openapi.json",
          [&](const httplib::Request&, httplib::Response& res) {
            res.status = 200;
            res.set_content(std::string(OpenApiDocument()), kJson);
          });
  svr.Get("/metrics", [&](const httplib::Request&, httplib::Response& res) {
    ctx.metrics.queue_depth().Set(static_cast<double>(ctx.queue.size()));
    res.status = 200;
    res.set_content(ctx.metrics.Serialize(), Metrics::kContentType);
  });
  svr.Get("/v1/missions", [&](const httplib::Request&, httplib::Response& res) {
    SendJson(res, 200, ctx.pipeline->Missions());
  });
  svr.Post("/v1/plans",
           [&](const httplib::Request& req, httplib::Response& res) {
             PostPlan(ctx, req, res);
           });
  svr.Get("/v1/plans",
          [&](const httplib::Request& req, httplib::Response& res) {
            ListPlans(ctx, req, res);
          });
  svr.Get(R"(/v1/plans/([A-Za-z0-9._:\-]+))",
          [&](const httplib::Request& req, httplib::Response& res) {
            GetPlan(ctx, req, res);
          });
  svr.Delete(R"(/v1/plans/([A-Za-z0-9._:\-]+))",
             [&](const httplib::Request& req, httplib::Response& res) {
               DeletePlan(ctx, req, res);
             });

  // Transport-level failures (unknown route, body over the limit, bad
  // request line) get a problem+json body too.
  svr.set_error_handler(httplib::Server::HandlerWithResponse(
      [](const httplib::Request& req, httplib::Response& res) {
        if (!res.body.empty())
          return httplib::Server::HandlerResponse::Unhandled;
        std::string_view code = api::codes::kInternal;
        std::string detail = "HTTP status " + std::to_string(res.status);
        switch (res.status) {
          case 404:
            code = api::codes::kNotFound;
            detail = "no route for " + req.method + " " + req.path;
            break;
          case 405:
            code = api::codes::kMethodNotAllowed;
            detail = req.method + " is not supported on " + req.path;
            break;
          case 413:
            code = api::codes::kTooLarge;
            detail = "the body exceeds the limit of max_body_bytes";
            break;
          case 400:
            code = api::codes::kInvalidRequest;
            detail = "the HTTP request could not be parsed";
            break;
          default:
            break;
        }
        auto p = ServiceProblem(code, detail, RequestIdFor(req), req.path);
        res.set_header("X-Request-ID", p["request_id"].get<std::string>());
        // Keep the transport's status even where the registry's differs.
        p["status"] = res.status;
        res.set_content(p.dump(), kProblemContentType);
        return httplib::Server::HandlerResponse::Handled;
      }));
  svr.set_exception_handler([](const httplib::Request& req,
                               httplib::Response& res, std::exception_ptr ep) {
    std::string what = "unknown exception";
    try {
      if (ep) std::rethrow_exception(ep);
    } catch (const std::exception& e) {
      what = e.what();
    } catch (...) {
    }
    logging::Error("handler exception", {{"path", req.path}, {"error", what}});
    auto p = ServiceProblem(api::codes::kInternal, what, RequestIdFor(req),
                            req.path);
    res.set_header("X-Request-ID", p["request_id"].get<std::string>());
    res.status = 500;
    res.set_content(p.dump(), kProblemContentType);
  });
  svr.set_post_routing_handler([](const httplib::Request& req,
                                  httplib::Response& res) {
    if (!res.has_header("X-Request-ID")) {
      std::string id = HeaderRequestId(req);
      res.set_header("X-Request-ID", id.empty() ? api::GenerateUuidV4() : id);
    }
  });
  svr.set_logger([](const httplib::Request& req, const httplib::Response& res) {
    nlohmann::json f = {{"transport", "http"},
                        {"method", req.method},
                        {"path", req.path},
                        {"status", res.status},
                        {"request_id", res.get_header_value("X-Request-ID")}};
    if (IsQuietPath(req.path)) {
      logging::Debug("http request", f);
    } else {
      logging::Info("http request", f);
    }
  });
}

}  // namespace vertiplan::service
