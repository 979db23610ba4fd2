#include "clients/cpp/trajectory_channels.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <string_view>

namespace vertiplan::client {

using nlohmann::json;

namespace {

bool NumericArray(const json& v) {
  if (!v.is_array() || v.empty()) return false;
  return std::all_of(v.begin(), v.end(),
                     [](const json& x) { return x.is_number(); });
}

std::vector<double> ToVector(const json& v) {
  std::vector<double> out;
  out.reserve(v.size());
  for (const auto& x : v) out.push_back(x.get<double>());
  return out;
}

const json* NamesFor(const std::string& member, const json& phase,
                     const json& trajectory) {
  const std::string key =
      (member == "u" || member == "controls" || member == "control")
          ? "control_names"
          : "state_names";
  for (const json* src : {&phase, &trajectory}) {
    if (src->is_object()) {
      if (auto it = src->find(key); it != src->end() && it->is_array()) {
        return &*it;
      }
    }
  }
  return nullptr;
}

// A member that is an array of n equal-width numeric rows, split into
// columns named by names.
void AddRows(const json& rows, const json& names, std::size_t n,
             PhaseChannels* out) {
  if (!rows.is_array()) return;
  if (rows.size() == names.size() && rows.size() != n) {
    // Component-major: one array of n samples per name.
    for (std::size_t c = 0; c < names.size(); ++c) {
      if (!names[c].is_string() || !NumericArray(rows[c]) ||
          rows[c].size() != n) {
        return;
      }
    }
    for (std::size_t c = 0; c < names.size(); ++c) {
      out->series.emplace(NormaliseChannelName(names[c].get<std::string>()),
                          ToVector(rows[c]));
    }
    return;
  }
  if (rows.size() != n) return;
  for (const auto& row : rows) {
    if (!NumericArray(row) || row.size() != names.size()) return;
  }
  for (std::size_t c = 0; c < names.size(); ++c) {
    if (!names[c].is_string()) return;
    std::vector<double> col;
    col.reserve(n);
    for (const auto& row : rows) col.push_back(row[c].get<double>());
    out->series.emplace(NormaliseChannelName(names[c].get<std::string>()),
                        std::move(col));
  }
}

}  // namespace

std::string NormaliseChannelName(const std::string& name) {
  std::string s;
  for (char c : name) {
    s += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  static constexpr std::array<std::string_view, 9> kSuffixes = {
      "_mps", "_m", "_s", "_deg", "_rad", "_n", "_j", "_kg", "_w"};
  for (auto suffix : kSuffixes) {
    if (s.size() > suffix.size() &&
        s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0) {
      s.erase(s.size() - suffix.size());
      break;
    }
  }
  return s;
}

std::size_t PhaseChannels::size() const {
  auto it = series.find("t");
  return it == series.end() ? 0 : it->second.size();
}

const std::vector<double>* PhaseChannels::Find(
    std::initializer_list<const char*> names) const {
  for (const char* n : names) {
    if (auto it = series.find(n); it != series.end()) return &it->second;
  }
  return nullptr;
}

std::string ReadPhases(const json& trajectory,
                       std::vector<PhaseChannels>* out) {
  std::vector<const json*> phases;
  if (trajectory.is_object() && trajectory.contains("phases") &&
      trajectory["phases"].is_array()) {
    for (const auto& p : trajectory["phases"]) phases.push_back(&p);
  } else if (trajectory.is_object()) {
    phases.push_back(&trajectory);
  }
  if (phases.empty()) return "trajectory has no phases";
  out->clear();
  for (std::size_t i = 0; i < phases.size(); ++i) {
    const json& p = *phases[i];
    if (!p.is_object())
      return "phase " + std::to_string(i) + " is not an object";
    PhaseChannels ch;
    ch.name = p.contains("name") && p["name"].is_string()
                  ? p["name"].get<std::string>()
                  : std::to_string(i);
    const json* t = nullptr;
    for (const char* key : {"t", "time", "t_s", "time_s"}) {
      if (auto it = p.find(key); it != p.end() && NumericArray(*it)) {
        t = &*it;
        break;
      }
    }
    if (t == nullptr) {
      return "phase \"" + ch.name + "\" has no numeric time array \"t\"";
    }
    const std::size_t n = t->size();
    ch.series["t"] = ToVector(*t);
    for (const auto& [key, value] : p.items()) {
      if (NumericArray(value)) {
        if (value.size() == n) {
          ch.series.emplace(NormaliseChannelName(key), ToVector(value));
        }
      } else if (value.is_object()) {
        for (const auto& [k2, v2] : value.items()) {
          if (NumericArray(v2) && v2.size() == n) {
            ch.series.emplace(NormaliseChannelName(k2), ToVector(v2));
          }
        }
      } else if (value.is_array()) {
        if (const json* names = NamesFor(key, p, trajectory)) {
          AddRows(value, *names, n, &ch);
        }
      }
    }
    out->push_back(std::move(ch));
  }
  return "";
}

}  // namespace vertiplan::client
