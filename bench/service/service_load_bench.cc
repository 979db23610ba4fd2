// Requests per second and latency percentiles of one mission over HTTP with
// 1 and 2 workers, against the same solves in-process (api pipeline called
// directly on as many threads): the ratio is the service's overhead. Then an
// open-loop overload at 4x the measured capacity with a small queue: the
// daemon must shed with 503 while the p99 of admitted jobs stays near the
// unloaded p99. And the warm-start study: perturbed repeats of the mission
// with the cache on and off (iterations and solve time).
#include <httplib.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <mutex>
#include <sstream>
#include <thread>
#include <vector>

#include "api/solve_control.h"
#include "service/api_pipeline.h"
#include "service/daemon.h"
#include "service/logging.h"

namespace vs = vertiplan::service;
using Clock = std::chrono::steady_clock;

namespace {

double Seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

double Percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  double idx = p * static_cast<double>(v.size() - 1);
  auto lo = static_cast<std::size_t>(idx);
  std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (v[hi] - v[lo]) * (idx - static_cast<double>(lo));
}

struct Stats {
  std::vector<double> latency_s;
  double wall_s = 0;
  int shed = 0;
  int failed = 0;
  double rps() const {
    return wall_s > 0 ? static_cast<double>(latency_s.size()) / wall_s : 0;
  }
};

void Print(const std::string& name, const Stats& s) {
  std::printf(
      "%-34s n=%4zu rps=%8.2f p50=%8.2fms p95=%8.2fms p99=%8.2fms"
      " shed=%d failed=%d\n",
      name.c_str(), s.latency_s.size(), s.rps(),
      1e3 * Percentile(s.latency_s, 0.50), 1e3 * Percentile(s.latency_s, 0.95),
      1e3 * Percentile(s.latency_s, 0.99), s.shed, s.failed);
}

nlohmann::json WithId(nlohmann::json req, const std::string& id) {
  req["request_id"] = id;
  return req;
}

// The same solves with no service: `threads` threads calling the pipeline.
Stats InProcess(const vs::ApiPipeline& pipeline, const nlohmann::json& req,
                int threads, int total, const std::string& tag) {
  Stats s;
  std::mutex mu;
  std::atomic<int> next{0};
  auto t0 = Clock::now();
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) {
    pool.emplace_back([&] {
      for (int i; (i = next.fetch_add(1)) < total;) {
        vertiplan::api::SolveControl control;
        auto a = Clock::now();
        auto r = pipeline.Run(WithId(req, tag + std::to_string(i)), control);
        double dt = Seconds(a, Clock::now());
        std::lock_guard<std::mutex> l(mu);
        s.latency_s.push_back(dt);
        if (r.value("status", "") != "ok") ++s.failed;
      }
    });
  }
  for (auto& t : pool) t.join();
  s.wall_s = Seconds(t0, Clock::now());
  return s;
}

std::unique_ptr<vs::Daemon> StartDaemon(int workers, int queue_capacity,
                                        bool warm_start) {
  vs::ServiceConfig c;
  c.listen = "127.0.0.1:0";
  c.workers = workers;
  c.queue_capacity = queue_capacity;
  c.http_threads = 64;  // the overload run opens a connection per request
  c.warm_start_enabled = warm_start;
  c.max_wait_s = 120;
  auto d = std::make_unique<vs::Daemon>(c, std::make_shared<vs::ApiPipeline>());
  std::string err = d->Start();
  if (!err.empty()) {
    std::cerr << err << "\n";
    std::exit(1);
  }
  return d;
}

// Closed loop: `clients` connections, each POSTs with Prefer: wait and
// waits for the answer before the next.
Stats OverHttp(int port, const nlohmann::json& req, int clients, int total,
               const std::string& tag) {
  Stats s;
  std::mutex mu;
  std::atomic<int> next{0};
  auto t0 = Clock::now();
  std::vector<std::thread> pool;
  for (int t = 0; t < clients; ++t) {
    pool.emplace_back([&] {
      httplib::Client cli("127.0.0.1", port);
      cli.set_read_timeout(300, 0);
      cli.set_keep_alive(true);
      for (int i; (i = next.fetch_add(1)) < total;) {
        std::string body = WithId(req, tag + std::to_string(i)).dump();
        auto a = Clock::now();
        auto r = cli.Post("/v1/plans", {{"Prefer", "wait=120"}}, body,
                          "application/json");
        double dt = Seconds(a, Clock::now());
        std::lock_guard<std::mutex> l(mu);
        if (!r || r->status != 200) {
          ++s.failed;
          continue;
        }
        s.latency_s.push_back(dt);
      }
    });
  }
  for (auto& t : pool) t.join();
  s.wall_s = Seconds(t0, Clock::now());
  return s;
}

// Open loop: one request every `interval` on its own connection for
// `duration`; 503s counted as shed, admitted ones timed to completion.
Stats Overload(int port, const nlohmann::json& req, double interval_s,
               double duration_s, const std::string& tag) {
  Stats s;
  std::mutex mu;
  std::vector<std::thread> pool;
  auto t0 = Clock::now();
  int n = static_cast<int>(duration_s / interval_s);
  for (int i = 0; i < n; ++i) {
    std::this_thread::sleep_until(
        t0 + std::chrono::duration_cast<Clock::duration>(
                 std::chrono::duration<double>(i * interval_s)));
    pool.emplace_back([&, i] {
      httplib::Client cli("127.0.0.1", port);
      cli.set_read_timeout(300, 0);
      std::string body = WithId(req, tag + std::to_string(i)).dump();
      auto a = Clock::now();
      auto r = cli.Post("/v1/plans", {{"Prefer", "wait=120"}}, body,
                        "application/json");
      double dt = Seconds(a, Clock::now());
      std::lock_guard<std::mutex> l(mu);
      if (r && r->status == 503) {
        ++s.shed;
      } else if (r && r->status == 200) {
        s.latency_s.push_back(dt);
      } else {
        ++s.failed;
      }
    });
  }
  for (auto& t : pool) t.join();
  s.wall_s = Seconds(t0, Clock::now());
  return s;
}

