#include "api/error_codes.h"

#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <sstream>
#include <string>

namespace vertiplan::api {
namespace {

TEST(ApiErrorCodes, CodesAreUniqueSnakeCaseWithHttpErrorStatus) {
  std::set<std::string_view> seen;
  ASSERT_FALSE(AllErrorCodes().empty());
  for (const auto& e : AllErrorCodes()) {
    EXPECT_TRUE(seen.insert(e.code).second) << "duplicate " << e.code;
    for (char c : e.code) {
      EXPECT_TRUE((c >= 'a' && c <= 'z') || c == '_') << e.code;
    }
    EXPECT_GE(e.http_status, 400) << e.code;
    EXPECT_LE(e.http_status, 599) << e.code;
    EXPECT_FALSE(e.title.empty()) << e.code;
    EXPECT_FALSE(e.description.empty()) << e.code;
  }
}

TEST(ApiErrorCodes, EveryNamedConstantIsRegisteredWithItsStatus) {
  const std::pair<std::string_view, int> expected[] = {
      {codes::kInvalidRequest, 400},
      {codes::kMalformedJson, 400},
      {codes::kWrongType, 400},
      {codes::kRequired, 400},
      {codes::kOutOfRange, 400},
      {codes::kUnknownField, 400},
      {codes::kUnknownMissionKind, 400},
      {codes::kInvalidFormat, 400},
      {codes::kInvalidValue, 400},
      {codes::kMutuallyExclusive, 400},
      {codes::kTooLarge, 413},
      {codes::kUnsupportedMediaType, 415},
      {codes::kMethodNotAllowed, 405},
      {codes::kConflict, 409},
      {codes::kNotFound, 404},
      {codes::kInfeasibleInput, 422},
      {codes::kDeadlinePassed, 422},
      {codes::kQueueFull, 503},
      {codes::kDraining, 503},
      {codes::kNotImplemented, 501},
      {codes::kIoError, 500},
      {codes::kInternal, 500},
  };
  EXPECT_EQ(std::size(expected), AllErrorCodes().size());
  for (const auto& [code, status] : expected) {
    const ErrorCodeInfo* e = FindErrorCode(code);
    ASSERT_NE(e, nullptr) << code;
    EXPECT_EQ(e->http_status, status) << code;
  }
}

TEST(ApiErrorCodes, UnknownCodeFallsBackToInternal) {
  EXPECT_EQ(FindErrorCode("no_such_code"), nullptr);
  EXPECT_EQ(ErrorCodeOrInternal("no_such_code").code, codes::kInternal);
  EXPECT_EQ(ErrorCodeOrInternal(codes::kQueueFull).http_status, 503);
}

TEST(ApiErrorCodes, DocsListEveryCode) {
  std::ifstream in(std::string(VERTIPLAN_SOURCE_DIR) + "/docs/api.md");
  ASSERT_TRUE(in) << "docs/api.md missing";
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string doc = ss.str();
  for (const auto& e : AllErrorCodes()) {
    const std::string row = "| `" + std::string(e.code) + "` | " +
                            std::to_string(e.http_status) + " |";
    EXPECT_NE(doc.find(row), std::string::npos)
        << "docs/api.md lacks the row starting " << row;
  }
}

}  // namespace
}  // namespace vertiplan::api
