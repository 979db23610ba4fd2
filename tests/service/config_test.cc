#include "service/config.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <map>
#include <string>

namespace vertiplan::service {
namespace {

std::string WriteTemp(const std::string& name, const std::string& text) {
  std::string path = testing::TempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

std::function<const char*(const char*)> Env(
    const std::map<std::string, std::string>& vars) {
  return [vars](const char* name) -> const char* {
    auto it = vars.find(name);
    return it == vars.end() ? nullptr : it->second.c_str();
  };
}

TEST(ServiceConfig, DefaultsAreValidAndLoopback) {
  ServiceConfig c;
  EXPECT_EQ(c.Validate(), "");
  EXPECT_EQ(c.listen, "127.0.0.1:8080");
  EXPECT_EQ(c.ListenHost(), "127.0.0.1");
  EXPECT_EQ(c.ListenPort(), 8080);
  EXPECT_GE(c.EffectiveWorkers(), 1);
}

TEST(ServiceConfig, PrecedenceDefaultsFileEnvFlags) {
  std::string file = WriteTemp("prec.json",
                               R"({"workers": 3, "queue_capacity": 7,
                                   "log_format": "human", "job_ttl_s": 42})");
  ConfigSources src;
  src.file = file;
  src.getenv = Env({{"VERTIPLAN_QUEUE_CAPACITY", "9"},
                    {"VERTIPLAN_LOG_FORMAT", "json"},
                    {"VERTIPLAN_LOG_LEVEL", "debug"}});
  src.flags = {{"log_format", "human"}, {"max_wait_s", "2.5"}};
  ServiceConfig c;
  ASSERT_EQ(LoadConfig(src, &c), "");
  EXPECT_EQ(c.workers, 3);                // file over default
  EXPECT_EQ(c.job_ttl_s, 42.0);           // file over default
  EXPECT_EQ(c.queue_capacity, 9);         // env over file
  EXPECT_EQ(c.log_level, "debug");        // env over default
  EXPECT_EQ(c.log_format, "human");       // flag over env over file
  EXPECT_EQ(c.max_wait_s, 2.5);           // flag over default
  EXPECT_EQ(c.listen, "127.0.0.1:8080");  // untouched default
}

TEST(ServiceConfig, UnrelatedEnvironmentIsIgnored) {
  ConfigSources src;
  src.getenv = Env({{"VERTIPLAN_TEST_BUILD_DIR", "x"}});
  ServiceConfig c;
  EXPECT_EQ(LoadConfig(src, &c), "");
}

TEST(ServiceConfig, UnknownFileKeyNamesTheKey) {
  ConfigSources src;
  src.file = WriteTemp("typo.json", R"({"queue_capacty": 3})");
  ServiceConfig c;
  std::string err = LoadConfig(src, &c);
  EXPECT_NE(err.find("unknown key \"queue_capacty\""), std::string::npos)
      << err;
  EXPECT_NE(err.find("typo.json"), std::string::npos) << err;
}

TEST(ServiceConfig, WrongTypeInFileNamesTheField) {
  ConfigSources src;
  src.file = WriteTemp("type.json", R"({"workers": "four"})");
  ServiceConfig c;
  std::string err = LoadConfig(src, &c);
  EXPECT_NE(err.find("workers: must be an integer"), std::string::npos) << err;
}

TEST(ServiceConfig, FileMustBeJsonObject) {
  ServiceConfig c;
  ConfigSources src;
  src.file = WriteTemp("bad.json", "{not json");
  EXPECT_NE(LoadConfig(src, &c).find("not valid JSON"), std::string::npos);
  src.file = WriteTemp("arr.json", "[1]");
  EXPECT_NE(LoadConfig(src, &c).find("must be a JSON object"),
            std::string::npos);
  src.file = testing::TempDir() + "/does-not-exist.json";
  EXPECT_NE(LoadConfig(src, &c).find("cannot be read"), std::string::npos);
}

TEST(ServiceConfig, BadEnvironmentValueNamesVariable) {
  ConfigSources src;
  src.getenv = Env({{"VERTIPLAN_WORKERS", "many"}});
  ServiceConfig c;
  std::string err = LoadConfig(src, &c);
  EXPECT_NE(err.find("VERTIPLAN_WORKERS"), std::string::npos) << err;
  EXPECT_NE(err.find("must be an integer (got \"many\")"), std::string::npos)
      << err;
}

TEST(ServiceConfig, OutOfRangeValuesFailValidation) {
  struct Case {
    const char* key;
    const char* value;
    const char* expect;
  };
  for (const Case& k : {
           Case{"queue_capacity", "0", "queue_capacity: must be in [1"},
           Case{"workers", "-1", "workers: must be in [0"},
           Case{"listen", "localhost", "listen: must be HOST:PORT"},
           Case{"listen", "127.0.0.1:70000", "listen: must be HOST:PORT"},
           Case{"log_format", "xml", "log_format: must be \"json\" or"},
           Case{"log_level", "loud", "log_level: must be one of"},
           Case{"log_output", "file", "log_output: must be"},
           Case{"drain_timeout_s", "-2", "drain_timeout_s: must be in"},
           Case{"warm_start_enabled", "maybe", "must be true or false"},
       }) {
    ConfigSources src;
    src.flags = {{k.key, k.value}};
    ServiceConfig c;
    std::string err = LoadConfig(src, &c);
    EXPECT_NE(err.find(k.expect), std::string::npos)
        << k.key << "=" << k.value << " gave: " << err;
  }
}

TEST(ServiceConfig, SnapshotNeedsPath) {
  ServiceConfig c;
  c.warm_start_snapshot = true;
  c.warm_start_snapshot_path = "";
  EXPECT_NE(c.Validate().find("warm_start_snapshot_path"), std::string::npos);
}

TEST(ServiceConfig, ToJsonRoundTripsThroughFileLayer) {
  ServiceConfig a;
  a.workers = 5;
  a.log_format = "human";
  a.warm_start_snapshot = true;
  a.max_body_bytes = 4096;
  ServiceConfig b;
  ASSERT_EQ(ApplyConfigJson(a.ToJson(), "test", &b), "");
  EXPECT_EQ(b.ToJson(), a.ToJson());
  EXPECT_EQ(a.ToJson().size(), ConfigKeys().size());
}

TEST(ServiceConfig, EnvNameMapping) {
  EXPECT_EQ(EnvName("queue_capacity"), "VERTIPLAN_QUEUE_CAPACITY");
  EXPECT_EQ(EnvName("listen"), "VERTIPLAN_LISTEN");
}

}  // namespace
}  // namespace vertiplan::service
