// Segmentation IoU on hand-made label images whose values were computed by hand, the matching
// rules (Hungarian vs Co-Fusion's greedy argmax), folder reading, and every input error.
#include "eval/segmentation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "eval/image_folder.h"
#include "eval/label_image.h"
#include "eval/segmentation_folders.h"
#include "slam/core/error.h"
#include "tests/testing/test_data.h"

namespace tessera::eval {
namespace {

namespace fs = std::filesystem;
constexpr int U = 65535;  // "not labelled"

cv::Mat labels(int rows, int cols, std::initializer_list<int> values) {
  cv::Mat m(rows, cols, CV_16UC1);
  auto it = values.begin();
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) m.at<std::uint16_t>(r, c) = static_cast<std::uint16_t>(*it++);
  }
  return m;
}

// Frame A (4x4): GT objects 1 (top right) and 2 (bottom left); prediction 5 spills one pixel
// left of object 1, prediction 7 spills one pixel right of object 2, and the bottom-left pair
// of pixels is unlabelled (65535).
SegmentationFrame frameA() {
  SegmentationFrame f;
  f.name = "A";
  f.gt = labels(4, 4,
                {0, 0, 1, 1,  //
                 0, 0, 1, 1,  //
                 2, 2, 0, 0,  //
                 2, 2, 0, 0});
  f.pred = labels(4, 4,
                  {0, 5, 5, 5,  //
                   0, 0, 5, 5,  //
                   7, 7, 7, 0,  //
                   U, U, 0, 0});
  return f;
}

// Frame B: object 1 is missed. Frame C: nothing dynamic at all (U = 0, no per-frame IoU).
SegmentationFrame frameB() {
  SegmentationFrame f;
  f.name = "B";
  f.gt = labels(2, 2, {1, 0, 0, 0});
  f.pred = labels(2, 2, {0, 0, 0, 0});
  return f;
}
SegmentationFrame frameC() {
  SegmentationFrame f;
  f.name = "C";
  f.gt = labels(2, 2, {0, 0, 0, 0});
  f.pred = labels(2, 2, {0, 0, 0, 0});
  return f;
}

TEST(Segmentation, HandComputedValuesDefaultRule) {
  const SegmentationResult r = computeSegmentation({frameA(), frameB(), frameC()});
  EXPECT_EQ(r.frames, 3u);
  // A: 16 - 2 unlabelled pixels; B and C: 4 each.
  EXPECT_EQ(r.counted_pixels, 22u);
  ASSERT_EQ(r.per_frame.size(), 3u);
  EXPECT_EQ(r.per_frame[0].intersection, 6u);  // object pixels predicted dynamic
  EXPECT_EQ(r.per_frame[0].union_count, 8u);   // + the two spilled pixels
  EXPECT_EQ(r.per_frame[0].iou(), 0.75);
  EXPECT_EQ(r.per_frame[1].iou(), 0.0);
  EXPECT_TRUE(std::isnan(r.per_frame[2].iou()));
  EXPECT_EQ(r.dynamic_intersection, 6u);
  EXPECT_EQ(r.dynamic_union, 9u);
  EXPECT_DOUBLE_EQ(r.dynamic_iou_pooled, 6.0 / 9.0);
  EXPECT_EQ(r.frames_with_union, 2u);
  EXPECT_EQ(r.dynamic_iou_mean, 0.375);  // (0.75 + 0) / 2, frame C excluded

  // Pooled per-object: pred 5 has 5 px, GT 1 has 4 + 1 px, overlap 4 -> 4 / 6.
  // Pred 7 has 3 px, GT 2 has 2 counted px, overlap 2 -> 2 / 3.
  EXPECT_EQ(r.pred_ids, (std::vector<int>{5, 7}));
  EXPECT_EQ(r.gt_ids, (std::vector<int>{1, 2}));
  ASSERT_EQ(r.iou.rows(), 2);
  ASSERT_EQ(r.iou.cols(), 2);
  EXPECT_DOUBLE_EQ(r.iou(0, 0), 4.0 / 6.0);
  EXPECT_DOUBLE_EQ(r.iou(1, 1), 2.0 / 3.0);
  EXPECT_EQ(r.iou(0, 1), 0.0);
  EXPECT_EQ(r.iou(1, 0), 0.0);
  ASSERT_EQ(r.hungarian.size(), 2u);
  EXPECT_EQ(r.hungarian[0].gt_id, 1);
  EXPECT_EQ(r.hungarian[0].pred_id, 5);
  EXPECT_EQ(r.hungarian[1].gt_id, 2);
  EXPECT_EQ(r.hungarian[1].pred_id, 7);
  EXPECT_DOUBLE_EQ(r.hungarian_mean_iou, 2.0 / 3.0);
  EXPECT_EQ(r.greedy[0].pred_id, 5);
  EXPECT_EQ(r.greedy[1].pred_id, 7);
  EXPECT_DOUBLE_EQ(r.greedy_mean_iou, 2.0 / 3.0);
}

