// TumSequence on sequences generated in temp folders: exact values, discovery rules, and one
// clear core::InputError naming the file and line or frame for each kind of bad input.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <random>
#include <string>
#include <vector>

#include "datasets/tum_sequence.h"
#include "slam/core/error.h"
#include "tests/testing/test_data.h"

namespace tessera::datasets {
namespace {

namespace fs = std::filesystem;

constexpr int kW = 4, kH = 3;  // tiny images: every property below is per pixel or per file

void writeFile(const std::string& path, const std::string& content) {
  std::ofstream(path, std::ios::binary) << content;
}

cv::Mat colourImage(int seed) {
  cv::Mat m(kH, kW, CV_8UC3);
  for (int r = 0; r < kH; ++r) {
    for (int c = 0; c < kW; ++c) {
      m.at<cv::Vec3b>(r, c) = cv::Vec3b(static_cast<uchar>(10 + seed), static_cast<uchar>(20 + c),
                                        static_cast<uchar>(30 + r));  // B, G, R
    }
  }
  return m;
}

cv::Mat depthImage(int seed) {
  cv::Mat m(kH, kW, CV_16UC1);
  for (int r = 0; r < kH; ++r) {
    for (int c = 0; c < kW; ++c) {
      m.at<std::uint16_t>(r, c) = static_cast<std::uint16_t>(1000 * (seed + 1) + 10 * r + c);
    }
  }
  m.at<std::uint16_t>(0, 0) = 0;      // no reading
  m.at<std::uint16_t>(0, 1) = 65535;  // 7-Scenes' "no reading"
  return m;
}

// A valid sequence of `n` frames: rgb at t = 1 + i, depth 5 ms later, intrinsics.yaml sized for
// the tiny images. Returns the folder.
std::string makeSequence(int n = 3, const std::string& tag = "seq") {
  const std::string dir = testing::makeTempDir(tag);
  fs::create_directories(dir + "/rgb");
  fs::create_directories(dir + "/depth");
  std::string rgb = "# color images\n# timestamp filename\n";
  std::string depth = "# depth maps\n# timestamp filename\n";
  for (int i = 0; i < n; ++i) {
    const std::string name = std::to_string(i + 1) + ".png";
    cv::imwrite(dir + "/rgb/" + name, colourImage(i));
    cv::imwrite(dir + "/depth/" + name, depthImage(i));
    rgb += std::to_string(i + 1) + ".000000 rgb/" + name + "\n";
    depth += std::to_string(i + 1) + ".005000 depth/" + name + "\n";
  }
  writeFile(dir + "/rgb.txt", rgb);
  writeFile(dir + "/depth.txt", depth);
  writeFile(dir + "/intrinsics.yaml", "fx: 5\nfy: 6\ncx: 1.5\ncy: 1\nwidth: 4\nheight: 3\n");
  return dir;
}

// The InputError `fn` throws; fails the test when it throws nothing (or something else).
template <typename Fn>
core::InputError inputError(Fn fn) {
  try {
    fn();
  } catch (const core::InputError& e) {
    return e;
  }
  ADD_FAILURE() << "expected a core::InputError";
  return core::InputError("", "");
}

core::InputError openError(const std::string& dir, const TumSequenceOptions& opt = {}) {
  return inputError([&] { TumSequence seq(dir, opt); });
}

core::InputError loadError(const std::string& dir, std::size_t frame) {
  const TumSequence seq(dir);
  return inputError([&] { seq.loadFrame(frame); });
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(TumSequenceSynthetic, ValuesOfAValidSequence) {
  const std::string dir = makeSequence(3);
  const TumSequence seq(dir);
  ASSERT_EQ(seq.size(), 3u);
  EXPECT_FALSE(seq.association().from_file);
  EXPECT_EQ(seq.association().describe(), "TUM rule |dt| < 0.02 s: 3 pairs of 3 rgb / 3 depth");
  EXPECT_EQ(seq.frame(1).stamp, 2.0);
  EXPECT_EQ(seq.frame(1).depth_stamp, 2.005);
  EXPECT_EQ(seq.duration(), 2.0);
  EXPECT_EQ(seq.frameRate(), 1.0);
  EXPECT_EQ(seq.intrinsics().source, IntrinsicsSource::kIntrinsicsYaml);
  EXPECT_EQ(seq.intrinsics().K.fx, 5.0);
  EXPECT_EQ(seq.depthScale(), 5000.0);
  EXPECT_EQ(seq.groundTruthInfo().mode, GroundTruthMode::kNone);
  const TumFrame f = seq.loadFrame(2);
  EXPECT_EQ(f.stamp, 3.0);
  // Colour comes back in OpenCV's BGR order, exactly as written.
  EXPECT_EQ(f.rgb.at<cv::Vec3b>(2, 3), cv::Vec3b(12, 23, 32));
  EXPECT_EQ(cv::norm(f.rgb, colourImage(2), cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(f.depth_raw, depthImage(2), cv::NORM_INF), 0.0);
  EXPECT_EQ(f.depth.at<float>(0, 0), 0.0f);  // raw 0
  EXPECT_EQ(f.depth.at<float>(0, 1), 0.0f);  // raw 65535
  EXPECT_EQ(f.depth.at<float>(2, 3), static_cast<float>(3023 / 5000.0));
  EXPECT_THROW(seq.loadFrame(3), core::ParameterError);
}

TEST(TumSequenceSynthetic, SaturatedDepthCanBeKept) {
  const std::string dir = makeSequence(1);
  TumSequenceOptions opt;
  opt.saturated_depth_is_invalid = false;
  opt.depth_scale = 1000.0;
  const TumFrame f = TumSequence(dir, opt).loadFrame(0);
  EXPECT_EQ(f.depth.at<float>(0, 1), static_cast<float>(65.535));
  EXPECT_EQ(f.depth.at<float>(1, 2), static_cast<float>(1.012));
}

TEST(TumSequenceSynthetic, TumRuleDropsUnmatchedImagesOneToOne) {
  const std::string dir = makeSequence(3);
  // Depth 2 moves 30 ms away (no partner, dropped); an extra depth at 1.010 competes with 1.005
  // for rgb 1 and loses (greedy by |dt|, one-to-one).
  writeFile(dir + "/depth.txt",
            "1.005 depth/1.png\n1.010 depth/2.png\n2.030 depth/2.png\n3.005 depth/3.png\n");
  const TumSequence seq(dir);
  ASSERT_EQ(seq.size(), 2u);
  EXPECT_EQ(seq.frame(0).depth_stamp, 1.005);
  EXPECT_EQ(seq.frame(1).stamp, 3.0);
  EXPECT_EQ(seq.frame(1).rgb_list_index, 2u);
}

TEST(TumSequenceSynthetic, GroundTruthByStampIsNearestWithinInclusiveThreshold) {
  const std::string dir = makeSequence(3);
  // Binary-exact stamps: frame 1 is exactly 1/32 s from its pose, frame 2 is 1/16 s away.
  writeFile(dir + "/groundtruth.txt",
            "# t tx ty tz qx qy qz qw\n"
            "0.5 9 9 9 0 0 0 1\n"
            "1.03125 1 2 3 0 0 0 1\n"
            "2.0625 4 5 6 0 0 0 1\n");
  TumSequenceOptions opt;
  opt.groundtruth_max_difference = 0.03125;
  const TumSequence seq(dir, opt);
  EXPECT_EQ(seq.groundTruthInfo().mode, GroundTruthMode::kByStamp);
  EXPECT_EQ(seq.groundTruthInfo().poses, 3u);
  EXPECT_EQ(seq.groundTruthInfo().covered, 1u);
  ASSERT_TRUE(seq.frame(0).groundtruth.has_value());
  EXPECT_EQ(seq.frame(0).groundtruth->translation(), core::Vec3(1, 2, 3));
  EXPECT_EQ(*seq.frame(0).groundtruth_stamp, 1.03125);
  EXPECT_FALSE(seq.frame(1).groundtruth.has_value());
  EXPECT_FALSE(seq.frame(2).groundtruth.has_value());
  const core::Trajectory at = seq.groundTruthAtFrames();
  ASSERT_EQ(at.size(), 1u);
  EXPECT_EQ(at[0].stamp, 1.0);
  EXPECT_TRUE(seq.loadFrame(0).groundtruth.has_value());
}

TEST(TumSequenceSynthetic, GroundTruthByOrder) {
  const std::string dir = makeSequence(3);
  writeFile(dir + "/truth_cam_poses.txt",
            "100.5\t1\t0\t0\t0\t0\t0\t1\t\n200.5\t2\t0\t0\t0\t0\t0\t1\t\n"
            "300.5\t3\t0\t0\t0\t0\t0\t1\t\n");
  const TumSequence seq(dir);
  EXPECT_EQ(seq.groundTruthInfo().mode, GroundTruthMode::kByOrder);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(seq.frame(i).groundtruth->translation().x(), static_cast<double>(i + 1));
    EXPECT_EQ(*seq.frame(i).groundtruth_stamp, 100.0 * (i + 1) + 0.5);
  }
  // groundtruth.txt, when present, wins and is matched by stamp.
  writeFile(dir + "/groundtruth.txt", "2 7 7 7 0 0 0 1\n");
  const TumSequence with_gt(dir);
  EXPECT_EQ(with_gt.groundTruthInfo().mode, GroundTruthMode::kByStamp);
  EXPECT_EQ(with_gt.groundTruthInfo().covered, 1u);
  // Wrong line count for by-order matching.
  fs::remove(dir + "/groundtruth.txt");
  writeFile(dir + "/truth_cam_poses.txt", "100 1 0 0 0 0 0 1\n200 2 0 0 0 0 0 1\n");
  const core::InputError e = openError(dir);
  EXPECT_EQ(e.where(), dir + "/truth_cam_poses.txt");
  EXPECT_TRUE(contains(e.what(), "2 poses for 3 images")) << e.what();
}

TEST(TumSequenceSynthetic, AssociationFileDiscoveryAndUse) {
  const std::string dir = makeSequence(3);
  // A complete association file that deliberately pairs rgb 3 with depth 2: it is used as is.
  writeFile(dir + "/rgbd_assoc.txt",
            "1.000000 rgb/1.png 1.005000 depth/1.png\n"
            "2.000000 rgb/2.png 2.005000 depth/2.png\n"
            "3.000000 rgb/3.png 2.005000 depth/2.png\n");
  const TumSequence seq(dir);
  EXPECT_TRUE(seq.association().from_file);
  EXPECT_EQ(seq.association().file, dir + "/rgbd_assoc.txt");
  EXPECT_EQ(seq.frame(2).depth_stamp, 2.005);
  // associations.txt comes first in the search order; a short one is ignored and reported.
  writeFile(dir + "/associations.txt", "1 rgb/1.png 1.005 depth/1.png\n");
  const TumSequence short_file(dir);
  EXPECT_FALSE(short_file.association().from_file);
  EXPECT_EQ(short_file.size(), 3u);
  EXPECT_EQ(short_file.association().ignored_file, dir + "/associations.txt");
  EXPECT_TRUE(contains(short_file.association().describe(), "ignored")) << "describe";
  // Given explicitly, it is used even though it is short.
  TumSequenceOptions opt;
  opt.association_file = "associations.txt";
  EXPECT_EQ(TumSequence(dir, opt).size(), 1u);
  // And use_association_file = false ignores every file.
  TumSequenceOptions none;
  none.use_association_file = false;
  EXPECT_EQ(TumSequence(dir, none).frame(2).depth_stamp, 3.005);
}

TEST(TumSequenceSynthetic, AssociationFileErrors) {
  const std::string dir = makeSequence(2);
  writeFile(dir + "/associate.txt", "1 rgb/1.png 1.005 depth/1.png\n2 rgb/2.png 2.005\n");
  core::InputError e = openError(dir);
  EXPECT_EQ(e.where(), dir + "/associate.txt:2");
  EXPECT_TRUE(contains(e.what(), "expected 4 columns")) << e.what();

  writeFile(dir + "/associate.txt",
            "1 rgb/1.png 1.005 depth/1.png\n2 rgb/9.png 2.005 depth/2.png\n");
  e = openError(dir);
  EXPECT_EQ(e.where(), dir + "/associate.txt:2");
  EXPECT_TRUE(contains(e.what(), "rgb image 2.000000 rgb/9.png is not listed in")) << e.what();

  writeFile(dir + "/associate.txt",
            "2 rgb/2.png 2.005 depth/2.png\n1 rgb/1.png 1.005 depth/1.png\n");
  e = openError(dir);
  EXPECT_EQ(e.where(), dir + "/associate.txt:2");
  EXPECT_TRUE(contains(e.what(), "sorted")) << e.what();
}

TEST(TumSequenceSynthetic, IntrinsicsDiscoveryOrderAndDepthScale) {
  const std::string dir = makeSequence(1);
  fs::remove(dir + "/intrinsics.yaml");
  // No file at all: the ROS default preset, reported as such.
  const TumSequence preset(dir);
  EXPECT_EQ(preset.intrinsics().source, IntrinsicsSource::kPreset);
  EXPECT_EQ(preset.intrinsics().K, core::Intrinsics::preset("tum-ros-default"));
  EXPECT_TRUE(contains(preset.intrinsics().describe(), "tum-ros-default"));
  // A size mismatch between images and intrinsics is an error at load time.
  const core::InputError e = inputError([&] { preset.loadFrame(0); });
  EXPECT_EQ(e.where(), dir + "/rgb/1.png: frame 0");
  EXPECT_TRUE(contains(e.what(), "image is 4x3 but the intrinsics")) << e.what();

  // *.yaml with Camera.fx, first by name among those that have the key.
  writeFile(dir + "/a.yaml", "something: 1\n");
  writeFile(dir + "/c.yaml",
            "%YAML:1.0\nCamera.fx: 300\nCamera.fy: 301\nCamera.cx: 2\n"
            "Camera.cy: 1\n");
  writeFile(dir + "/b.yaml",
            "%YAML:1.0\nCamera.fx: 200\nCamera.fy: 201\nCamera.cx: 2\n"
            "Camera.cy: 1\n");
  const TumSequence orb(dir);
  EXPECT_EQ(orb.intrinsics().source, IntrinsicsSource::kCameraYaml);
  EXPECT_EQ(orb.intrinsics().origin, dir + "/b.yaml");
  EXPECT_EQ(orb.intrinsics().K.fy, 201.0);

  // camera-intrinsics.txt beats the YAML files and switches the depth scale to millimetres.
  writeFile(dir + "/camera-intrinsics.txt", "7 0 1.5\n0 8 1\n0 0 1\n");
  const TumSequence seven(dir);
  EXPECT_EQ(seven.intrinsics().source, IntrinsicsSource::kCameraIntrinsicsTxt);
  EXPECT_EQ(seven.intrinsics().K.fx, 7.0);
  EXPECT_EQ(seven.intrinsics().K.cy, 1.0);
  EXPECT_EQ(seven.depthScale(), 1000.0);
  TumSequenceOptions scale;
  scale.depth_scale = 5000.0;
  EXPECT_EQ(TumSequence(dir, scale).depthScale(), 5000.0);

  // intrinsics.yaml beats everything found in the folder; an override beats intrinsics.yaml.
  writeFile(dir + "/intrinsics.yaml", "fx: 5\nfy: 6\ncx: 1.5\ncy: 1\nwidth: 4\nheight: 3\n");
  EXPECT_EQ(TumSequence(dir).intrinsics().source, IntrinsicsSource::kIntrinsicsYaml);
  TumSequenceOptions file;
  file.intrinsics_file = "camera-intrinsics.txt";
  const TumSequence overridden(dir, file);
  EXPECT_EQ(overridden.intrinsics().source, IntrinsicsSource::kOverride);
  EXPECT_EQ(overridden.intrinsics().K.fy, 8.0);

  // A malformed file found by the search is an error, not a silent fall-through.
  fs::remove(dir + "/intrinsics.yaml");
  writeFile(dir + "/camera-intrinsics.txt", "7 0 1.5\n0 8\n0 0 1\n");
  const core::InputError bad = openError(dir);
  EXPECT_EQ(bad.where(), dir + "/camera-intrinsics.txt:2");
  writeFile(dir + "/camera-intrinsics.txt", "7 0.5 1.5\n0 8 1\n0 0 1\n");
  EXPECT_TRUE(contains(openError(dir).what(), "not a pinhole camera matrix"));
}

TEST(TumSequenceSynthetic, MissingListsAndFolder) {
  const std::string dir = makeSequence(1);
  fs::remove(dir + "/depth.txt");
  core::InputError e = openError(dir);
  EXPECT_EQ(std::string(e.what()), dir + "/depth.txt: cannot open file (missing or unreadable)");
  fs::remove(dir + "/rgb.txt");
  e = openError(dir);
  EXPECT_EQ(e.where(), dir + "/rgb.txt");
  e = openError(dir + "/absent");
  EXPECT_EQ(std::string(e.what()), dir + "/absent: sequence folder does not exist");
}

TEST(TumSequenceSynthetic, ListErrorsNameFileAndLine) {
  struct Case {
    std::string rgb_txt;
    int line;
    std::string what;
  };
  const Case cases[] = {
      {"# c\n1 rgb/1.png\n3 rgb/3.png\n2 rgb/2.png\n", 4,
       "stamp 2.000000 is smaller than the stamp of line 3 (stamps must be sorted and unique)"},
      {"1 rgb/1.png\n2 rgb/2.png\n2 rgb/3.png\n", 3,
       "stamp 2.000000 repeats the stamp of line 2 (stamps must be sorted and unique)"},
      {"1 rgb/1.png\nt2 rgb/2.png\n", 2, "column 1 is not a number: 't2'"},
      {"1 rgb/1.png\nnan rgb/2.png\n", 2, "column 1 is not a finite stamp"},
      {"1 rgb/1.png\n2 rgb/2.png extra\n", 2, "expected 2 columns (timestamp filename), found 3"},
      {"1\n", 1, "expected 2 columns (timestamp filename), found 1"},
  };
  for (const Case& c : cases) {
    const std::string dir = makeSequence(3);
    writeFile(dir + "/rgb.txt", c.rgb_txt);
    const core::InputError e = openError(dir);
    EXPECT_EQ(e.where(), dir + "/rgb.txt:" + std::to_string(c.line)) << c.rgb_txt;
    EXPECT_EQ(std::string(e.what()), e.where() + ": " + c.what) << c.rgb_txt;
  }
}

TEST(TumSequenceSynthetic, EmptyListsAndNoPairs) {
  const std::string dir = makeSequence(2);
  writeFile(dir + "/rgb.txt", "# color images\n# timestamp filename\n");
  core::InputError e = openError(dir);
  EXPECT_EQ(std::string(e.what()), dir + "/rgb.txt: no images listed (empty list)");
  writeFile(dir + "/rgb.txt", "1 rgb/1.png\n2 rgb/2.png\n");
  writeFile(dir + "/depth.txt", "");
  e = openError(dir);
  EXPECT_EQ(e.where(), dir + "/depth.txt");
  writeFile(dir + "/depth.txt", "1.5 depth/1.png\n");
  e = openError(dir);
  EXPECT_EQ(e.where(), dir);
  EXPECT_TRUE(contains(e.what(), "no rgb/depth pair has |dt| < 0.02 s")) << e.what();
}

TEST(TumSequenceSynthetic, ListedImageMissing) {
  const std::string dir = makeSequence(3);
  fs::remove(dir + "/rgb/2.png");
  core::InputError e = openError(dir);
  EXPECT_EQ(std::string(e.what()),
            dir + "/rgb.txt:4: listed image file does not exist: " + dir + "/rgb/2.png");
  cv::imwrite(dir + "/rgb/2.png", colourImage(1));
  fs::remove(dir + "/depth/3.png");
  e = openError(dir);
  EXPECT_EQ(e.where(), dir + "/depth.txt:5");
  // Deleted after opening: reported when the frame is loaded.
  cv::imwrite(dir + "/depth/3.png", depthImage(2));
  const TumSequence seq(dir);
  fs::remove(dir + "/depth/3.png");
  e = inputError([&] { seq.loadFrame(2); });
  EXPECT_EQ(std::string(e.what()), dir + "/depth/3.png: frame 2: image file does not exist");
}

TEST(TumSequenceSynthetic, CorruptImages) {
  const std::string dir = makeSequence(3);
  std::mt19937 rng(7);
  std::string noise(2000, '\0');
  for (char& c : noise) c = static_cast<char>(rng() & 0xff);
  writeFile(dir + "/rgb/2.png", noise);
  core::InputError e = loadError(dir, 1);
  EXPECT_EQ(e.where(), dir + "/rgb/2.png: frame 1");
  EXPECT_TRUE(contains(e.what(), "cannot decode image")) << e.what();
  // A PNG cut in half is corrupt too (a header alone must not pass as an image).
  std::ifstream in(dir + "/depth/3.png", std::ios::binary);
  const std::string png((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  writeFile(dir + "/depth/3.png", png.substr(0, png.size() / 2));
  e = loadError(dir, 2);
  EXPECT_EQ(e.where(), dir + "/depth/3.png: frame 2");
  EXPECT_TRUE(contains(e.what(), "cannot decode image")) << e.what();
  writeFile(dir + "/depth/1.png", "");
  e = loadError(dir, 0);
  EXPECT_EQ(std::string(e.what()), dir + "/depth/1.png: frame 0: image file is empty");
}

TEST(TumSequenceSynthetic, DepthMustBe16BitSingleChannel) {
  const std::string dir = makeSequence(2);
  cv::Mat eight(kH, kW, CV_8UC1, cv::Scalar(100));
  cv::imwrite(dir + "/depth/2.png", eight);
  core::InputError e = loadError(dir, 1);
  EXPECT_EQ(std::string(e.what()),
            dir + "/depth/2.png: frame 1: depth image must be 16-bit unsigned, found 8-bit");
  cv::Mat three(kH, kW, CV_16UC3, cv::Scalar(1, 2, 3));
  cv::imwrite(dir + "/depth/2.png", three);
  e = loadError(dir, 1);
  EXPECT_EQ(std::string(e.what()),
            dir + "/depth/2.png: frame 1: depth image must have 1 channel, found 3");
}

TEST(TumSequenceSynthetic, RgbDepthSizeMismatch) {
  const std::string dir = makeSequence(2);
  cv::imwrite(dir + "/depth/2.png", cv::Mat(kH + 1, kW, CV_16UC1, cv::Scalar(7)));
  const core::InputError e = loadError(dir, 1);
  EXPECT_EQ(std::string(e.what()),
            dir + "/depth/2.png: frame 1: depth image is 4x4 but the colour image is 4x3");
}

TEST(TumSequenceSynthetic, JpegColourAndGreyPng) {
  const std::string dir = makeSequence(2);
  cv::imwrite(dir + "/rgb/1.jpg", colourImage(0));
  cv::imwrite(dir + "/rgb/2.png", cv::Mat(kH, kW, CV_8UC1, cv::Scalar(77)));
  writeFile(dir + "/rgb.txt", "1 rgb/1.jpg\n2 rgb/2.png\n");
  const TumSequence seq(dir);
  const TumFrame jpeg = seq.loadFrame(0);
  EXPECT_EQ(jpeg.rgb.type(), CV_8UC3);
  EXPECT_EQ(jpeg.rgb.size(), cv::Size(kW, kH));
  // JPEG is lossy: close to, not equal to, what was written.
  EXPECT_LE(cv::norm(jpeg.rgb, colourImage(0), cv::NORM_INF), 12.0);
  const TumFrame grey = seq.loadFrame(1);
  EXPECT_EQ(grey.rgb.type(), CV_8UC3);
  EXPECT_EQ(grey.rgb.at<cv::Vec3b>(1, 1), cv::Vec3b(77, 77, 77));
}

TEST(TumSequenceSynthetic, InvalidOptions) {
  const std::string dir = makeSequence(1);
  TumSequenceOptions opt;
  opt.max_difference = 0.0;
  EXPECT_THROW(TumSequence(dir, opt), core::ParameterError);
  opt = {};
  opt.intrinsics_preset = "tum-fr1";
  opt.intrinsics_file = "intrinsics.yaml";
  EXPECT_THROW(TumSequence(dir, opt), core::ParameterError);
  opt = {};
  opt.intrinsics_preset = "no-such-camera";
  EXPECT_THROW(TumSequence(dir, opt), core::ParameterError);
  opt = {};
  opt.groundtruth_mode = GroundTruthMode::kByStamp;  // requested, but there is none
  EXPECT_EQ(openError(dir, opt).where(), dir);
}

// A raw TUM freiburg3 or Bonn folder ships no intrinsics file: its name says which calibration
// it needs (a wrong guess biases every metric silently). Files in the folder still win.
TEST(TumSequenceSynthetic, IntrinsicsNamedByTheFolder) {
  EXPECT_EQ(presetForFolderName("/data/rgbd_dataset_freiburg3_walking_xyz"), "tum-fr3");
  EXPECT_EQ(presetForFolderName("/data/rgbd_dataset_freiburg3_walking_xyz/"), "tum-fr3");
  EXPECT_EQ(presetForFolderName("TUM-FR3-Sitting"), "tum-fr3");
  EXPECT_EQ(presetForFolderName("/data/rgbd_bonn_balloon2"), "bonn");
  // freiburg1/2 keep the fallback (TUM's recommendation for their pre-registered depth), and
  // only whole words count, in the last component only.
  EXPECT_EQ(presetForFolderName("/data/rgbd_dataset_freiburg1_desk"), "");
  EXPECT_EQ(presetForFolderName("/data/rgbd_dataset_freiburg2_xyz"), "");
  EXPECT_EQ(presetForFolderName("/data/afr3b"), "");
  EXPECT_EQ(presetForFolderName("/bonn/kitchen"), "");
  EXPECT_EQ(presetForFolderName(""), "");

  const std::string fr3 = makeSequence(1, "rgbd_dataset_freiburg3_walking_xyz");
  fs::remove(fr3 + "/intrinsics.yaml");
  const TumSequence a(fr3);
  EXPECT_EQ(a.intrinsics().source, IntrinsicsSource::kFolderName);
  EXPECT_EQ(a.intrinsics().origin, "tum-fr3");
  EXPECT_EQ(a.intrinsics().K, core::Intrinsics::preset("tum-fr3"));
  EXPECT_TRUE(contains(a.intrinsics().describe(), "preset tum-fr3 (named by the folder"))
      << a.intrinsics().describe();
  EXPECT_EQ(a.depthScale(), 5000.0);

  const std::string bonn = makeSequence(1, "rgbd_bonn_crowd");
  fs::remove(bonn + "/intrinsics.yaml");
  EXPECT_EQ(TumSequence(bonn).intrinsics().K, core::Intrinsics::preset("bonn"));
  EXPECT_EQ(TumSequence(bonn).depthScale(), 5000.0);
  // An ORB-SLAM camera file in the folder wins over the name, an override over both.
  writeFile(bonn + "/cam.yaml",
            "%YAML:1.0\nCamera.fx: 200\nCamera.fy: 201\nCamera.cx: 2\nCamera.cy: 1\n");
  EXPECT_EQ(TumSequence(bonn).intrinsics().source, IntrinsicsSource::kCameraYaml);
  TumSequenceOptions o;
  o.intrinsics_preset = "tum-fr1";
  EXPECT_EQ(TumSequence(bonn, o).intrinsics().K, core::Intrinsics::preset("tum-fr1"));
}

}  // namespace
}  // namespace tessera::datasets