// Perturbed repeats: `field` (a number under /mission) scaled by
// 1 + perturbation * k for k = 1..n, through one daemon with the cache on or
// off; a priming solve of the unperturbed request first.
void WarmStartStudy(const nlohmann::json& req, const std::string& field,
                    double perturbation, int n) {
  for (bool warm : {false, true}) {
    auto d = StartDaemon(1, 64, warm);
    httplib::Client cli("127.0.0.1", d->port());
    cli.set_read_timeout(300, 0);
    auto prime =
        cli.Post("/v1/plans", {{"Prefer", "wait=120"}},
                 WithId(req, std::string("prime-") + (warm ? "w" : "c")).dump(),
                 "application/json");
    std::vector<double> iters, solve_s;
    int hits = 0;
    for (int k = 1; k <= n; ++k) {
      auto r = req;
      double base = r["mission"][field].get<double>();
      double sign = (k % 2 == 0) ? 1.0 : -1.0;
      r["mission"][field] = base * (1.0 + sign * perturbation * ((k + 1) / 2));
      auto res = cli.Post(
          "/v1/plans", {{"Prefer", "wait=120"}},
          WithId(r, std::string(warm ? "warm-" : "cold-") + std::to_string(k))
              .dump(),
          "application/json");
      if (!res || res->status != 200) continue;
      auto j = nlohmann::json::parse(res->body);
      const auto& result = j["result"];
      if (result.value("status", "") != "ok") continue;
      const auto& it = result["report"]["iterations"];
      iters.push_back(it.is_array() ? static_cast<double>(it.size())
                                    : it.get<double>());
      solve_s.push_back(j["timings"]["solve_s"].get<double>());
      if (result["warm_start"].value("used", false)) ++hits;
    }
    std::printf(
        "warm-start %-4s n=%zu hits=%d iterations median=%.1f "
        "solve median=%.2fms\n",
        warm ? "on" : "off", iters.size(), hits, Percentile(iters, 0.5),
        1e3 * Percentile(solve_s, 0.5));
    (void)prime;
    d->Shutdown("bench");
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"vertiplan service load benchmark"};
  std::string request_file = VERTIPLAN_BENCH_SOURCE_DIR
      "/../../tests/service/data/cruise_descent.json";
  int total = 40;
  double overload_factor = 4.0;
  double overload_s = 10.0;
  std::string perturb_field = "rta_s";
  double perturbation = 0.01;
  int warm_n = 10;
  bool skip_load = false;
  app.add_option("--request", request_file, "v1 request JSON");
  app.add_option("--requests", total, "requests per closed-loop run");
  app.add_option("--overload", overload_factor, "offered load / capacity");
  app.add_option("--overload-seconds", overload_s, "overload duration");
  app.add_option("--perturb-field", perturb_field,
                 "numeric /mission field varied in the warm-start study");
  app.add_option("--perturbation", perturbation, "relative step per repeat");
  app.add_option("--warm-repeats", warm_n, "perturbed repeats");
  app.add_flag("--warm-start-only", skip_load, "only the warm-start study");
  CLI11_PARSE(app, argc, argv);

  vs::logging::Configure("json", "error", "stderr");
  std::ifstream in(request_file);
  if (!in) {
    std::cerr << "cannot read " << request_file << "\n";
    return 1;
  }
  std::stringstream ss;
  ss << in.rdbuf();
  auto req = nlohmann::json::parse(ss.str());
  std::printf("request: %s (%s)\n", request_file.c_str(),
              req["mission"]["kind"].get<std::string>().c_str());

  if (!skip_load) {
    vs::ApiPipeline pipeline;
    InProcess(pipeline, req, 1, 3, "warmup-");  // page in, first-touch
    for (int workers : {1, 2}) {
      Stats base = InProcess(pipeline, req, workers, total,
                             "inproc" + std::to_string(workers) + "-");
      auto d = StartDaemon(workers, 1024, false);
      Stats http = OverHttp(d->port(), req, workers, total,
                            "http" + std::to_string(workers) + "-");
      d->Shutdown("bench");
      Print("in-process  threads=" + std::to_string(workers), base);
      Print("http        workers=" + std::to_string(workers), http);
      std::printf(
          "overhead workers=%d: throughput %.2f%%, p50 latency "
          "%.2f%%\n",
          workers, 100.0 * (1.0 - http.rps() / base.rps()),
          100.0 * (Percentile(http.latency_s, 0.5) /
                       Percentile(base.latency_s, 0.5) -
                   1.0));
      if (workers == 2) {
        double capacity_rps = base.rps();
        double interval = 1.0 / (overload_factor * capacity_rps);
        // Queue = workers: an admitted job waits at most one solve.
        auto o = StartDaemon(workers, workers, false);
        Stats over = Overload(o->port(), req, interval, overload_s, "over-");
        o->Shutdown("bench");
        Print("overload x" + std::to_string(overload_factor).substr(0, 3) +
                  " workers=2 queue=2",
              over);
        std::printf("admitted p99 / unloaded p99 = %.2f\n",
                    Percentile(over.latency_s, 0.99) /
                        Percentile(http.latency_s, 0.99));
      }
    }
  }
  WarmStartStudy(req, perturb_field, perturbation, warm_n);
  return 0;
}