TEST(Segmentation, AllPixelsCountsUnlabelledAsStatic) {
  SegmentationOptions opt;
  opt.all_pixels = true;
  const SegmentationResult r = computeSegmentation({frameA()}, opt);
  EXPECT_EQ(r.counted_pixels, 16u);
  EXPECT_EQ(r.dynamic_intersection, 6u);
  EXPECT_EQ(r.dynamic_union, 10u);  // the two unlabelled object-2 pixels are now misses
  EXPECT_EQ(r.dynamic_iou_pooled, 0.6);
  EXPECT_DOUBLE_EQ(r.iou(1, 1), 2.0 / 5.0);  // object 2 now has 4 px: 2 / (3 + 4 - 2)
}

TEST(Segmentation, ValidDepthMaskSelectsPixels) {
  // Depth is missing in column 0; the unlabelled pixel at (3, 1) has depth, so it counts (as a
  // static prediction, a miss of object 2).
  SegmentationFrame f = frameA();
  f.valid = labels(4, 4,
                   {0, 900, 900, 900,  //
                    0, 900, 900, 900,  //
                    0, 900, 900, 900,  //
                    0, 900, 900, 900});
  SegmentationResult r = computeSegmentation({f});
  EXPECT_EQ(r.counted_pixels, 12u);
  EXPECT_EQ(r.dynamic_intersection, 5u);
  EXPECT_EQ(r.dynamic_union, 8u);
  EXPECT_EQ(r.dynamic_iou_pooled, 0.625);

  f.valid.convertTo(f.valid, CV_8U, 1.0 / 900.0);  // an 8-bit 0/1 mask means the same
  r = computeSegmentation({f});
  EXPECT_EQ(r.counted_pixels, 12u);
  EXPECT_EQ(r.dynamic_iou_pooled, 0.625);

  SegmentationOptions all;
  all.all_pixels = true;
  EXPECT_EQ(computeSegmentation({f}, all).counted_pixels, 16u);
}

TEST(Segmentation, GreedyArgmaxDiffersFromHungarian) {
  // One row: GT 1 covers pixels 0-5, GT 2 pixels 6-7. Pred 10 covers 0-2 and 6, pred 20 3-5.
  SegmentationFrame f;
  f.name = "crafted";
  f.gt = labels(1, 10, {1, 1, 1, 1, 1, 1, 2, 2, 0, 0});
  f.pred = labels(1, 10, {10, 10, 10, 20, 20, 20, 10, 0, 0, 0});
  const SegmentationResult r = computeSegmentation({f});
  // IoU(10,1) = 3/7, IoU(10,2) = 1/5, IoU(20,1) = 3/6, IoU(20,2) = 0.
  EXPECT_DOUBLE_EQ(r.iou(0, 0), 3.0 / 7.0);
  EXPECT_DOUBLE_EQ(r.iou(0, 1), 1.0 / 5.0);
  EXPECT_DOUBLE_EQ(r.iou(1, 0), 0.5);
  EXPECT_EQ(r.iou(1, 1), 0.0);
  // Greedy: both estimates choose object 1; 20 wins it, object 2 is left unmatched.
  ASSERT_EQ(r.greedy_per_estimate.size(), 2u);
  EXPECT_EQ(r.greedy_per_estimate[0].pred_id, 10);
  EXPECT_EQ(r.greedy_per_estimate[0].gt_id, 1);
  EXPECT_EQ(r.greedy_per_estimate[1].gt_id, 1);
  EXPECT_EQ(r.greedy[0].pred_id, 20);
  EXPECT_EQ(r.greedy[1].pred_id, -1);
  EXPECT_EQ(r.greedy[1].iou, 0.0);
  EXPECT_DOUBLE_EQ(r.greedy_mean_iou, 0.25);
  // Hungarian: 20 -> 1 and 10 -> 2 (total 0.7 beats 3/7 + 0).
  EXPECT_EQ(r.hungarian[0].pred_id, 20);
  EXPECT_EQ(r.hungarian[1].pred_id, 10);
  EXPECT_DOUBLE_EQ(r.hungarian_mean_iou, 0.35);
  EXPECT_EQ(r.hungarianEstimateToGt(), (std::map<int, int>{{10, 2}, {20, 1}}));
  EXPECT_EQ(r.dynamic_iou_pooled, 7.0 / 8.0);
}

