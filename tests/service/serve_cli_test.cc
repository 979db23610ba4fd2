#include "service/serve_cli.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace vertiplan::service {
namespace {

// Parses `vertiplan serve <args>` the way main() does.
struct Parsed {
  ServeFlags flags;
  std::string error;
  std::vector<std::pair<std::string, std::string>> layer;
};

void Parse(std::vector<std::string> args, Parsed* out) {
  CLI::App app{"test"};
  auto* sub = app.add_subcommand("serve", "serve");
  AddServeFlags(sub, &out->flags);
  std::vector<std::string> argv = {"vertiplan", "serve"};
  argv.insert(argv.end(), args.begin(), args.end());
  std::vector<char*> raw;
  for (auto& a : argv) raw.push_back(a.data());
  try {
    app.parse(static_cast<int>(raw.size()), raw.data());
  } catch (const CLI::ParseError& e) {
    out->error = e.what();
    return;
  }
  out->error = out->flags.Collect(&out->layer);
}

TEST(ServiceServeCli, OnlyGivenFlagsEnterTheLayer) {
  Parsed p;
  Parse({"--listen", "127.0.0.1:9000", "--workers", "2"}, &p);
  ASSERT_EQ(p.error, "");
  ASSERT_EQ(p.layer.size(), 2u);
  EXPECT_EQ(p.layer[0],
            (std::pair<std::string, std::string>{"listen", "127.0.0.1:9000"}));
  EXPECT_EQ(p.layer[1], (std::pair<std::string, std::string>{"workers", "2"}));
  EXPECT_FALSE(p.flags.check_config);
}

TEST(ServiceServeCli, ConfigFileAndCheckConfig) {
  Parsed p;
  Parse({"--config", "a.json", "--check-config", "--log-format", "human",
         "--log-level", "debug"},
        &p);
  ASSERT_EQ(p.error, "");
  EXPECT_EQ(p.flags.config_file, "a.json");
  EXPECT_TRUE(p.flags.check_config);
  ServiceConfig c;
  ConfigSources src;
  src.flags = p.layer;
  ASSERT_EQ(LoadConfig(src, &c), "");
  EXPECT_EQ(c.log_format, "human");
  EXPECT_EQ(c.log_level, "debug");
}

TEST(ServiceServeCli, SetReachesEveryKey) {
  Parsed p;
  Parse({"--set", "job_ttl_s=5", "--set", "warm_start_capacity=3"}, &p);
  ASSERT_EQ(p.error, "");
  ServiceConfig c;
  ConfigSources src;
  src.flags = p.layer;
  ASSERT_EQ(LoadConfig(src, &c), "");
  EXPECT_EQ(c.job_ttl_s, 5.0);
  EXPECT_EQ(c.warm_start_capacity, 3);
}

TEST(ServiceServeCli, MalformedSetIsAnError) {
  Parsed p;
  Parse({"--set", "job_ttl_s"}, &p);
  EXPECT_NE(p.error.find("--set: expected KEY=VALUE"), std::string::npos)
      << p.error;
}

TEST(ServiceServeCli, UnknownFlagIsRejectedByParser) {
  Parsed p;
  Parse({"--wokers", "2"}, &p);
  EXPECT_FALSE(p.error.empty());
}

TEST(ServiceServeCli, BadFlagValueNamesTheField) {
  Parsed p;
  Parse({"--workers", "two"}, &p);
  ASSERT_EQ(p.error, "");  // text is checked by the config layer
  ServiceConfig c;
  ConfigSources src;
  src.flags = p.layer;
  std::string err = LoadConfig(src, &c);
  EXPECT_NE(err.find("workers: must be an integer (got \"two\")"),
            std::string::npos)
      << err;
}

}  // namespace
}  // namespace vertiplan::service
