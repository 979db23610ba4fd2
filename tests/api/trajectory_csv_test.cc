#include "api/trajectory_csv.h"

#include <gtest/gtest.h>

#include <sstream>

namespace vertiplan::api {
namespace {

using nlohmann::json;

TEST(ApiTrajectoryCsv, OneRowPerSampleWithTheUnionOfColumns) {
  const json traj = {
      {"phases",
       json::array({
           {{"name", "cruise"},
            {"t", {0.0, 0.5}},
            {"x", {{1, 2}, {3, 4}}},
            {"thrust", {10, 11}},
            {"note", "ignored"}},
           {{"name", "descent"}, {"t", {0.5}}, {"x", {{5, 6}}}, {"flap", {2}}},
       })},
      {"units", {{"t", "s"}}},
  };
  std::ostringstream out;
  ASSERT_EQ(WriteTrajectoryCsv(traj, out), "");
  EXPECT_EQ(out.str(),
            "phase,t,thrust,x[0],x[1],flap\n"
            "cruise,0,10,1,2,\n"
            "cruise,0.5,11,3,4,\n"
            "descent,0.5,,5,6,2\n");
}

TEST(ApiTrajectoryCsv, ArraysOfAnotherLengthAreSkipped) {
  const json traj = {{"t", {0.0, 1.0, 2.0}}, {"u", {1, 2}}, {"v", {7, 8, 9}}};
  std::ostringstream out;
  ASSERT_EQ(WriteTrajectoryCsv(traj, out), "");
  EXPECT_EQ(out.str(), "phase,t,v\n0,0,7\n0,1,8\n0,2,9\n");
}

TEST(ApiTrajectoryCsv, KeepsFullDoublePrecisionAndQuotesNames) {
  const json traj = {
      {"phases", json::array({{{"name", "a,b"}, {"t", {0.1}}}})}};
  std::ostringstream out;
  ASSERT_EQ(WriteTrajectoryCsv(traj, out), "");
  std::istringstream in(out.str());
  std::string header, row;
  std::getline(in, header);
  std::getline(in, row);
  EXPECT_EQ(row.substr(0, 6), "\"a,b\",");
  EXPECT_EQ(std::stod(row.substr(6)), 0.1);
}

TEST(ApiTrajectoryCsv, SaysWhyWhenThereIsNothingToWrite) {
  std::ostringstream out;
  EXPECT_NE(WriteTrajectoryCsv(json::object(), out), "");
  EXPECT_NE(WriteTrajectoryCsv(json::array(), out), "");
  EXPECT_NE(WriteTrajectoryCsv({{"phases", json::array()}}, out), "");
  EXPECT_TRUE(out.str().empty());
}

}  // namespace
}  // namespace vertiplan::api

namespace vertiplan::api {
namespace {

TEST(ApiTrajectoryCsv, ComponentMajorMatricesAndNestedObjects) {
  // x stored as 2 components x 3 samples; controls nested in an object.
  const json traj = {
      {"phases", json::array({{{"t", {0, 1, 2}},
                               {"x", {{10, 11, 12}, {20, 21, 22}}},
                               {"controls", {{"thrust", {5, 6, 7}}}}}})}};
  std::ostringstream out;
  ASSERT_EQ(WriteTrajectoryCsv(traj, out), "");
  EXPECT_EQ(out.str(),
            "phase,controls.thrust,t,x[0],x[1]\n"
            "0,5,0,10,20\n"
            "0,6,1,11,21\n"
            "0,7,2,12,22\n");
}

}  // namespace
}  // namespace vertiplan::api
