// The `tessera info` text: exact lines on a real folder, and the full check finding a corrupt
// frame that opening alone does not decode.
#include "datasets/sequence_summary.h"

#include <gtest/gtest.h>

#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <vector>

#include "slam/core/error.h"
#include "tests/testing/test_data.h"

namespace tessera::datasets {
namespace {

TEST(SequenceSummary, Fr1Desk9) {
  TESSERA_REQUIRE_DATA(dir, "tum-fr1-desk-9");
  const TumSequence seq(dir);
  const SequenceSummary s = summarizeSequence(seq);
  EXPECT_EQ(s.frames, 9u);
  EXPECT_EQ(s.width, 640);
  EXPECT_EQ(s.height, 480);
  // 52010 of the 307200 pixels of frame 0's depth are 0 (counted with a separate PNG decoder).
  EXPECT_DOUBLE_EQ(s.valid_depth_fraction, (307200.0 - 52010.0) / 307200.0);
  EXPECT_EQ(s.frames_checked, 0u);
  const std::string text = formatSequenceSummary(seq, s);
  const std::string expected_lines[] = {
      "frames 9\n",
      "first_stamp 1305031453.359684\n",
      "last_stamp 1305031453.627706\n",
      "duration 0.268022 s\n",
      "fps 29.848\n",
      "image_size 640x480\n",
      "intrinsics fx 525 fy 525 cx 319.5 cy 239.5 (640x480)\n",
      "intrinsics_source preset tum-ros-default (no intrinsics file in the folder)\n",
      "depth_scale 5000 (auto: TUM default)\n",
      "frame0_valid_depth 83.1 %\n",
      "ground_truth_coverage 9/9 frames (100.0 %)\n",
  };
  for (const std::string& l : expected_lines) {
    EXPECT_NE(text.find(l), std::string::npos) << "missing line: " << l << "in:\n" << text;
  }
}

TEST(SequenceSummary, CheckAllFramesFindsACorruptFrame) {
  const std::string dir = testing::makeTempDir("summary");
  cv::Mat rgb(2, 2, CV_8UC3, cv::Scalar(1, 2, 3));
  cv::Mat depth(2, 2, CV_16UC1, cv::Scalar(5000));
  std::ofstream(dir + "/rgb.txt") << "1 a.png\n2 b.png\n";
  std::ofstream(dir + "/depth.txt") << "1 da.png\n2 db.png\n";
  std::ofstream(dir + "/intrinsics.yaml")
      << "fx: 2\nfy: 2\ncx: 0.5\ncy: 0.5\nwidth: 2\nheight: 2\n";
  cv::imwrite(dir + "/a.png", rgb);
  cv::imwrite(dir + "/da.png", depth);
  cv::imwrite(dir + "/db.png", depth);
  std::ofstream(dir + "/b.png") << "not a png";
  const TumSequence seq(dir);
  const SequenceSummary s = summarizeSequence(seq);
  EXPECT_EQ(s.valid_depth_fraction, 1.0);
  EXPECT_EQ(s.fps, 1.0);
  try {
    summarizeSequence(seq, true);
    ADD_FAILURE() << "corrupt frame 1 not found";
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.where(), dir + "/b.png: frame 1");
  }
}

// The full check hands every decoded frame to the caller's visitor, in order (tessera info counts
// repeated frames with it); the quick summary decodes frame 0 only and calls nobody.
TEST(SequenceSummary, TheFullCheckShowsEveryFrameToTheVisitor) {
  const std::string dir = testing::makeTempDir("summary-visit");
  std::ofstream(dir + "/rgb.txt") << "1 a.png\n2 a.png\n3 c.png\n";
  std::ofstream(dir + "/depth.txt") << "1 da.png\n2 da.png\n3 dc.png\n";
  std::ofstream(dir + "/intrinsics.yaml")
      << "fx: 2\nfy: 2\ncx: 0.5\ncy: 0.5\nwidth: 2\nheight: 2\n";
  cv::imwrite(dir + "/a.png", cv::Mat(2, 2, CV_8UC3, cv::Scalar(1, 2, 3)));
  cv::imwrite(dir + "/c.png", cv::Mat(2, 2, CV_8UC3, cv::Scalar(9, 9, 9)));
  cv::imwrite(dir + "/da.png", cv::Mat(2, 2, CV_16UC1, cv::Scalar(5000)));
  cv::imwrite(dir + "/dc.png", cv::Mat(2, 2, CV_16UC1, cv::Scalar(6000)));
  const TumSequence seq(dir);
  std::vector<std::size_t> seen;
  std::vector<float> depth;
  auto visit = [&](std::size_t i, const TumFrame& f) {
    seen.push_back(i);
    depth.push_back(f.depth.at<float>(0, 0));
  };
  summarizeSequence(seq, false, visit);
  EXPECT_TRUE(seen.empty());
  const SequenceSummary s = summarizeSequence(seq, true, visit);
  EXPECT_EQ(s.frames_checked, 3u);
  EXPECT_EQ(seen, (std::vector<std::size_t>{0, 1, 2}));
  EXPECT_EQ(depth, (std::vector<float>{1.0f, 1.0f, 1.2f}));
}

}  // namespace
}  // namespace tessera::datasets
