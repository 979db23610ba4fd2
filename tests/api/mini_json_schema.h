#pragma once

#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace vertiplan::api::testing {

// A small JSON Schema (2020-12) checker for the keywords proto/json/v1 uses,
// so tests can cross-check the schema files against the C++ validation.
// Keywords: type, enum, const, properties, required, additionalProperties,
// items, minimum, maximum, exclusiveMinimum, exclusiveMaximum, minLength,
// maxLength, pattern, not, allOf, anyOf, oneOf, $ref (to a registered $id,
// optionally with a "#/..." fragment). Annotations (description, default,
// examples, format, title) are ignored, as 2020-12 allows for format. An
// unsupported keyword fails the check loudly rather than passing.
class MiniSchema {
 public:
  // Registers a schema under its "$id".
  void Add(const nlohmann::json& schema);
  // Violations of instance against the schema with this $id, as
  // "<instance pointer>: <keyword> ..." strings; empty when valid.
  std::vector<std::string> Check(const std::string& id,
                                 const nlohmann::json& instance) const;

 private:
  void CheckNode(const nlohmann::json& root, const nlohmann::json& schema,
                 const nlohmann::json& v, const std::string& where,
                 std::vector<std::string>* out) const;
  std::map<std::string, nlohmann::json> schemas_;
};

}  // namespace vertiplan::api::testing
