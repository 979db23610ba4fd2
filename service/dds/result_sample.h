#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "vertiplan_dds.h"

namespace vertiplan::service::dds {

// Shared status registry on the wire (PlanResult.status_code).
enum class WireStatus : int32_t {
  kOk = 0,
  kInvalidInput = 1,
  kNoSolution = 2,
  kTimeout = 3,
  kCancelled = 4,
  kRejectedBusy = 5,
  kInternal = 6,
};

// Maps a v1 response "status" (or problem "code") to the wire registry.
WireStatus WireStatusOf(const std::string& status);
const char* WireStatusName(WireStatus s);

// A PlanResult sample that owns the memory its pointers refer to. Built from
// a v1 response JSON: typed samples per phase plus the full JSON.
class ResultSample {
 public:
  ResultSample(const std::string& request_id, const std::string& site_id,
               const nlohmann::json& response);
  ResultSample(const ResultSample&) = delete;
  ResultSample& operator=(const ResultSample&) = delete;

  const vertiplan_dds_PlanResult* get() const { return &sample_; }

 private:
  struct Phase {
    std::string name;
    std::vector<vertiplan_dds_TrajectorySample> samples;
    std::vector<std::vector<double>> controls;
  };
  vertiplan_dds_PlanResult sample_{};
  std::vector<Phase> phases_;
  std::vector<vertiplan_dds_PhaseSamples> wire_phases_;
  std::string response_json_;
};

}  // namespace vertiplan::service::dds
