// End-to-end: `tessera eval seg` and `tessera eval objects` on a small generated sequence and run
// folder (the layouts of docs/labels.md), with values computed by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "tests/testing/command.h"
#include "tests/testing/test_data.h"

namespace {

namespace fs = std::filesystem;

std::pair<int, std::string> run(const std::string& args) {
  auto r = tessera::testing::runCommand(std::string(TESSERA_CLI) + " " + args);
  return {r.code, r.out};
}

std::string stampName(int i) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6f", 1000.0 + i / 30.0);
  return b;
}

// 10 frames, 40x30. GT: object 3 is a 10x10 square moving right 1 px per frame. Prediction:
// track 7 covers the same square shifted down by 2 rows (IoU 80/120 per frame).
struct Fixture {
  std::string gt, runDir;
  Fixture() {
    gt = tessera::testing::makeTempDir("e2e-gt");
    runDir = tessera::testing::makeTempDir("e2e-run");
    fs::create_directories(gt + "/masks");
    fs::create_directories(gt + "/objects");
    fs::create_directories(runDir + "/labels");
    fs::create_directories(runDir + "/objects");
    std::ofstream cam(gt + "/groundtruth.txt"), obj(gt + "/objects/3.txt");
    std::ofstream ecam(runDir + "/trajectory.txt"), eobj(runDir + "/objects/7.txt");
    for (int i = 0; i < 10; ++i) {
      cv::Mat m(30, 40, CV_16U, cv::Scalar(0)), l(30, 40, CV_16U, cv::Scalar(0));
      m(cv::Rect(5 + i, 5, 10, 10)).setTo(3);
      l(cv::Rect(5 + i, 7, 10, 10)).setTo(7);
      cv::imwrite(gt + "/masks/" + stampName(i) + ".png", m);
      cv::imwrite(runDir + "/labels/" + stampName(i) + ".png", l);
      const std::string s = stampName(i);
      cam << s << " 0 0 0 0 0 0 1\n";
      ecam << s << " 0 0 0 0 0 0 1\n";
      // Object moves 5 cm per frame along x in GT; the estimate has a different origin
      // (translated 1 m) and 1 cm of extra motion per frame along y after frame 4.
      obj << s << " " << 0.05 * i << " 0 2 0 0 0 1\n";
      eobj << s << " " << 1.0 + 0.05 * i << " " << (i > 4 ? 0.01 * (i - 4) : 0.0) << " 2 0 0 0 1\n";
    }
  }
};

TEST(CliEvalSeg, HandComputedIou) {
  Fixture f;
  const auto [code, out] = run("eval seg " + f.runDir + " " + f.gt + " --json " + f.runDir + "/seg.json");
  ASSERT_EQ(code, 0) << out;
  EXPECT_NE(out.find("matched_frames 10 frames"), std::string::npos) << out;
  // Intersection 8x10 = 80, union 100 + 100 - 80 = 120 in every frame.
  EXPECT_NE(out.find("static_dynamic_iou.pooled 0.666667"), std::string::npos) << out;
  EXPECT_NE(out.find("static_dynamic_iou.mean 0.666667"), std::string::npos) << out;
  std::ifstream in(f.runDir + "/seg.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j.at("frames").get<int>(), 10);
  EXPECT_NEAR(j.at("static_dynamic_iou").at("pooled").get<double>(), 80.0 / 120.0, 1e-12);
  EXPECT_NEAR(j.at("static_dynamic_iou").at("mean").get<double>(), 80.0 / 120.0, 1e-12);
}

TEST(CliEvalSeg, MovingRuleUsesTheObjectPoses) {
  Fixture f;
  // The object moves in every frame: the "moving" rule gives the same IoU.
  const auto [code, out] = run("eval seg " + f.runDir + " " + f.gt + " --moving");
  ASSERT_EQ(code, 0) << out;
  EXPECT_NE(out.find("gt_rule moving"), std::string::npos) << out;
  EXPECT_NE(out.find("static_dynamic_iou.pooled 0.666667"), std::string::npos) << out;
  // Object poses that never change: the object stands still in every frame, so nothing in the
  // ground truth is dynamic and the prediction's 100 px per frame are all false positives.
  {
    std::ofstream obj(f.gt + "/objects/3.txt");
    for (int i = 0; i < 10; ++i) obj << stampName(i) << " 0 0 2 0 0 0 1\n";
  }
  const auto [code2, out2] = run("eval seg " + f.runDir + " " + f.gt + "/masks --moving");
  ASSERT_EQ(code2, 0) << out2;
  EXPECT_NE(out2.find("static_dynamic_iou.pooled 0.000000"), std::string::npos) << out2;
  // Without objects/ the rule cannot be applied: one error naming the folder.
  fs::remove_all(f.gt + "/objects");
  const auto [code3, out3] = run("eval seg " + f.runDir + " " + f.gt + " --moving");
  EXPECT_EQ(code3, 1);
  EXPECT_NE(out3.find(f.gt + "/objects"), std::string::npos) << out3;
}

TEST(CliEvalObjects, MatchesByMaskAndComputesAnchoredAte) {
  Fixture f;
  const auto [code, out] = run("eval objects " + f.gt + " " + f.runDir + " --align none --json " +
                               f.runDir + "/obj.json");
  ASSERT_EQ(code, 0) << out;
  EXPECT_NE(out.find("matching.hungarian.est_7.gt 3"), std::string::npos) << out;
  // Anchored at frame 0 the 1 m origin offset vanishes; what stays is the y drift 0.01 (i - 4)
  // for i = 5..9: RMSE = 0.01 sqrt((1 + 4 + 9 + 16 + 25) / 10).
  char expected[64];
  std::snprintf(expected, sizeof expected, ".max_rmse %f m", 0.01 * std::sqrt(55.0 / 10.0));
  EXPECT_NE(out.find(expected), std::string::npos) << out;
  EXPECT_TRUE(fs::exists(f.runDir + "/obj.json"));
}

TEST(CliEvalSeg, ErrorsNameTheFile) {
  Fixture f;
  cv::imwrite(f.runDir + "/labels/" + stampName(3) + ".png", cv::Mat(30, 40, CV_8U, cv::Scalar(0)));
  const auto [code, out] = run("eval seg " + f.runDir + " " + f.gt);
  EXPECT_EQ(code, 1);
  EXPECT_NE(out.find(stampName(3) + ".png"), std::string::npos) << out;
  const auto [code2, out2] = run("eval seg " + f.runDir + "/nope " + f.gt);
  EXPECT_EQ(code2, 1) << out2;
}

}  // namespace
