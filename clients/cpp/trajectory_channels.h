#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace vertiplan::client {

// The sampled series of one phase of a v1 response "trajectory", by
// normalised name (lower case, unit suffix such as "_m", "_mps", "_s" removed:
// "x_m" -> "x", "Vz" -> "vz"). Three layouts are read:
//   {"t": [...], "x": [...], "z": [...]}                   named arrays
//   {"t": [...], "states": {"x": [...], ...}}              nested objects
//   {"t": [...], "x": [[x, z, vx, vz], ...]} + "state_names" (on the phase
//    or the trajectory; "u" + "control_names" likewise)    node rows
//   {"t": [...], "x": [[x...], [z...], ...]} + "state_names"  component-major
// Only series as long as "t" are kept.
struct PhaseChannels {
  std::string name;  // the phase's "name", else its index
  std::map<std::string, std::vector<double>> series;

  std::size_t size() const;
  const std::vector<double>* Find(
      std::initializer_list<const char*> names) const;
};

std::string NormaliseChannelName(const std::string& name);

// Every phase of trajectory ({"phases": [...]} or one phase object). Returns
// "" or why nothing could be read.
std::string ReadPhases(const nlohmann::json& trajectory,
                       std::vector<PhaseChannels>* out);

}  // namespace vertiplan::client