TEST(Segmentation, NonPlanarLabelIsDynamicAndZeroIouIsNoMatch) {
  SegmentationFrame f;
  f.name = "person";
  f.gt = labels(1, 4, {3, 3, 0, 4});
  f.pred = labels(1, 4, {65534, 0, 9, 0});
  const SegmentationResult r = computeSegmentation({f});
  EXPECT_EQ(r.pred_ids, (std::vector<int>{9, 65534}));
  EXPECT_EQ(r.dynamic_intersection, 1u);
  EXPECT_EQ(r.dynamic_union, 4u);
  EXPECT_EQ(r.hungarian[0].pred_id, 65534);  // gt 3
  EXPECT_EQ(r.hungarian[0].iou, 0.5);
  EXPECT_EQ(r.hungarian[1].pred_id, -1);  // gt 4: pred 9 fills the assignment with IoU 0
  EXPECT_EQ(r.hungarian_mean_iou, 0.25);
}

TEST(Segmentation, NoDynamicPixelsGivesNaN) {
  const SegmentationResult r = computeSegmentation({frameC()});
  EXPECT_TRUE(std::isnan(r.dynamic_iou_pooled));
  EXPECT_TRUE(std::isnan(r.dynamic_iou_mean));
  EXPECT_TRUE(std::isnan(r.hungarian_mean_iou));
  EXPECT_TRUE(r.hungarian.empty());
}

template <class Fn>
std::string errorOf(Fn&& fn) {
  try {
    fn();
  } catch (const core::Error& e) {
    return e.what();
  }
  return "<no error>";
}

TEST(SegmentationErrors, SizeMismatchNamesBothFiles) {
  SegmentationFrame f = frameA();
  f.pred = labels(2, 2, {0, 0, 0, 0});
  f.pred_source = "run/labels/1.0.png";
  f.gt_source = "seq/masks/1.0.png";
  EXPECT_THROW(computeSegmentation({f}), core::InputError);
  EXPECT_EQ(errorOf([&] { computeSegmentation({f}); }),
            "run/labels/1.0.png: size 2x2 differs from the ground-truth mask seq/masks/1.0.png "
            "(4x4)");
  f = frameA();
  f.valid = cv::Mat::ones(3, 4, CV_8UC1);
  f.valid_source = "seq/depth/1.0.png";
  EXPECT_EQ(errorOf([&] { computeSegmentation({f}); }),
            "seq/depth/1.0.png: size 4x3 differs from the ground-truth mask A (4x4)");
}

TEST(SegmentationErrors, EightBitLabels) {
  SegmentationFrame f = frameA();
  f.pred.convertTo(f.pred, CV_8U);
  f.pred_source = "run/labels/2.png";
  EXPECT_THROW(computeSegmentation({f}), core::InputError);
  EXPECT_NE(errorOf([&] { computeSegmentation({f}); }).find("run/labels/2.png: "),
            std::string::npos);
  EXPECT_NE(errorOf([&] { computeSegmentation({f}); }).find("got 8-bit"), std::string::npos);

  const std::string dir = testing::makeTempDir("seg8bit");
  const std::string path = dir + "/1.5.png";
  ASSERT_TRUE(cv::imwrite(path, cv::Mat::zeros(3, 3, CV_8UC1)));
  EXPECT_EQ(errorOf([&] { readLabelImage(path); }),
            path +
                ": 8-bit image; a label image must be a single-channel 16-bit PNG "
                "(docs/labels.md)");
  fs::remove_all(dir);
}

TEST(SegmentationErrors, NoFrames) { EXPECT_THROW(computeSegmentation({}), core::ComputeError); }

// --- folders -------------------------------------------------------------------------------

