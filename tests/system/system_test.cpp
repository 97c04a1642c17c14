// The System facade on a short synthetic dynamic sequence: every variant runs and follows the
// label convention, prior-only reproduces the prior, frames without depth fall back cleanly,
// results do not depend on the thread count.
#include "slam/system/system.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/core.hpp>

#include "eval/ate.h"
#include "eval/segmentation.h"
#include "slam/core/error.h"
#include "slam/map/keyframe_reference.h"
#include "synthetic_sequence.h"
#include "tests/testing/test_data.h"

namespace tessera::system {
namespace {

using testing::pushClearSequence;
using testing::SyntheticSequence;

std::vector<FrameResult> runOptions(const SystemOptions& o, const SyntheticSequence& s, int frames,
                                    const std::vector<int>& no_depth = {},
                                    const map::MapOptions* map = nullptr,
                                    const std::string& map_path = "") {
  System slam(o, s.K, s.groundtruth[0].pose);
  std::vector<FrameResult> out;
  for (int i = 0; i < frames; ++i) {
    FrameInput in;
    in.bgr = s.frames[i].rgb;
    in.depth = s.frames[i].depth;
    if (std::find(no_depth.begin(), no_depth.end(), i) != no_depth.end()) {
      in.depth = i % 2 ? cv::Mat() : cv::Mat(s.frames[i].depth.size(), CV_32FC1, cv::Scalar(0.f));
    }
    in.stamp = s.frames[i].stamp;
    in.odometry = s.prior[i].pose;
    out.push_back(slam.track(in));
  }
  if (!map_path.empty()) {
    EXPECT_EQ(slam.writeMap(map_path), map != nullptr && map->enabled);
  }
  return out;
}

std::vector<FrameResult> runVariant(Variant v, const SyntheticSequence& s, int frames,
                                    const std::vector<int>& no_depth = {},
                                    const map::MapOptions* map = nullptr,
                                    const std::string& map_path = "") {
  SystemOptions o;
  o.variant = v;
  if (map) o.map = *map;
  return runOptions(o, s, frames, no_depth, map, map_path);
}

double ate(const SyntheticSequence& s, const std::vector<FrameResult>& r) {
  core::Trajectory t;
  for (const FrameResult& f : r) t.push_back(f.stamp, f.pose);
  return eval::computeAte(s.groundtruth, t).stats.rmse;
}

TEST(System, EveryVariantRunsAndFollowsTheLabelConvention) {
  const SyntheticSequence& s = pushClearSequence();
  for (const std::string& name : variantNames()) {
    const std::vector<FrameResult> r = runVariant(parseVariant(name), s, 6);
    ASSERT_EQ(r.size(), 6u) << name;
    EXPECT_FALSE(r[0].tracked) << name;
    EXPECT_EQ(r[0].fallback, "first frame") << name;
    EXPECT_LT((r[0].pose.matrix() - s.groundtruth[0].pose.matrix()).norm(), 1e-12) << name;
    for (const FrameResult& f : r) {
      ASSERT_EQ(f.labels.type(), CV_16UC1) << name;
      ASSERT_EQ(f.labels.size(), s.frames[0].depth.size()) << name;
      // 65535 exactly where the depth is invalid.
      const cv::Mat& d = s.frames[f.index].depth;
      for (int v = 0; v < d.rows; ++v) {
        for (int u = 0; u < d.cols; ++u) {
          const bool valid = d.at<float>(v, u) > 0.f;
          ASSERT_EQ(f.labels.at<std::uint16_t>(v, u) == 65535, !valid)
              << name << " " << u << "," << v;
        }
      }
    }
    for (std::size_t i = 1; i < r.size(); ++i) {
      EXPECT_TRUE(r[i].tracked) << name << " frame " << i << ": " << r[i].fallback;
    }
  }
}

TEST(System, PriorOnlyIsThePriorReanchoredAtTheStartPose) {
  const SyntheticSequence& s = pushClearSequence();
  const std::vector<FrameResult> r = runVariant(Variant::kPriorOnly, s, 20);
  const core::SE3 anchor = s.groundtruth[0].pose * s.prior[0].pose.inverse();
  for (std::size_t i = 0; i < r.size(); ++i) {
    const core::SE3 expected = anchor * s.prior[i].pose;
    EXPECT_LT((r[i].pose.matrix() - expected.matrix()).norm(), 1e-9) << i;
  }
}

TEST(System, VariantsNeedingThePriorRefuseFramesWithoutOdometry) {
  const SyntheticSequence& s = pushClearSequence();
  SystemOptions o;
  o.variant = Variant::kOursPrior;
  System slam(o, s.K);
  FrameInput in{s.frames[0].rgb, s.frames[0].depth, s.frames[0].stamp, std::nullopt};
  try {
    slam.track(in);
    FAIL() << "no error";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("frame 0"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("odometry"), std::string::npos) << e.what();
  }
}

TEST(System, FramesWithoutDepthFallBackToThePriorAndTrackingResumes) {
  const SyntheticSequence& s = pushClearSequence();
  // Frame 4: all-zero depth; frame 5: no depth image at all.
  const std::vector<FrameResult> r = runVariant(Variant::kOursPrior, s, 9, {4, 5});
  for (int i : {4, 5}) {
    EXPECT_FALSE(r[i].tracked);
    EXPECT_EQ(r[i].fallback, "no valid depth: odometry prior");
    EXPECT_EQ(cv::countNonZero(r[i].labels != 65535), 0);
    // The prior's increment from the last frame with depth (frame 3).
    const core::SE3 expected = r[3].pose * s.prior[3].pose.inverse() * s.prior[i].pose;
    EXPECT_LT((r[i].pose.matrix() - expected.matrix()).norm(), 1e-9);
  }
  for (int i : {6, 7, 8}) EXPECT_TRUE(r[i].tracked) << i << ": " << r[i].fallback;
  // Frame 6 is tracked against frame 3 (the reference) across the gap.
  const core::SE3 gt36 = s.groundtruth[3].pose.inverse() * s.groundtruth[6].pose;
  EXPECT_LT((r[6].T_prev_cur.translation() - gt36.translation()).norm(), 0.02);
}

TEST(System, ConstantVelocityStandsInWithoutOdometry) {
  const SyntheticSequence& s = pushClearSequence();
  const std::vector<FrameResult> r = runVariant(Variant::kOurs, s, 8, {6});
  EXPECT_FALSE(r[6].tracked);
  EXPECT_EQ(r[6].fallback, "no valid depth: constant velocity");
  const core::SE3 expected = r[5].pose * r[5].T_prev_cur;
  EXPECT_LT((r[6].pose.matrix() - expected.matrix()).norm(), 1e-9);
  EXPECT_TRUE(r[7].tracked) << r[7].fallback;
}

// Input i shows the colour of frame colour[i] and the depth of frame depth[i] of the sequence,
// at the stamp and odometry of frame i: a repeated index is a repeated image.
std::vector<FrameResult> runWithRepeats(Variant v, const SyntheticSequence& s,
                                        const std::vector<int>& colour,
                                        const std::vector<int>& depth, bool skip = true) {
  SystemOptions o;
  o.variant = v;
  o.skip_repeated_frames = skip;
  System slam(o, s.K, s.groundtruth[0].pose);
  std::vector<FrameResult> out;
  for (std::size_t i = 0; i < colour.size(); ++i) {
    FrameInput in;
    in.bgr = s.frames[static_cast<std::size_t>(colour[i])].rgb.clone();
    in.depth = s.frames[static_cast<std::size_t>(depth[i])].depth.clone();
    in.stamp = s.frames[i].stamp;
    in.odometry = s.prior[i].pose;
    out.push_back(slam.track(in));
  }
  return out;
}

TEST(System, ARepeatedFrameIsThePreviousCaptureAgain) {
  const SyntheticSequence& s = pushClearSequence();
  // Input 3 repeats frame 2 (both images); input 4 shows frame 3.
  const std::vector<int> src = {0, 1, 2, 2, 3, 4};
  for (Variant v : {Variant::kOurs, Variant::kDenseStatic, Variant::kOpenCvRgbd}) {
    const std::string name = variantName(v);
    const std::vector<FrameResult> r = runWithRepeats(v, s, src, src);
    EXPECT_EQ(r[3].repeated, "colour+depth") << name;
    EXPECT_FALSE(r[3].tracked) << name;
    EXPECT_EQ(r[3].fallback, "repeated colour and depth image: the previous frame's pose") << name;
    EXPECT_LT((r[3].pose.matrix() - r[2].pose.matrix()).norm(), 1e-12) << name;
    EXPECT_EQ(cv::countNonZero(r[3].labels != r[2].labels), 0) << name;
    EXPECT_DOUBLE_EQ(r[3].static_share, r[2].static_share) << name;
    for (int i : {1, 2, 4, 5}) {
      EXPECT_TRUE(r[i].tracked) << name << " " << i << ": " << r[i].fallback;
      EXPECT_TRUE(r[i].repeated.empty()) << name << " " << i;
    }
    // Input 4 is aligned against input 2 (frame 2's data): one frame step.
    const core::SE3 gt23 = s.groundtruth[2].pose.inverse() * s.groundtruth[3].pose;
    EXPECT_LT((r[4].T_prev_cur.translation() - gt23.translation()).norm(), 0.01) << name;
  }
  // With the odometry, the prior's increment says how far the camera moved meanwhile.
  const std::vector<FrameResult> p = runWithRepeats(Variant::kOursPrior, s, src, src);
  EXPECT_EQ(p[3].fallback, "repeated colour and depth image: odometry prior");
  const core::SE3 expected = p[2].pose * s.prior[2].pose.inverse() * s.prior[3].pose;
  EXPECT_LT((p[3].pose.matrix() - expected.matrix()).norm(), 1e-9);
  // Off: the repeat is measured (as no motion).
  const std::vector<FrameResult> m = runWithRepeats(Variant::kOurs, s, src, src, false);
  EXPECT_TRUE(m[3].tracked) << m[3].fallback;
  EXPECT_TRUE(m[3].repeated.empty());
  EXPECT_LT(m[3].T_prev_cur.translation().norm(), 0.003);
}

TEST(System, OneStaleStreamIsExtrapolatedAndSkipped) {
  const SyntheticSequence& s = pushClearSequence();
  // Input 3: frame 2's colour with frame 3's depth; input 4: frame 4's colour with frame 3's
  // depth again. Both are out of step; input 5 is aligned against input 2.
  const std::vector<FrameResult> r =
      runWithRepeats(Variant::kOurs, s, {0, 1, 2, 2, 4, 5, 6}, {0, 1, 2, 3, 3, 5, 6});
  EXPECT_EQ(r[3].repeated, "colour");
  EXPECT_EQ(r[4].repeated, "depth");
  for (int i : {3, 4}) {
    EXPECT_FALSE(r[i].tracked);
    EXPECT_EQ(r[i].fallback, "repeated " + r[i].repeated + " image: constant velocity");
  }
  // Constant velocity: frame 2's step once per elapsed frame.
  EXPECT_LT((r[3].pose.matrix() - (r[2].pose * r[2].T_prev_cur).matrix()).norm(), 1e-9);
  EXPECT_LT((r[4].pose.matrix() - (r[2].pose * r[2].T_prev_cur * r[2].T_prev_cur).matrix()).norm(),
            1e-9);
  EXPECT_TRUE(r[5].tracked) << r[5].fallback;
  const core::SE3 gt25 = s.groundtruth[2].pose.inverse() * s.groundtruth[5].pose;
  EXPECT_LT((r[5].T_prev_cur.translation() - gt25.translation()).norm(), 0.01);
  EXPECT_TRUE(r[6].tracked) << r[6].fallback;
}

TEST(System, DeterministicForAnyThreadCount) {
  const SyntheticSequence& s = pushClearSequence();
  const int saved = cv::getNumThreads();
  cv::setNumThreads(1);
  const std::vector<FrameResult> one = runVariant(Variant::kOursPrior, s, 10);
  cv::setNumThreads(2);
  const std::vector<FrameResult> two = runVariant(Variant::kOursPrior, s, 10);
  cv::setNumThreads(saved);
  for (std::size_t i = 0; i < one.size(); ++i) {
    EXPECT_TRUE(one[i].pose.matrix() == two[i].pose.matrix()) << i;
    EXPECT_EQ(cv::countNonZero(one[i].labels != two[i].labels), 0) << i;
  }
}

TEST(System, TheMapRefinesOnceItCoversTheFrameAndIsTheSameForAnyThreadCount) {
  const SyntheticSequence& s = pushClearSequence();
  const std::string dir = testing::makeTempDir("system-map");
  // Stable after ~4 observations (the default asks for ~9: more frames than this test runs).
  map::MapOptions mo;
  mo.enabled = true;
  mo.stable_confidence = 3.0;
  const int saved = cv::getNumThreads();
  cv::setNumThreads(1);
  const std::vector<FrameResult> one =
      runVariant(Variant::kOursPrior, s, 14, {}, &mo, dir + "/map.ply");
  cv::setNumThreads(2);
  const std::vector<FrameResult> two = runVariant(Variant::kOursPrior, s, 14, {}, &mo);
  cv::setNumThreads(saved);
  // Young: nothing stable to render for the first frames.
  EXPECT_FALSE(one[1].map_refined);
  EXPECT_TRUE(one.back().map_refined);
  EXPECT_GT(one.back().map_surfels, 10000);
  EXPECT_GT(one.back().timings.map, 0.0);
  for (std::size_t i = 0; i < one.size(); ++i) {
    EXPECT_TRUE(one[i].pose.matrix() == two[i].pose.matrix()) << i;
    EXPECT_EQ(one[i].map_surfels, two[i].map_surfels) << i;
  }
  EXPECT_TRUE(std::filesystem::exists(dir + "/map.ply"));
  // The refinement's corrections are recorded where it applied; the frame-to-frame anchor
  // (refine_frame_weight) holds the pose nearer stage 5's motion.
  map::MapOptions anchored = mo;
  anchored.refine_frame_weight = 1.0;
  const std::vector<FrameResult> held = runVariant(Variant::kOursPrior, s, 14, {}, &anchored);
  double free_sum = 0, held_sum = 0;
  int both = 0;
  for (std::size_t i = 0; i < one.size(); ++i) {
    EXPECT_EQ(one[i].map_refined, one[i].map_correction_m > 0.0) << i;
    EXPECT_TRUE(held[i].pose.matrix().allFinite()) << i;
    if (one[i].map_refined && held[i].map_refined) {
      free_sum += one[i].map_correction_m;
      held_sum += held[i].map_correction_m;
      ++both;
    }
  }
  ASSERT_GT(both, 0);
  EXPECT_LT(held_sum, free_sum);
  // Without the map (and its keyframe, ours-prior's default) nothing is written and nothing is
  // refined.
  map::MapOptions none;
  none.keyframe_max_frames = 0;
  const std::vector<FrameResult> off =
      runVariant(Variant::kOursPrior, s, 3, {}, &none, dir + "/none.ply");
  EXPECT_FALSE(std::filesystem::exists(dir + "/none.ply"));
  EXPECT_FALSE(off.back().map_refined);
}

TEST(System, TheKeyframeRefinesEveryFrameAfterItsOwnAndIsTheSameForAnyThreadCount) {
  const SyntheticSequence& s = pushClearSequence();
  map::MapOptions mo;
  mo.keyframe_max_frames = 4;
  const int saved = cv::getNumThreads();
  cv::setNumThreads(1);
  const std::vector<FrameResult> one = runVariant(Variant::kOursPrior, s, 12, {}, &mo);
  cv::setNumThreads(2);
  const std::vector<FrameResult> two = runVariant(Variant::kOursPrior, s, 12, {}, &mo);
  cv::setNumThreads(saved);
  // Frame 0 is the first keyframe; frames 1-4 are refined against it (a rendered view covers
  // the next frames' static pixels), frame 4 is the last it serves, frame 5 is refined against
  // frame 4.
  EXPECT_FALSE(one[0].map_refined);
  int refined = 0;
  for (std::size_t i = 0; i < one.size(); ++i) {
    EXPECT_TRUE(one[i].pose.matrix() == two[i].pose.matrix()) << i;
    EXPECT_EQ(one[i].map_refined, two[i].map_refined) << i;
    EXPECT_EQ(one[i].map_surfels, 0) << i;  // no map
    if (one[i].map_refined) {
      ++refined;
      EXPECT_GT(one[i].map_coverage, 0.5) << i;
      EXPECT_LT(one[i].map_correction_m, mo.max_correction_translation) << i;
    }
  }
  EXPECT_GE(refined, 9);
  // ours-prior's keyframe aligns the denoised finest level (map.keyframe_denoised -1 -> 1); the
  // raw level gives other poses.
  map::MapOptions raw = mo;
  raw.keyframe_denoised = 0;
  const std::vector<FrameResult> on_raw = runVariant(Variant::kOursPrior, s, 12, {}, &raw);
  EXPECT_FALSE(one.back().pose.matrix() == on_raw.back().pose.matrix());
  // The refinement moves the poses; off, they are stage 5's.
  map::MapOptions frame_to_frame;
  frame_to_frame.keyframe_max_frames = 0;
  const std::vector<FrameResult> off = runVariant(Variant::kOursPrior, s, 12, {}, &frame_to_frame);
  EXPECT_FALSE(one.back().pose.matrix() == off.back().pose.matrix());
  EXPECT_FALSE(off.back().map_refined);
  // What it is for: `ours` has no odometry, so only the keyframe bounds its frame-to-frame
  // drift; its default (-1: 10 frames) against frame to frame. (Measured on these 40 frames:
  // ~0.24 against ~0.99 cm; docs/map.md "Session 20".)
  const std::vector<FrameResult> with_kf = runVariant(Variant::kOurs, s, 40);
  const std::vector<FrameResult> without = runVariant(Variant::kOurs, s, 40, {}, &frame_to_frame);
  EXPECT_TRUE(with_kf.back().map_refined);
  EXPECT_FALSE(without.back().map_refined);
  EXPECT_LT(ate(s, with_kf), 0.5 * ate(s, without));
  map::MapOptions bad;
  bad.keyframe_max_frames = -2;
  EXPECT_THROW(bad.validate(), core::ParameterError);
  EXPECT_THROW(map::KeyframeReference(0), core::ParameterError);
}

// map.keyframe_veto_ratio: push-clear's tall stack never moves in these frames, and stage 5
// calls much of it dynamic (docs/track.md "Session 23"); against the keyframe it agrees like
// the background, so the veto gives segments back to the static side.
TEST(System, TheKeyframeVetoClearsWhatTheKeyframeExplainsAndIsTheSameForAnyThreadCount) {
  const SyntheticSequence& s = pushClearSequence();
  const int n = 20;
  const std::vector<FrameResult> off = runVariant(Variant::kOursPrior, s, n);
  map::MapOptions mo;  // ours-prior's keyframe (-1: 10 frames)
  mo.keyframe_veto_ratio = 1.5;
  const int saved = cv::getNumThreads();
  cv::setNumThreads(1);
  const std::vector<FrameResult> one = runVariant(Variant::kOursPrior, s, n, {}, &mo);
  cv::setNumThreads(2);
  const std::vector<FrameResult> two = runVariant(Variant::kOursPrior, s, n, {}, &mo);
  cv::setNumThreads(saved);
  int cleared = 0, first = -1;
  double share_on = 0, share_off = 0;
  for (int i = 0; i < n; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    EXPECT_TRUE(one[k].pose.matrix() == two[k].pose.matrix()) << i;
    EXPECT_EQ(cv::norm(one[k].labels, two[k].labels, cv::NORM_INF), 0.0) << i;
    EXPECT_EQ(one[k].keyframe_cleared, two[k].keyframe_cleared) << i;
    EXPECT_EQ(off[k].keyframe_cleared, 0) << i;
    if (one[k].keyframe_cleared > 0 && first < 0) first = i;
    // Until the first cleared segment nothing differs from the run without the veto.
    if (first < 0) {
      EXPECT_TRUE(one[k].pose.matrix() == off[k].pose.matrix()) << i;
      EXPECT_EQ(cv::norm(one[k].labels, off[k].labels, cv::NORM_INF), 0.0) << i;
    }
    cleared += one[k].keyframe_cleared;
    share_on += one[k].static_share;
    share_off += off[k].static_share;
  }
  EXPECT_GT(cleared, 0);
  EXPECT_GE(first, 1);  // frame 0 has no keyframe to be judged against
  EXPECT_GT(share_on, share_off);
  // A ratio no segment can pass clears nothing, and the run is the one without the veto.
  mo.keyframe_veto_ratio = 1e-9;
  const std::vector<FrameResult> none = runVariant(Variant::kOursPrior, s, n, {}, &mo);
  for (int i = 0; i < n; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    EXPECT_EQ(none[k].keyframe_cleared, 0) << i;
    EXPECT_TRUE(none[k].pose.matrix() == off[k].pose.matrix()) << i;
  }
}

// Stage 4's long baseline (multimotion.baseline_frames) keeps the last frames' planes and
// features; a frame without depth breaks the persistent plane ids and empties it.
TEST(System, TheLongBaselineIsTheSameForAnyThreadCountAndWaitsForItsReference) {
  const SyntheticSequence& s = pushClearSequence();
  const int n = 16;
  const std::vector<int> no_depth = {9};
  SystemOptions o;
  o.variant = Variant::kOursPrior;
  o.multimotion.baseline_frames = 0;
  const std::vector<FrameResult> off = runOptions(o, s, n, no_depth);
  o.multimotion.baseline_frames = 4;
  const int saved = cv::getNumThreads();
  cv::setNumThreads(1);
  const std::vector<FrameResult> one = runOptions(o, s, n, no_depth);
  cv::setNumThreads(2);
  const std::vector<FrameResult> two = runOptions(o, s, n, no_depth);
  cv::setNumThreads(saved);
  for (int i = 0; i < n; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    EXPECT_TRUE(one[k].pose.matrix() == two[k].pose.matrix()) << i;
    EXPECT_EQ(cv::norm(one[k].labels, two[k].labels, cv::NORM_INF), 0.0) << i;
    EXPECT_EQ(one[k].bodies, two[k].bodies) << i;
  }
  // Frames 0 and 1 have no reference two frames back: the same as without the baseline.
  for (int i = 0; i < 2; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    EXPECT_TRUE(one[k].pose.matrix() == off[k].pose.matrix()) << i;
    EXPECT_EQ(cv::norm(one[k].labels, off[k].labels, cv::NORM_INF), 0.0) << i;
  }
  EXPECT_FALSE(one[9].tracked);
  o.multimotion.baseline_frames = 1;
  EXPECT_THROW(System(o, s.K), core::ParameterError);
}

TEST(System, StageFourIsCalibratedFromItsOwnEarlierFramesTheSameForAnyThreadCount) {
  // A pool of a few frames' merged pairs (the default needs 50 values, more than 16 frames of
  // this scene merge) so that the scales move; they are passed on from frame to frame, change
  // the bodies, and are the same bits for any thread count. Off, every scale is exactly 1.
  const SyntheticSequence& s = pushClearSequence();
  const int n = 16;
  SystemOptions o;
  o.variant = Variant::kOursPrior;
  o.multimotion.calibration_min_samples = 5;
  const int saved = cv::getNumThreads();
  cv::setNumThreads(1);
  const std::vector<FrameResult> one = runOptions(o, s, n);
  cv::setNumThreads(2);
  const std::vector<FrameResult> two = runOptions(o, s, n);
  cv::setNumThreads(saved);
  o.multimotion.calibration_frames = 0;
  const std::vector<FrameResult> off = runOptions(o, s, n);
  auto all = [](const motion::StatisticScales& sc) {
    return std::vector<double>{sc.frame, sc.history, sc.baseline};
  };
  double largest = 1.0;
  bool differs = false;
  for (int i = 0; i < n; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    // Frame 0 has no stage 4.
    ASSERT_EQ(one[k].statistic_scales.has_value(), i > 0) << i;
    ASSERT_EQ(off[k].statistic_scales.has_value(), i > 0) << i;
    EXPECT_TRUE(one[k].pose.matrix() == two[k].pose.matrix()) << i;
    EXPECT_EQ(cv::norm(one[k].labels, two[k].labels, cv::NORM_INF), 0.0) << i;
    if (i == 0) continue;
    EXPECT_EQ(all(*one[k].statistic_scales), all(*two[k].statistic_scales)) << i;
    for (double v : all(*one[k].statistic_scales)) EXPECT_GE(v, 1.0) << i;
    EXPECT_EQ(all(*off[k].statistic_scales), std::vector<double>(3, 1.0)) << i;
    largest = std::max(largest, one[k].statistic_scales->frame);
    differs = differs || !(one[k].pose.matrix() == off[k].pose.matrix());
  }
  EXPECT_EQ(one[1].statistic_scales->frame, 1.0);  // nothing measured before frame 1
  EXPECT_GT(largest, 1.0);  // the renders' own pool: 1.7 when written, from 5-10 values
  EXPECT_LT(largest, 3.0);
  EXPECT_TRUE(differs);  // the scales reach stage 4
  // track.body_covariance_calibrated: with every scale 1 the bodies are unchanged (the same
  // bits as without it); with the scales it widens the bodies G_p sees.
  o.track.body_covariance_calibrated = true;
  const std::vector<FrameResult> off_wide = runOptions(o, s, n);
  o.multimotion.calibration_frames = 30;
  const std::vector<FrameResult> wide = runOptions(o, s, n);
  bool wide_differs = false;
  for (int i = 0; i < n; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    EXPECT_TRUE(off_wide[k].pose.matrix() == off[k].pose.matrix()) << i;
    EXPECT_EQ(cv::norm(off_wide[k].labels, off[k].labels, cv::NORM_INF), 0.0) << i;
    wide_differs = wide_differs || !(wide[k].pose.matrix() == one[k].pose.matrix()) ||
                   cv::norm(wide[k].labels, one[k].labels, cv::NORM_INF) > 0.0;
  }
  EXPECT_TRUE(wide_differs);
}

TEST(System, OursPriorBeatsThePriorOnTheDynamicSequence) {
  const SyntheticSequence& s = pushClearSequence();
  const int n = static_cast<int>(s.frames.size());
  const double ours = ate(s, runVariant(Variant::kOursPrior, s, n));
  const double prior = ate(s, runVariant(Variant::kPriorOnly, s, n));
  RecordProperty("ate_ours_prior", std::to_string(ours));
  RecordProperty("ate_prior_only", std::to_string(prior));
  std::printf("ATE over %d frames: ours-prior %.4f m, prior-only %.4f m\n", n, ours, prior);
  EXPECT_LT(ours, prior);
}

// Pooled static/dynamic IoU of the labels of frames [1, n) against the GT masks (valid depth).
double pooledIou(const SyntheticSequence& s, const std::vector<FrameResult>& r) {
  std::vector<eval::SegmentationFrame> frames;
  for (std::size_t i = 1; i < r.size(); ++i) {
    eval::SegmentationFrame f;
    f.name = std::to_string(i);
    f.pred = r[i].labels;
    f.gt = s.masks[i];
    f.valid = s.frames[i].depth_raw;
    frames.push_back(f);
  }
  return eval::computeSegmentation(frames).dynamic_iou_pooled;
}

// The solver's noise model is per pixel of the finest level, which averages k x k input pixels
// (FramePyramid): at 960x720 the residuals must not all sink below the noise floor. The stack
// of pass-behind covers ~70 % of the view from the first frames. Measured: pooled IoU 0.97 over
// 120 frames at 960x720 and at VGA; 0.00 before the finest level's noise was scaled (k = 3).
TEST(System, LabelsFindTheMoversAtAHigherInputResolution) {
  const SyntheticSequence& s = testing::syntheticSequence("pass-behind", 8, 960, 720);
  ASSERT_EQ(s.masks.size(), s.frames.size());
  const double iou = pooledIou(s, runVariant(Variant::kOursPrior, s, 8));
  RecordProperty("iou_960x720", std::to_string(iou));
  std::printf("pass-behind 960x720, frames 1-7: pooled IoU %.3f\n", iou);
  EXPECT_GT(iou, 0.85);
}

}  // namespace
}  // namespace tessera::system
