// tessera augment: compositing rules, shadows, output layout and determinism on a tiny
// synthetic "real" sequence (80x60 flat wall at 3 m), plus one run on tum-fr1-desk-9.
#include "datasets/synth/augment.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <string>

#include "datasets/tum_sequence.h"
#include "datasets/tum_trajectory.h"
#include "slam/core/atomic_file.h"
#include "slam/core/error.h"
#include "slam/core/intrinsics.h"
#include "tests/testing/test_data.h"

namespace tessera::synth {
namespace {

namespace fs = std::filesystem;

constexpr int kW = 80, kH = 60, kFrames = 6;
constexpr double kWall = 3.0;

/// A wall 3 m in front of a camera sliding sideways 2 cm per frame at 30 Hz.
std::string writeWallSequence() {
  const std::string dir = testing::makeTempDir("augment_wall");
  fs::create_directories(dir + "/rgb");
  fs::create_directories(dir + "/depth");
  core::Intrinsics K;
  K.fx = K.fy = 65.0;
  K.cx = 39.5;
  K.cy = 29.5;
  K.width = kW;
  K.height = kH;
  K.toYaml(dir + "/intrinsics.yaml");
  std::string rgb = "# rgb\n", depth = "# depth\n";
  core::Trajectory gt;
  for (int i = 0; i < kFrames; ++i) {
    const double stamp = 100.0 + i / 30.0;
    const std::string name = datasets::formatStamp(stamp) + ".png";
    cv::Mat c(kH, kW, CV_8UC3, cv::Scalar(40, 90, 160));
    cv::Mat d(kH, kW, CV_16U, cv::Scalar(static_cast<int>(kWall * 5000)));
    cv::imwrite(dir + "/rgb/" + name, c);
    cv::imwrite(dir + "/depth/" + name, d);
    rgb += datasets::formatStamp(stamp) + " rgb/" + name + "\n";
    depth += datasets::formatStamp(stamp) + " depth/" + name + "\n";
    gt.push_back(stamp, core::SE3(core::Mat3::Identity(), core::Vec3(0.02 * i, 0, 0)));
  }
  core::writeFileAtomically(dir + "/rgb.txt", rgb);
  core::writeFileAtomically(dir + "/depth.txt", depth);
  datasets::writeTumTrajectory(dir + "/groundtruth.txt", gt, "test");
  return dir;
}

AugmentOptions idealOptions(const std::string& seq, const std::string& out) {
  AugmentOptions o;
  o.sequence_dir = seq;
  o.out_dir = out;
  o.sensor_noise = false;
  return o;
}

std::string readAll(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

TEST(Augment, CompositeKeepsNearerDepth) {
  cv::Mat depth(10, 10, CV_32F, cv::Scalar(3.0f)), bgr(10, 10, CV_8UC3, cv::Scalar(1, 2, 3));
  depth.at<float>(5, 5) = 0.f;  // missing real depth
  cv::Mat rd(10, 10, CV_32F, cv::Scalar(0.f)), rc(10, 10, CV_8UC3, cv::Scalar(0, 0, 0));
  cv::Mat ri(10, 10, CV_16U, cv::Scalar(0));
  rd.at<float>(2, 2) = 2.0f;  // nearer: wins
  ri.at<std::uint16_t>(2, 2) = 1;
  rd.at<float>(3, 3) = 4.0f;  // behind the wall: real wins
  ri.at<std::uint16_t>(3, 3) = 1;
  rd.at<float>(5, 5) = 5.0f;  // real missing: wins
  ri.at<std::uint16_t>(5, 5) = 2;
  const cv::Mat mask = compositeFrame(depth, bgr, rd, rc, ri, 0.0, 0.05);
  EXPECT_FLOAT_EQ(depth.at<float>(2, 2), 2.0f);
  EXPECT_FLOAT_EQ(depth.at<float>(3, 3), 3.0f);
  EXPECT_FLOAT_EQ(depth.at<float>(5, 5), 5.0f);
  EXPECT_EQ(mask.at<std::uint16_t>(2, 2), 1);
  EXPECT_EQ(mask.at<std::uint16_t>(3, 3), 0);
  EXPECT_EQ(mask.at<std::uint16_t>(5, 5), 2);
  EXPECT_EQ(cv::countNonZero(mask), 2);
  EXPECT_EQ(bgr.at<cv::Vec3b>(3, 3), cv::Vec3b(1, 2, 3));
}

TEST(Augment, ShadowsOnlyBesideObjects) {
  cv::Mat depth(20, 40, CV_32F, cv::Scalar(3.0f)), bgr(20, 40, CV_8UC3, cv::Scalar(0, 0, 0));
  cv::Mat rd(20, 40, CV_32F, cv::Scalar(0.f)), rc = bgr.clone();
  cv::Mat ri(20, 40, CV_16U, cv::Scalar(0));
  rd(cv::Rect(20, 5, 10, 10)).setTo(1.0f);
  ri(cv::Rect(20, 5, 10, 10)).setTo(1);
  const double fb = 65.0 * 0.075;  // shadow width fb (1/1 - 1/3) = 3.25 px
  compositeFrame(depth, bgr, rd, rc, ri, fb, 0.05);
  for (int v = 0; v < 20; ++v) {
    for (int u = 0; u < 40; ++u) {
      const bool object = u >= 20 && u < 30 && v >= 5 && v < 15;
      if (object) {
        EXPECT_FLOAT_EQ(depth.at<float>(v, u), 1.0f);
      } else if (depth.at<float>(v, u) == 0.f) {
        // Dropped: in the shadow left of the object or in the one-pixel edge band.
        const bool shadow = v >= 5 && v < 15 && u >= 15 && u < 20;
        const bool band = (u == 30 && v >= 5 && v < 15) ||
                          ((v == 4 || v == 15) && u >= 20 && u < 30);
        EXPECT_TRUE(shadow || band) << "at " << u << "," << v;
      }
    }
  }
  EXPECT_EQ(depth.at<float>(10, 18), 0.f);   // inside the projector shadow
  EXPECT_EQ(depth.at<float>(10, 5), 3.0f);   // far from the object
}

TEST(Augment, WallSequenceEndToEnd) {
  const std::string seq = writeWallSequence();
  const std::string out = testing::makeTempDir("augment_out");
  const AugmentResult r = augmentSequence(idealOptions(seq, out));
  ASSERT_EQ(r.frames, kFrames);
  EXPECT_GT(r.dynamic_share_mean, 0.2);

  const datasets::TumSequence aug(out);
  ASSERT_EQ(aug.size(), static_cast<std::size_t>(kFrames));
  EXPECT_EQ(aug.groundTruthInfo().covered, static_cast<std::size_t>(kFrames));
  EXPECT_EQ(aug.intrinsics().K.width, kW);
  for (std::size_t i = 0; i < aug.size(); ++i) {
    const datasets::TumFrame f = aug.loadFrame(i);
    const std::string name = fs::path(aug.frame(i).rgb_path).filename().string();
    const cv::Mat mask = cv::imread(out + "/masks/" + name, cv::IMREAD_UNCHANGED);
    const cv::Mat surf = cv::imread(out + "/surfaces/" + name, cv::IMREAD_UNCHANGED);
    ASSERT_EQ(mask.type(), CV_16U);
    EXPECT_GT(cv::countNonZero(mask), 0) << "frame " << i;
    for (int v = 0; v < kH; ++v) {
      for (int u = 0; u < kW; ++u) {
        const float z = f.depth.at<float>(v, u);
        const std::uint16_t m = mask.at<std::uint16_t>(v, u);
        if (m != 0) {
          EXPECT_GT(z, 0.f);
          EXPECT_LT(z, kWall);  // the object won because it is nearer
        } else {
          EXPECT_EQ(surf.at<std::uint16_t>(v, u), 0);
          if (z != 0.f) {
            EXPECT_NEAR(z, kWall, 1e-3);  // real depth kept
          } else {
            // A dropped real pixel lies beside an object pixel of its row or column.
            bool near = false;
            for (int d = -12; d <= 12 && !near; ++d) {
              if (u + d >= 0 && u + d < kW && mask.at<std::uint16_t>(v, u + d) != 0) near = true;
              if (v + d >= 0 && v + d < kH && mask.at<std::uint16_t>(v + d, u) != 0) near = true;
            }
            EXPECT_TRUE(near) << "frame " << i << " at " << u << "," << v;
          }
        }
      }
    }
  }
  for (const char* f : {"scene.json", "intrinsics.yaml", "prior/drift-0.07.txt",
                        "objects/1.txt", "objects/2.txt"}) {
    EXPECT_TRUE(fs::exists(out + "/" + f)) << f;
  }
}

TEST(Augment, SameSeedSameBytes) {
  const std::string seq = writeWallSequence();
  const std::string a = testing::makeTempDir("augment_a"), b = testing::makeTempDir("augment_b");
  AugmentOptions o = idealOptions(seq, a);
  o.sensor_noise = true;
  o.person = true;
  o.seed = 7;
  augmentSequence(o);
  o.out_dir = b;
  augmentSequence(o);
  int compared = 0;
  for (const auto& e : fs::recursive_directory_iterator(a)) {
    if (!e.is_regular_file()) continue;
    const std::string rel = fs::relative(e.path(), a).string();
    if (rel == "scene.json") continue;  // names the output folder nowhere, but keep it simple
    EXPECT_EQ(readAll(e.path().string()), readAll(b + "/" + rel)) << rel;
    ++compared;
  }
  EXPECT_GT(compared, 4 * kFrames);
}

// --scene: the file's objects and people replace the generated ones, in the virtual-floor frame
// F (here: x = the camera's viewing direction = world z, z up = world -y, origin 1 m below the
// first camera); its room, furniture and camera are ignored.
TEST(Augment, SceneFileSuppliesTheObjects) {
  const std::string seq = writeWallSequence();
  const std::string out = testing::makeTempDir("augment_scene");
  const std::string yaml = out + "/../augment_scene.yaml";
  core::writeFileAtomically(yaml,
                            "name: mine\n"
                            "camera:\n"
                            "  path: [{t: 0, x: 0, y: 0, yaw: 0}, {t: 1, x: 0, y: 0, yaw: 0}]\n"
                            "furniture:\n"
                            "  - {name: ignored, size: [1, 1, 1], position: [1.5, 0, 0]}\n"
                            "objects:\n"
                            "  - name: crate\n"
                            "    boxes: [{size: [0.4, 0.6, 1.2], texture: cardboard}]\n"
                            "    path: [{t: 0, x: 1.5, y: 0, yaw: 0}, {t: 1, x: 1.5, y: 0, yaw: 0}]\n");
  AugmentOptions o = idealOptions(seq, out);
  o.scene_file = yaml;
  o.objects = 5;  // ignored: the file decides
  const AugmentResult r = augmentSequence(o);
  EXPECT_GT(r.dynamic_share_mean, 0.05);
  const datasets::TumSequence aug(out);
  for (std::size_t i = 0; i < aug.size(); ++i) {
    const datasets::TumFrame f = aug.loadFrame(i);
    const std::string name = fs::path(aug.frame(i).rgb_path).filename().string();
    const cv::Mat mask = cv::imread(out + "/masks/" + name, cv::IMREAD_UNCHANGED);
    double max_id = 0;
    cv::minMaxLoc(mask, nullptr, &max_id);
    EXPECT_EQ(max_id, 1.0) << "one object only";
    // The camera slides 2 cm per frame along world x; the crate's front face (x = -0.2 in its
    // frame, facing the camera) stays at z = 1.3 m, under the image centre row.
    EXPECT_EQ(mask.at<std::uint16_t>(kH / 2, kW / 2), 1) << i;
    EXPECT_NEAR(f.depth.at<float>(kH / 2, kW / 2), 1.3f, 1e-3) << i;
  }
  EXPECT_FALSE(fs::exists(out + "/objects/2.txt"));
  // The object's world pose: F's origin (0, 1, 0) plus 1.5 m along world z.
  const core::Trajectory obj = datasets::readTumTrajectory(out + "/objects/1.txt");
  ASSERT_EQ(obj.size(), static_cast<std::size_t>(kFrames));
  EXPECT_LT((obj[0].pose.translation() - core::Vec3(0.0, 1.0, 1.5)).norm(), 1e-9);
  // A missing file is an input error naming it.
  o.scene_file = out + "/none.yaml";
  o.out_dir = testing::makeTempDir("augment_scene_missing");
  try {
    augmentSequence(o);
    FAIL() << "no error";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("none.yaml"), std::string::npos) << e.what();
  }
}

TEST(Augment, TumFr1Desk9) {
  TESSERA_REQUIRE_DATA(seq, "tum-fr1-desk-9");
  const std::string out = testing::makeTempDir("augment_desk");
  AugmentOptions o;
  o.sequence_dir = seq;
  o.out_dir = out;
  const AugmentResult r = augmentSequence(o);
  EXPECT_EQ(r.frames, 9);
  EXPECT_GT(r.dynamic_share_max, 0.0);
  EXPECT_EQ(datasets::TumSequence(out).size(), 9u);
}

}  // namespace
}  // namespace tessera::synth
