#include "slam/core/intrinsics.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "slam/core/error.h"
#include "tests/testing/test_data.h"

namespace tessera::core {
namespace {

void writeText(const std::string& path, const std::string& s) { std::ofstream(path) << s; }

TEST(Intrinsics, Presets) {
  const Intrinsics ros = Intrinsics::preset("tum-ros-default");
  EXPECT_EQ(ros.fx, 525.0);
  EXPECT_EQ(ros.cx, 319.5);
  EXPECT_EQ(ros.cy, 239.5);
  EXPECT_EQ(Intrinsics::preset("tum-fr1").fx, 517.3);
  EXPECT_EQ(Intrinsics::preset("tum-fr2").fy, 521.0);
  EXPECT_EQ(Intrinsics::preset("tum-fr3").cy, 247.6);
  EXPECT_EQ(Intrinsics::preset("7scenes").fx, 585.0);
  const Intrinsics bonn = Intrinsics::preset("bonn");
  EXPECT_EQ(bonn.fx, 542.822841);
  EXPECT_EQ(bonn.fy, 542.576870);
  EXPECT_EQ(bonn.cx, 315.593520);
  EXPECT_EQ(bonn.cy, 237.756098);
  EXPECT_EQ(Intrinsics::presetNames().size(), 6u);
  try {
    Intrinsics::preset("kinect");
    FAIL();
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("tum-fr1"), std::string::npos);
  }
}

TEST(Intrinsics, ProjectBackProjectRoundTrip) {
  const Intrinsics K = Intrinsics::preset("tum-fr1");
  const Vec3 p = K.backProject(100.25, 400.5, 2.5);
  const auto uv = K.project(p);
  EXPECT_NEAR(uv.x(), 100.25, 1e-12);
  EXPECT_NEAR(uv.y(), 400.5, 1e-12);
  EXPECT_EQ(p.z(), 2.5);
}

TEST(Intrinsics, ScaledKeepsPixelCentres) {
  const Intrinsics K = Intrinsics::preset("tum-ros-default");
  const Intrinsics H = K.scaled(0.5);
  EXPECT_EQ(H.width, 320);
  EXPECT_EQ(H.height, 240);
  EXPECT_EQ(H.cx, 159.5);
  // The same ray hits pixel centre (2u+0.5)-ish: a point's projection scales about the corner.
  const Vec3 p(0.3, -0.2, 1.7);
  EXPECT_NEAR((K.project(p).x() + 0.5) * 0.5 - 0.5, H.project(p).x(), 1e-12);
}

TEST(Intrinsics, YamlRoundTripAndForms) {
  const std::string dir = testing::makeTempDir("intrinsics");
  Intrinsics K{600.5, 601.25, 330.125, 250.0, 320, 240};
  K.toYaml(dir + "/k.yaml");
  EXPECT_EQ(Intrinsics::fromYaml(dir + "/k.yaml"), K);

  writeText(dir + "/cam.yaml", "camera:\n  fx: 500\n  fy: 501\n  cx: 320\n  cy: 240\n");
  EXPECT_EQ(Intrinsics::fromYaml(dir + "/cam.yaml").fy, 501.0);

  writeText(dir + "/orb.yaml",
            "%YAML:1.0\nCamera.fx: 535.4\nCamera.fy: 539.2\nCamera.cx: 320.1\nCamera.cy: 247.6\n");
  EXPECT_EQ(Intrinsics::fromYaml(dir + "/orb.yaml").fx, 535.4);
}

TEST(Intrinsics, YamlErrorsNameTheFile) {
  const std::string dir = testing::makeTempDir("intrinsics-bad");
  auto expectError = [](const std::string& path, const std::string& needle) {
    try {
      Intrinsics::fromYaml(path);
      FAIL() << "no error for " << path;
    } catch (const InputError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find(path), std::string::npos) << m;
      EXPECT_NE(m.find(needle), std::string::npos) << m;
    }
  };
  expectError(dir + "/missing.yaml", "cannot open");
  writeText(dir + "/nofx.yaml", "fy: 1\ncx: 1\ncy: 1\n");
  expectError(dir + "/nofx.yaml", "missing key 'fx'");
  writeText(dir + "/text.yaml", "fx: abc\nfy: 1\ncx: 1\ncy: 1\n");
  expectError(dir + "/text.yaml", "not a number");
  writeText(dir + "/neg.yaml", "fx: -1\nfy: 1\ncx: 1\ncy: 1\n");
  expectError(dir + "/neg.yaml", "invalid intrinsics");
  writeText(dir + "/syntax.yaml", "fx: [1,\n");
  expectError(dir + "/syntax.yaml", "YAML syntax error");
}

}  // namespace
}  // namespace tessera::core
