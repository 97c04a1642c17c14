// TumSequence on every real sequence folder of the shared data. Reference values (stamps, poses,
// raw depth pixels) were read from the files independently of this code (text tools and a
// stand-alone PNG decoder).
#include "datasets/tum_sequence.h"

#include <gtest/gtest.h>

#include <cmath>

#include "slam/core/error.h"
#include "tests/testing/test_data.h"

namespace tessera::datasets {
namespace {

void expectIntrinsics(const core::Intrinsics& K, double fx, double fy, double cx, double cy) {
  EXPECT_EQ(K.fx, fx);
  EXPECT_EQ(K.fy, fy);
  EXPECT_EQ(K.cx, cx);
  EXPECT_EQ(K.cy, cy);
  EXPECT_EQ(K.width, 640);
  EXPECT_EQ(K.height, 480);
}

void expectTranslation(const core::SE3& T, double x, double y, double z) {
  EXPECT_NEAR(T.translation().x(), x, 1e-12);
  EXPECT_NEAR(T.translation().y(), y, 1e-12);
  EXPECT_NEAR(T.translation().z(), z, 1e-12);
}

// Frame i decodes to 640x480 BGR + raw 16-bit, and metres == raw / scale at every pixel
// (0 where raw is 0); returns the raw value at (row, col).
int checkFrame(const TumSequence& seq, std::size_t i, int row, int col) {
  const TumFrame f = seq.loadFrame(i);
  EXPECT_EQ(f.index, i);
  EXPECT_EQ(f.stamp, seq.frame(i).stamp);
  EXPECT_EQ(f.rgb.type(), CV_8UC3);
  EXPECT_EQ(f.depth_raw.type(), CV_16UC1);
  EXPECT_EQ(f.depth.type(), CV_32FC1);
  EXPECT_EQ(f.rgb.cols, 640);
  EXPECT_EQ(f.rgb.rows, 480);
  EXPECT_EQ(f.depth.size(), f.rgb.size());
  int mismatches = 0;
  for (int r = 0; r < f.depth.rows; ++r) {
    for (int c = 0; c < f.depth.cols; ++c) {
      const std::uint16_t raw = f.depth_raw.at<std::uint16_t>(r, c);
      const float expected =
          raw == 0 || raw == 65535 ? 0.0f : static_cast<float>(raw / seq.depthScale());
      mismatches += f.depth.at<float>(r, c) != expected;
    }
  }
  EXPECT_EQ(mismatches, 0);
  return f.depth_raw.at<std::uint16_t>(row, col);
}

TEST(TumSequenceRealData, Fr1Desk9) {
  TESSERA_REQUIRE_DATA(dir, "tum-fr1-desk-9");
  const TumSequence seq(dir);
  ASSERT_EQ(seq.size(), 9u);
  EXPECT_EQ(seq.frame(0).stamp, 1305031453.359684);
  EXPECT_EQ(seq.frame(0).depth_stamp, 1305031453.374112);
  EXPECT_EQ(seq.frame(8).stamp, 1305031453.627706);
  EXPECT_EQ(seq.frame(0).rgb_path, dir + "/rgb/1305031453.359684.png");
  EXPECT_EQ(seq.frame(0).depth_path, dir + "/depth/1305031453.374112.png");
  // The folder ships a truncated associate.txt (2 rows for 9 frames): it is ignored, and
  // reported, in favour of the TUM rule, which pairs all 9.
  EXPECT_FALSE(seq.association().from_file);
  EXPECT_EQ(seq.association().ignored_file, dir + "/associate.txt");
  EXPECT_EQ(seq.association().ignored_rows, 2u);
  EXPECT_EQ(seq.association().pairs, 9u);
  // No intrinsics file: the ROS default preset, and the source says so.
  EXPECT_EQ(seq.intrinsics().source, IntrinsicsSource::kPreset);
  EXPECT_EQ(seq.intrinsics().origin, "tum-ros-default");
  expectIntrinsics(seq.intrinsics().K, 525.0, 525.0, 319.5, 239.5);
  EXPECT_EQ(seq.depthScale(), 5000.0);
  // Ground truth: the full fr1/desk trajectory, nearest stamp 1305031453.3595 for frame 0.
  EXPECT_EQ(seq.groundTruthInfo().mode, GroundTruthMode::kByStamp);
  EXPECT_EQ(seq.groundTruthInfo().poses, 2335u);
  EXPECT_EQ(seq.groundTruthInfo().covered, 9u);
  for (const TumFrameInfo& f : seq.frames()) ASSERT_TRUE(f.groundtruth.has_value());
  EXPECT_EQ(*seq.frame(0).groundtruth_stamp, 1305031453.3595);
  expectTranslation(*seq.frame(0).groundtruth, 1.3112, 0.8507, 1.5186);
  EXPECT_EQ(*seq.frame(8).groundtruth_stamp, 1305031453.6295);
  EXPECT_EQ(checkFrame(seq, 0, 240, 320), 5398);
  EXPECT_FLOAT_EQ(seq.loadFrame(0).depth.at<float>(240, 320), 5398.0f / 5000.0f);
  EXPECT_EQ(checkFrame(seq, 0, 50, 100), 4538);
}

TEST(TumSequenceRealData, Fr1Desk9ExplicitAssociationFileIsUsedAsGiven) {
  TESSERA_REQUIRE_DATA(dir, "tum-fr1-desk-9");
  const TumSequence by_rule(dir);
  TumSequenceOptions opt;
  opt.association_file = "associate.txt";
  const TumSequence by_file(dir, opt);
  EXPECT_TRUE(by_file.association().from_file);
  ASSERT_EQ(by_file.size(), 2u);
  // Its two rows are the TUM rule's first two pairs.
  for (std::size_t i = 0; i < by_file.size(); ++i) {
    EXPECT_EQ(by_file.frame(i).stamp, by_rule.frame(i).stamp);
    EXPECT_EQ(by_file.frame(i).depth_stamp, by_rule.frame(i).depth_stamp);
  }
  EXPECT_EQ(by_file.frame(1).depth_stamp, 1305031453.404816);
}

TEST(TumSequenceRealData, Fr3CabinetKeyframesGroundTruthByOrder) {
  TESSERA_REQUIRE_DATA(dir, "tum-fr3-cabinet-keyframes");
  const TumSequence seq(dir);
  ASSERT_EQ(seq.size(), 58u);
  EXPECT_FALSE(seq.association().from_file);
  // rgb.txt "stamps" are the indices 0..57 and stay the frame stamps.
  for (std::size_t i = 0; i < seq.size(); ++i) {
    EXPECT_EQ(seq.frame(i).stamp, static_cast<double>(i));
    EXPECT_EQ(seq.frame(i).rgb_list_index, i);
  }
  EXPECT_EQ(seq.frame(0).rgb_path, dir + "/raw_imgs/0000_rgb_raw.jpg");
  EXPECT_EQ(seq.groundTruthInfo().mode, GroundTruthMode::kByOrder);
  EXPECT_EQ(seq.groundTruthInfo().file, dir + "/truth_cam_poses.txt");
  EXPECT_EQ(seq.groundTruthInfo().covered, 58u);
  for (const TumFrameInfo& f : seq.frames()) ASSERT_TRUE(f.groundtruth.has_value());
  // The i-th line belongs to frame i; the real stamp is kept beside the index stamp.
  EXPECT_EQ(*seq.frame(0).groundtruth_stamp, 1341841278.8427);
  expectTranslation(*seq.frame(0).groundtruth, -2.5508, 0.9872, 1.1019);
  EXPECT_EQ(*seq.frame(57).groundtruth_stamp, 1341841317.2506);
  expectTranslation(*seq.frame(57).groundtruth, -2.7302, 1.0510, 1.3149);
  const core::Trajectory at_frames = seq.groundTruthAtFrames();
  ASSERT_EQ(at_frames.size(), 58u);
  EXPECT_EQ(at_frames[57].stamp, 57.0);
  EXPECT_EQ(seq.intrinsics().source, IntrinsicsSource::kCameraYaml);
  EXPECT_EQ(seq.intrinsics().origin, dir + "/TUM3.yaml");
  expectIntrinsics(seq.intrinsics().K, 535.4, 539.2, 320.1, 247.6);
  EXPECT_EQ(seq.depthScale(), 5000.0);
  EXPECT_EQ(checkFrame(seq, 0, 240, 320), 4740);  // JPEG colour, PNG depth
}

TEST(TumSequenceRealData, SevenScenesKitchen) {
  TESSERA_REQUIRE_DATA(dir, "7scenes-kitchen-1000");
  const TumSequence seq(dir);
  ASSERT_EQ(seq.size(), 1000u);
  EXPECT_EQ(seq.frame(0).stamp, 0.0);
  EXPECT_EQ(seq.frame(1).stamp, 0.033333);
  EXPECT_EQ(seq.frame(999).stamp, 33.3);
  EXPECT_DOUBLE_EQ(seq.duration(), 33.3);
  EXPECT_NEAR(seq.frameRate(), 30.0, 1e-9);
  EXPECT_TRUE(seq.association().from_file);
  EXPECT_EQ(seq.association().file, dir + "/associations.txt");
  EXPECT_EQ(seq.intrinsics().source, IntrinsicsSource::kCameraIntrinsicsTxt);
  expectIntrinsics(seq.intrinsics().K, 585.0, 585.0, 320.0, 240.0);
  EXPECT_EQ(seq.depthScale(), 1000.0);  // millimetres, detected from camera-intrinsics.txt
  EXPECT_EQ(seq.groundTruthInfo().mode, GroundTruthMode::kByStamp);
  EXPECT_EQ(seq.groundTruthInfo().covered, 1000u);
  for (const TumFrameInfo& f : seq.frames()) {
    ASSERT_TRUE(f.groundtruth.has_value());
    EXPECT_EQ(*f.groundtruth_stamp, f.stamp);  // synthetic stamps, identical in both files
  }
  expectTranslation(*seq.frame(0).groundtruth, -0.3404563, 0.0164698, 0.2965692);
  expectTranslation(*seq.frame(999).groundtruth, -0.1449089, -0.0770810, 0.4919599);
  EXPECT_EQ(checkFrame(seq, 0, 240, 320), 1382);
  EXPECT_FLOAT_EQ(seq.loadFrame(0).depth.at<float>(240, 320), 1.382f);
}

TEST(TumSequenceRealData, OverridesWinAndAreReported) {
  TESSERA_REQUIRE_DATA(dir, "7scenes-kitchen-1000");
  TumSequenceOptions opt;
  opt.depth_scale = 5000.0;
  opt.intrinsics_preset = "tum-fr1";
  opt.groundtruth_mode = GroundTruthMode::kNone;
  const TumSequence seq(dir, opt);
  EXPECT_EQ(seq.depthScale(), 5000.0);
  EXPECT_EQ(seq.depthScaleSource(), "option");
  EXPECT_EQ(seq.intrinsics().source, IntrinsicsSource::kOverride);
  EXPECT_EQ(seq.intrinsics().K, core::Intrinsics::preset("tum-fr1"));
  EXPECT_EQ(seq.groundTruthInfo().covered, 0u);
  EXPECT_TRUE(seq.groundTruth().empty());
  EXPECT_FALSE(seq.frame(0).groundtruth.has_value());
}

}  // namespace
}  // namespace tessera::datasets
