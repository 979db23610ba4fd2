#pragma once

// A tiny HTTP server on 127.0.0.1 (ephemeral port) that answers the v1 job
// routes from a script the test controls. It checks what the client sends
// and how it handles each answer; the live-daemon tests check the real thing.
#include <httplib.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

namespace vertiplan::client::testing {

struct Recorded {
  std::string method;
  std::string path;
  std::string prefer;
  std::string body;
};

class ScriptedServer {
 public:
  using Handler =
      std::function<void(const httplib::Request&, httplib::Response&)>;

  ScriptedServer() {
    auto record = [this](const httplib::Request& req, httplib::Response& res,
                         const Handler& h) {
      {
        std::lock_guard<std::mutex> lock(mu_);
        log_.push_back(
            {req.method, req.path, req.get_header_value("Prefer"), req.body});
      }
      if (h) {
        h(req, res);
      } else {
        res.status = 404;
        res.set_content(
            R"({"type":"/problems/not_found","title":"Not found",)"
            R"("status":404,"code":"not_found","detail":"no route"})",
            "application/problem+json");
      }
    };
    server_.Post("/v1/plans", [this, record](const auto& q, auto& s) {
      record(q, s, on_post);
    });
    server_.Get(R"(/v1/plans/([^/]+))", [this, record](const auto& q, auto& s) {
      record(q, s, on_get);
    });
    server_.Delete(
        R"(/v1/plans/([^/]+))",
        [this, record](const auto& q, auto& s) { record(q, s, on_delete); });
    server_.Get("/v1/plans", [this, record](const auto& q, auto& s) {
      record(q, s, on_list);
    });
    port_ = server_.bind_to_any_port("127.0.0.1");
    thread_ = std::thread([this] { server_.listen_after_bind(); });
    while (!server_.is_running()) std::this_thread::yield();
  }
  ~ScriptedServer() {
    server_.stop();
    thread_.join();
  }

  std::string url() const {
    return "http://127.0.0.1:" + std::to_string(port_);
  }
  std::vector<Recorded> log() {
    std::lock_guard<std::mutex> lock(mu_);
    return log_;
  }

  Handler on_post, on_get, on_delete, on_list;

 private:
  httplib::Server server_;
  int port_ = 0;
  std::thread thread_;
  std::mutex mu_;
  std::vector<Recorded> log_;
};

// A loopback port nothing listens on: bound (not listened) then closed, so
// a connect is refused at once.
inline int UnusedPort() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof(a));
  socklen_t len = sizeof(a);
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  ::close(fd);
  return ntohs(a.sin_port);
}

// A problem+json body as the daemon's registry builds it.
inline std::string Problem(int status, const std::string& code,
                           const std::string& detail,
                           nlohmann::json errors = nlohmann::json::array()) {
  return nlohmann::json{{"type", "/problems/" + code},
                        {"title", code},
                        {"status", status},
                        {"code", code},
                        {"detail", detail},
                        {"request_id", "rq-1"},
                        {"errors", errors}}
      .dump();
}

// A two-phase straight-in result: cruise at 500 m then a descent that ends
// at along-track 20000 m, height 0; speeds given.
inline nlohmann::json TwoPhaseResult() {
  using nlohmann::json;
  json cruise = {{"name", "cruise"},
                 {"t", {0.0, 500.0, 1000.0}},
                 {"x", {0.0, 10000.0, 20000.0}},
                 {"z", {500.0, 500.0, 500.0}},
                 {"vx", {20.0, 20.0, 20.0}},
                 {"vz", {0.0, 0.0, 0.0}}};
  json descent = {{"name", "descent"},
                  {"t", {1000.0, 1250.0, 1500.0}},
                  {"x", {20000.0, 20000.0, 20000.0}},
                  {"z", {500.0, 250.0, 0.0}},
                  {"vx", {0.0, 0.0, 0.0}},
                  {"vz", {-2.0, -2.0, 0.0}}};
  return json{{"request_id", "rq-1"},
              {"status", "ok"},
              {"message", "converged"},
              {"trajectory", {{"phases", {cruise, descent}}}},
              {"report",
               {{"iterations", 7}, {"objective", 1234.5}, {"energy_j", 5.0e6}}},
              {"certificate", {{"passed", true}, {"max_violation", 1e-7}}},
              {"warm_start", nullptr}};
}

}  // namespace vertiplan::client::testing