class SegmentationFolders : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = testing::makeTempDir("segfolders");
    fs::create_directories(root_ + "/seq/masks");
    fs::create_directories(root_ + "/seq/depth");
    fs::create_directories(root_ + "/run/labels");
  }
  void TearDown() override { fs::remove_all(root_); }
  void put(const std::string& rel, const cv::Mat& m) { writeLabelImage(root_ + "/" + rel, m); }
  std::string root_;
};

TEST_F(SegmentationFolders, MatchesByStampAndAcceptsEitherFolder) {
  // Two mask frames; predictions 5 ms later (TUM rgb/depth style); one mask without prediction.
  put("seq/masks/100.000000.png", frameA().gt);
  put("seq/masks/100.033333.png", frameB().gt);
  put("seq/masks/100.066667.png", frameC().gt);
  put("run/labels/100.005.png", frameA().pred);
  put("run/labels/100.038.png", frameB().pred);
  put("run/labels/200.0.png", frameB().pred);  // matches nothing: ignored
  for (const auto& [pred_dir, gt_dir] : {std::pair{root_ + "/run", root_ + "/seq"},
                                         std::pair{root_ + "/run/labels", root_ + "/seq/masks"}}) {
    const SegmentationFolderResult r = evaluateSegmentationFolders(pred_dir, gt_dir, "");
    EXPECT_EQ(r.pixel_rule, "labelled");
    EXPECT_EQ(r.pred_files, 3u);
    EXPECT_EQ(r.gt_files, 3u);
    EXPECT_EQ(r.segmentation.frames, 2u);
    EXPECT_EQ(r.segmentation.per_frame[0].name, "100.000000");
    EXPECT_DOUBLE_EQ(r.segmentation.dynamic_iou_pooled, 6.0 / 9.0);
    EXPECT_EQ(r.segmentation.dynamic_iou_mean, 0.375);
    EXPECT_TRUE(r.gt_visibility.empty());
  }
  SegmentationFolderOptions opt;
  opt.collect_visibility = true;
  const SegmentationFolderResult r =
      evaluateSegmentationFolders(root_ + "/run", root_ + "/seq", "", opt);
  ASSERT_EQ(r.gt_visibility.size(), 3u);
  EXPECT_EQ(r.gt_visibility[0].stamp, 100.0);
  EXPECT_EQ(r.gt_visibility[0].ids, (std::vector<int>{1, 2}));
  EXPECT_EQ(r.gt_visibility[1].ids, (std::vector<int>{1}));
  EXPECT_TRUE(r.gt_visibility[2].ids.empty());
}

TEST_F(SegmentationFolders, ValidDepthFolderAndNonNumericNames) {
  SegmentationFrame f = frameA();
  put("seq/masks/frame_a.png", f.gt);
  put("run/labels/frame_a.png", f.pred);
  put("seq/depth/frame_a.png", labels(4, 4, {0, 1, 1, 1, 0, 1, 1, 1, 0, 1, 1, 1, 0, 1, 1, 1}));
  const SegmentationFolderResult r =
      evaluateSegmentationFolders(root_ + "/run", root_ + "/seq", root_ + "/seq");
  EXPECT_EQ(r.pixel_rule, "valid-depth");
  EXPECT_EQ(r.segmentation.counted_pixels, 12u);
  EXPECT_EQ(r.segmentation.dynamic_iou_pooled, 0.625);

  put("seq/masks/frame_b.png", frameB().gt);
  put("run/labels/frame_b.png", frameB().pred);
  EXPECT_EQ(errorOf([&] {
              evaluateSegmentationFolders(root_ + "/run", root_ + "/seq", root_ + "/seq/depth");
            }),
            root_ + "/seq/masks/frame_b.png: no depth image in " + root_ +
                "/seq/depth matches this mask (stamps within 0.02 s)");
}

