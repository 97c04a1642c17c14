// End-to-end checks of the `tessera` binary: exit codes, TUM-style output, JSON, error messages.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "tests/testing/command.h"
#include "tests/testing/test_data.h"

namespace {

tessera::testing::CommandResult run(const std::string& args) {
  return tessera::testing::runCommand(std::string(TESSERA_CLI) + " " + args);
}

void write(const std::string& path, const std::string& s) { std::ofstream(path) << s; }

std::string smallTrajectory(double dx) {
  std::ostringstream s;
  s.precision(10);
  for (int i = 0; i < 40; ++i) {
    s << 10.0 + i / 30.0 << " " << (0.1 + dx) * i << " " << 0.01 * i * i << " 0.5 0 0 0 1\n";
  }
  return s.str();
}

TEST(CliEval, AteOnReferencePairMatchesTumOutput) {
  TESSERA_REQUIRE_DATA(gt, "trajectories/fr2_desk_groundtruth.txt");
  TESSERA_REQUIRE_DATA(est, "trajectories/fr2_desk_ORB.txt");
  const std::string dir = tessera::testing::makeTempDir("cli-ate");
  const tessera::testing::CommandResult r = run("eval ate " + gt + " " + est + " --json " + dir + "/ate.json");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("compared_pose_pairs 2223 pairs"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("absolute_translational_error.rmse 0.008144 m"), std::string::npos) << r.out;
  std::ifstream in(dir + "/ate.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j.at("pairs").get<int>(), 2223);
  EXPECT_NEAR(j.at("rmse").get<double>(), 0.008144, 5e-7);
  for (const char* k : {"mean", "median", "std", "min", "max"}) EXPECT_TRUE(j.contains(k)) << k;
}

TEST(CliEval, RpeJsonSchema) {
  TESSERA_REQUIRE_DATA(gt, "trajectories/fr2_desk_groundtruth.txt");
  TESSERA_REQUIRE_DATA(est, "trajectories/fr2_desk_ORB.txt");
  const std::string dir = tessera::testing::makeTempDir("cli-rpe");
  const tessera::testing::CommandResult r = run("eval rpe " + gt + " " + est + " --json " + dir + "/rpe.json");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("compared_pose_pairs 1998 pairs"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("rotational_error.rmse 0.455005 deg"), std::string::npos) << r.out;
  std::ifstream in(dir + "/rpe.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j.at("pairs").get<int>(), 1998);
  EXPECT_NEAR(j.at("trans").at("rmse").get<double>(), 0.007161, 5e-7);
  EXPECT_NEAR(j.at("rot").at("rmse").get<double>(), 0.455005, 5e-7);
}

TEST(CliEval, GeneratedFilesSaveAlignedAndAssociations) {
  const std::string dir = tessera::testing::makeTempDir("cli-gen");
  write(dir + "/gt.txt", "# header\n" + smallTrajectory(0.0));
  write(dir + "/est.txt", smallTrajectory(0.0));
  const tessera::testing::CommandResult r = run("eval ate " + dir + "/gt.txt " + dir + "/est.txt --save-aligned " + dir +
                    "/aligned.txt --save-associations " + dir + "/assoc.txt");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("compared_pose_pairs 40 pairs"), std::string::npos);
  EXPECT_NE(r.out.find("absolute_translational_error.rmse 0.000000 m"), std::string::npos);
  std::ifstream a(dir + "/assoc.txt");
  int lines = 0;
  for (std::string l; std::getline(a, l);) ++lines;
  EXPECT_EQ(lines, 40);
  // The aligned file is itself a valid TUM trajectory.
  EXPECT_EQ(run("eval ate " + dir + "/gt.txt " + dir + "/aligned.txt --align none").code, 0);
}

TEST(CliEval, BadInputGivesOneClearErrorAndExitCode1) {
  const std::string dir = tessera::testing::makeTempDir("cli-bad");
  write(dir + "/gt.txt", smallTrajectory(0.0));
  write(dir + "/bad.txt", "1.0 0 0 0 0 0 0 1\n2.0 0 0 x 0 0 0 1\n");
  tessera::testing::CommandResult r = run("eval ate " + dir + "/gt.txt " + dir + "/bad.txt");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find(dir + "/bad.txt:2: column 4 is not a number"), std::string::npos) << r.out;

  r = run("eval ate " + dir + "/gt.txt " + dir + "/missing.txt");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("missing.txt: cannot open file"), std::string::npos) << r.out;

  write(dir + "/far.txt", "5000 0 0 0 0 0 0 1\n5001 0 0 0 0 0 0 1\n");
  r = run("eval ate " + dir + "/gt.txt " + dir + "/far.txt");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("no pose pairs associate"), std::string::npos) << r.out;

  r = run("eval ate " + dir + "/gt.txt " + dir + "/gt.txt --align foo");
  EXPECT_NE(r.code, 0);
}

TEST(CliEval, JsonIsNotWrittenOnError) {
  const std::string dir = tessera::testing::makeTempDir("cli-nojson");
  write(dir + "/gt.txt", smallTrajectory(0.0));
  write(dir + "/nan.txt", "1.0 0 0 0 0 0 0 1\n2.0 nan 0 0 0 0 0 1\n");
  write(dir + "/out.json", "{\"keep\": true}\n");
  const tessera::testing::CommandResult r = run("eval rpe " + dir + "/gt.txt " + dir + "/nan.txt --json " + dir + "/out.json");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("nan.txt:2: non-finite value"), std::string::npos) << r.out;
  std::ifstream in(dir + "/out.json");
  EXPECT_TRUE(nlohmann::json::parse(in).at("keep").get<bool>());
}

}  // namespace