TEST_F(SegmentationFolders, Errors) {
  put("seq/masks/1.0.png", frameA().gt);
  put("run/labels/1.5.png", frameA().pred);
  EXPECT_EQ(errorOf([&] { evaluateSegmentationFolders(root_ + "/run", root_ + "/seq", ""); }),
            root_ + "/run/labels: no label image matches a mask of " + root_ +
                "/seq/masks (numeric names within 0.02 s, other names equal)");
  EXPECT_EQ(errorOf([&] { evaluateSegmentationFolders(root_ + "/nope", root_ + "/seq", ""); }),
            root_ + "/nope: folder not found (expected it or its labels/ subfolder)");
  EXPECT_EQ(errorOf([&] { evaluateSegmentationFolders(root_ + "/run", root_ + "/seq/depth", ""); }),
            root_ + "/seq/depth: no .png files in this folder");

  put("run/labels/1.0.png", labels(2, 2, {0, 0, 0, 0}));
  EXPECT_EQ(errorOf([&] { evaluateSegmentationFolders(root_ + "/run", root_ + "/seq", ""); }),
            root_ + "/run/labels/1.0.png: size 2x2 differs from the ground-truth mask " + root_ +
                "/seq/masks/1.0.png (4x4)");
  ASSERT_TRUE(cv::imwrite(root_ + "/run/labels/1.0.png", cv::Mat::zeros(4, 4, CV_8UC1)));
  EXPECT_EQ(errorOf([&] { evaluateSegmentationFolders(root_ + "/run", root_ + "/seq", ""); }),
            root_ +
                "/run/labels/1.0.png: 8-bit image; a predicted label image must be a "
                "single-channel 16-bit PNG (docs/labels.md)");
  put("run/labels/1.00.png", frameA().pred);
  EXPECT_EQ(errorOf([&] { evaluateSegmentationFolders(root_ + "/run", root_ + "/seq", ""); }),
            root_ + "/run/labels/1.00.png: same stamp as " + root_ + "/run/labels/1.0.png");
}

TEST_F(SegmentationFolders, RealTumDepthAsValidPixels) {
  TESSERA_REQUIRE_DATA(seq, "tum-fr1-desk-9");
  // Masks named by the rgb stamps (a few ms off the depth stamps), the sequence folder as the
  // depth source: the counted pixels must be exactly the nonzero depth pixels.
  std::uint64_t valid = 0;
  int frames = 0;
  for (const ImageFile& d : listPngFiles(seq + "/depth")) {
    const cv::Mat depth = readLabelImage(d.path, "depth image");
    valid += static_cast<std::uint64_t>(cv::countNonZero(depth));
    const std::string name = std::to_string(*d.stamp + 0.004);
    put("seq/masks/" + name + ".png", cv::Mat::zeros(depth.size(), CV_16UC1));
    put("run/labels/" + name + ".png", cv::Mat(depth.size(), CV_16UC1, cv::Scalar(kLabelUnknown)));
    ++frames;
  }
  ASSERT_GT(frames, 0);
  const SegmentationFolderResult r =
      evaluateSegmentationFolders(root_ + "/run", root_ + "/seq", seq);
  EXPECT_EQ(r.pixel_rule, "valid-depth");
  EXPECT_EQ(r.segmentation.frames, static_cast<std::size_t>(frames));
  EXPECT_EQ(r.segmentation.counted_pixels, valid);
  EXPECT_GT(valid, 0u);
  EXPECT_TRUE(std::isnan(r.segmentation.dynamic_iou_pooled));  // nothing dynamic
}

TEST(LabelImage, RoundTripKeepsSixteenBitValues) {
  const std::string dir = testing::makeTempDir("labelrt");
  const cv::Mat m = labels(2, 3, {0, 1, 300, 65533, 65534, 65535});
  writeLabelImage(dir + "/x.png", m);
  const cv::Mat back = readLabelImage(dir + "/x.png");
  EXPECT_EQ(cv::countNonZero(back != m), 0);
  EXPECT_EQ(nonzeroLabels(back), (std::vector<int>{1, 300, 65533, 65534, 65535}));
  EXPECT_EQ(fs::directory_iterator(dir) == fs::directory_iterator(), false);
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir)) files += e.is_regular_file() ? 1 : 0;
  EXPECT_EQ(files, 1);  // no temporary left behind
  EXPECT_THROW(readLabelImage(dir + "/missing.png"), core::InputError);
  fs::remove_all(dir);
}

TEST(ImageFolder, ParseStamp) {
  EXPECT_EQ(parseStamp("1305031453.359684"), 1305031453.359684);
  EXPECT_EQ(parseStamp("42"), 42.0);
  EXPECT_FALSE(parseStamp("frame_001"));
  EXPECT_FALSE(parseStamp("1.5a"));
  EXPECT_FALSE(parseStamp("inf"));
  EXPECT_FALSE(parseStamp(""));
}

}  // namespace
}  // namespace tessera::eval
