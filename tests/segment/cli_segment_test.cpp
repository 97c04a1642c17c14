// End-to-end checks of `tessera segment`: files written, JSON consistent with itself, overlay
// decodable, clear errors for bad arguments.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "tests/segment/synthetic_scene.h"
#include "tests/testing/command.h"
#include "tests/testing/test_data.h"

namespace tessera::segment {
namespace {

namespace fs = std::filesystem;

tessera::testing::CommandResult run(const std::string& args) {
  return tessera::testing::runCommand(std::string(TESSERA_CLI) + " " + args);
}

// A two-frame TUM-layout sequence of the box scene (16-bit depth at 5000 units per metre; no
// intrinsics file, so the reader's default VGA preset, which the rendering uses too).
std::string writeSyntheticSequence() {
  const std::string dir = tessera::testing::makeTempDir("cli-segment-seq");
  fs::create_directories(dir + "/rgb");
  fs::create_directories(dir + "/depth");
  std::ofstream rgb_list(dir + "/rgb.txt"), depth_list(dir + "/depth.txt");
  for (int i = 0; i < 2; ++i) {
    testing::Rendering r =
        testing::render(testing::boxOnFloor(), core::Intrinsics::preset("tum-ros-default"));
    testing::KinectNoise noise;
    noise.seed = 20 + i;
    testing::degrade(r, noise);
    cv::Mat raw;
    r.depth.convertTo(raw, CV_16UC1, 5000.0);
    cv::Mat bgr(r.depth.size(), CV_8UC3);
    for (int v = 0; v < bgr.rows; ++v) {
      for (int u = 0; u < bgr.cols; ++u) {
        const int f = r.face_ids.at<int>(v, u);
        bgr.at<cv::Vec3b>(v, u) = cv::Vec3b(40 * (f + 2) % 256, 90, 30 * (f + 3) % 256);
      }
    }
    const std::string name = std::to_string(i) + ".png";
    cv::imwrite(dir + "/rgb/" + name, bgr);
    cv::imwrite(dir + "/depth/" + name, raw);
    rgb_list << 1.0 + i / 30.0 << " rgb/" << name << "\n";
    depth_list << 1.0 + i / 30.0 << " depth/" << name << "\n";
  }
  return dir;
}

void checkFrameJson(const std::string& path) {
  std::ifstream in(path);
  ASSERT_TRUE(in) << path;
  const nlohmann::json j = nlohmann::json::parse(in);
  const auto& planes = j.at("planes");
  ASSERT_GE(planes.size(), 3u);
  long planar = 0;
  for (const auto& p : planes) {
    const auto n = p.at("normal"), c = p.at("centroid");
    const double norm = std::sqrt(n[0].get<double>() * n[0].get<double>() +
                                  n[1].get<double>() * n[1].get<double>() +
                                  n[2].get<double>() * n[2].get<double>());
    EXPECT_NEAR(norm, 1.0, 1e-9);
    const double nc = n[0].get<double>() * c[0].get<double>() +
                      n[1].get<double>() * c[1].get<double>() +
                      n[2].get<double>() * c[2].get<double>();
    EXPECT_LT(nc, 0.0) << "normal toward the camera";
    EXPECT_NEAR(p.at("d").get<double>(), -nc, 1e-9);
    planar += p.at("pixels").get<long>();
  }
  EXPECT_EQ(planar, j.at("planar_pixels").get<long>());
  long sp_pixels = 0;
  std::size_t i = 0;
  for (const auto& sp : j.at("superpixels")) {
    EXPECT_EQ(sp.at("id").get<std::size_t>(), i);
    EXPECT_EQ(sp.at("segment").get<std::size_t>(), planes.size() + i);
    sp_pixels += sp.at("pixels").get<long>();
    ++i;
  }
  EXPECT_EQ(planar + sp_pixels, j.at("valid_pixels").get<long>());
  for (const char* g : {"plane_graph", "superpixel_graph"}) {
    for (const auto& e : j.at(g)) {
      EXPECT_LT(e.at("a").get<int>(), e.at("b").get<int>());
      EXPECT_GT(e.at("border").get<int>(), 0);
    }
  }
  EXPECT_GT(j.at("timings_ms").at("total").get<double>(), 0.0);
}

TEST(CliSegment, WritesOverlayAndJsonPerFrame) {
  const std::string seq = writeSyntheticSequence();
  const std::string out = tessera::testing::makeTempDir("cli-segment-out");
  const tessera::testing::CommandResult r = run("segment " + seq + " --out " + out);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("frame 1:"), std::string::npos) << r.out;
  for (const char* stem : {"000000", "000001"}) {
    checkFrameJson(out + "/" + stem + ".json");
    const cv::Mat png = cv::imread(out + "/" + stem + ".png", cv::IMREAD_UNCHANGED);
    ASSERT_FALSE(png.empty());
    EXPECT_EQ(png.cols, 2 * 640);  // planes | rigid bodies
    EXPECT_EQ(png.rows, 480);
    EXPECT_EQ(png.type(), CV_8UC3);
  }
  // Stages 2-4: persistent ids (the static scene keeps them), bodies and merge scores.
  std::ifstream j0(out + "/000000.json"), j1(out + "/000001.json");
  const nlohmann::json m0 = nlohmann::json::parse(j0).at("motion");
  const nlohmann::json m1 = nlohmann::json::parse(j1).at("motion");
  EXPECT_FALSE(m0.contains("bodies")) << "no previous frame";
  ASSERT_TRUE(m1.contains("bodies"));
  EXPECT_EQ(m1.at("plane_ids"), m0.at("plane_ids"));
  EXPECT_EQ(m1.at("body_of_plane").size(), m1.at("plane_ids").size());
  EXPECT_GE(m1.at("bodies").size(), 1u);
  for (const auto& e : m1.at("merge_scores")) {
    EXPECT_GE(e.at("b_score").get<double>(), 0.0);
    EXPECT_LE(e.at("b_score").get<double>(), 1.0);
  }
  std::ifstream in(out + "/summary.json");
  const nlohmann::json s = nlohmann::json::parse(in);
  EXPECT_EQ(s.at("frames").size(), 2u);
  EXPECT_GE(s.at("mean").at("planes").get<double>(), 3.0);
  // No temporary files are left behind.
  for (const auto& e : fs::directory_iterator(out)) {
    EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << e.path();
  }
}

TEST(CliSegment, SegmentsImageMatchesTheJson) {
  // --segments writes i(p) + 1 as a 16-bit PNG: as many pixels of value k + 1 as the JSON's
  // plane k has, the super-pixels after the planes, 0 exactly where the depth is invalid.
  const std::string seq = writeSyntheticSequence();
  const std::string out = tessera::testing::makeTempDir("cli-segment-index");
  const tessera::testing::CommandResult r =
      run("segment " + seq + " --out " + out + " --frames 0:1 --no-overlay --no-motion --segments");
  ASSERT_EQ(r.code, 0) << r.out;
  const cv::Mat index = cv::imread(out + "/000000-segments.png", cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(index.empty());
  ASSERT_EQ(index.type(), CV_16UC1);
  std::ifstream in(out + "/000000.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  const std::size_t planes = j.at("planes").size(), superpixels = j.at("superpixels").size();
  ASSERT_GE(planes, 1u);
  std::vector<int> count(planes + superpixels + 1, 0);
  for (int v = 0; v < index.rows; ++v) {
    for (int u = 0; u < index.cols; ++u) {
      const int k = index.at<std::uint16_t>(v, u);
      ASSERT_LE(k, static_cast<int>(planes + superpixels));
      ++count[k];
    }
  }
  for (std::size_t k = 0; k < planes; ++k) {
    EXPECT_EQ(count[k + 1], j.at("planes")[k].at("pixels").get<int>()) << "plane " << k;
  }
  for (std::size_t i = 0; i < superpixels; ++i) {
    EXPECT_EQ(count[planes + i + 1], j.at("superpixels")[i].at("pixels").get<int>())
        << "super-pixel " << i;
  }
  EXPECT_EQ(index.total() - count[0], j.at("valid_pixels").get<std::size_t>());
}

TEST(CliSegment, FrameRangeAndBadArguments) {
  const std::string seq = writeSyntheticSequence();
  const std::string out = tessera::testing::makeTempDir("cli-segment-range");
  const tessera::testing::CommandResult one =
      run("segment " + seq + " --out " + out + " --frames 1:2 --no-overlay");
  ASSERT_EQ(one.code, 0) << one.out;
  EXPECT_TRUE(fs::exists(out + "/000001.json"));
  EXPECT_FALSE(fs::exists(out + "/000000.json"));
  EXPECT_FALSE(fs::exists(out + "/000001.png"));

  const tessera::testing::CommandResult bad =
      run("segment " + seq + " --out " + out + " --frames 2:x");
  EXPECT_EQ(bad.code, 1);
  EXPECT_NE(bad.out.find("--frames '2:x'"), std::string::npos) << bad.out;
  const tessera::testing::CommandResult empty =
      run("segment " + seq + " --out " + out + " --frames 5:9");
  EXPECT_EQ(empty.code, 1);
  EXPECT_NE(empty.out.find("selects no frame"), std::string::npos) << empty.out;
  const tessera::testing::CommandResult missing = run("segment " + seq + "/nope --out " + out);
  EXPECT_EQ(missing.code, 1);
  EXPECT_NE(missing.out.find("nope"), std::string::npos) << missing.out;
  const std::string yaml = out + "/opts.yaml";
  std::ofstream(yaml) << "block_sise: 8\n";
  const tessera::testing::CommandResult typo =
      run("segment " + seq + " --out " + out + " --options " + yaml);
  EXPECT_EQ(typo.code, 1);
  EXPECT_NE(typo.out.find("block_sise"), std::string::npos) << typo.out;
  EXPECT_NE(run("segment " + seq).code, 0) << "--out is required";
  const tessera::testing::CommandResult no_gt =
      run("segment " + seq + " --out " + out + " --evaluate");
  EXPECT_EQ(no_gt.code, 1);
  EXPECT_NE(no_gt.out.find("scene.json"), std::string::npos) << no_gt.out;
}

// A frame that repeats the previous one's images (as `tessera run`, skip_repeated_frames): stage 1
// as usual, no stages 2-4, and the next frame is compared with the last fresh one.
TEST(CliSegment, ARepeatedFrameGetsNoMotion) {
  const std::string seq = writeSyntheticSequence();
  std::ofstream(seq + "/rgb.txt") << "1.0 rgb/0.png\n1.0333 rgb/0.png\n1.0667 rgb/1.png\n";
  std::ofstream(seq + "/depth.txt") << "1.0 depth/0.png\n1.0333 depth/0.png\n1.0667 depth/1.png\n";
  const std::string out = tessera::testing::makeTempDir("cli-segment-repeat");
  const tessera::testing::CommandResult r = run("segment " + seq + " --out " + out);
  ASSERT_EQ(r.code, 0) << r.out;
  auto json = [](const std::string& path) {
    std::ifstream in(path);
    return nlohmann::json::parse(in);
  };
  const nlohmann::json f1 = json(out + "/000001.json"), f2 = json(out + "/000002.json");
  EXPECT_EQ(f1.at("repeated"), "colour+depth");
  EXPECT_FALSE(f1.contains("motion"));
  EXPECT_EQ(f1.at("planes").size(), json(out + "/000000.json").at("planes").size());
  EXPECT_FALSE(f2.contains("repeated"));
  ASSERT_TRUE(f2.contains("motion"));
  EXPECT_FALSE(f2.at("motion").at("bodies").empty());
  EXPECT_EQ(json(out + "/summary.json").at("repeated_frames"), 1);
  EXPECT_TRUE(fs::exists(out + "/000001.png"));  // the stage-1 overlay
}

TEST(CliSegment, EvaluateScoresASyntheticSequence) {
  // A tiny tessera synth sequence (3 frames, 160 x 120, ~1 s): metrics.json has every section
  // and the numbers are within their ranges; the static body follows the camera.
  const std::string seq = tessera::testing::makeTempDir("cli-segment-eval-seq");
  const tessera::testing::CommandResult synth =
      run("synth --preset transfer --out " + seq + " --frames 3 --width 160 --height 120");
  ASSERT_EQ(synth.code, 0) << synth.out;
  const std::string out = tessera::testing::makeTempDir("cli-segment-eval-out");
  const tessera::testing::CommandResult r =
      run("segment " + seq + " --out " + out + " --evaluate --no-overlay");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("association: precision"), std::string::npos) << r.out;
  std::ifstream in(out + "/metrics.json");
  const nlohmann::json m = nlohmann::json::parse(in);
  EXPECT_EQ(m.at("frames").get<int>(), 3);
  EXPECT_EQ(m.at("min_face_pixels").get<int>(), 188);  // 3000 px at VGA, scaled by area
  EXPECT_EQ(m.at("per_frame").size(), 3u);
  for (const char* k :
       {"planes", "association", "rigid_bodies", "static_body", "moving_bodies", "plane_motions"}) {
    EXPECT_TRUE(m.contains(k)) << k;
  }
  const double recall = m.at("planes").at("recall").get<double>();
  EXPECT_GE(recall, 0.0);
  EXPECT_LE(recall, 1.0);
  EXPECT_EQ(m.at("static_body").at("frames").get<int>(), 2);  // pairs, not frames
  EXPECT_LT(m.at("static_body").at("median_error_m").get<double>(), 0.05);
  // The dense-refined static body too.
  EXPECT_LT(m.at("static_body").at("refined_median_error_m").get<double>(), 0.05);
  // Stage 3 alone: the measured static planes' own motions follow the camera too.
  const nlohmann::json& pm = m.at("plane_motions");
  ASSERT_GT(pm.at("static_planes").get<int>(), 0);
  EXPECT_LT(pm.at("static_median_error_m").get<double>(), 0.05);
}

TEST(CliSegment, ConfigGivesStagesOneToFourTheRunsSettings) {
  // --config takes a `tessera run` configuration: with the dense evidence off, no plane has a
  // dense motion to score; with both --options and --config, one clear error.
  const std::string seq = tessera::testing::makeTempDir("cli-segment-config-seq");
  ASSERT_EQ(
      run("synth --preset transfer --out " + seq + " --frames 3 --width 160 --height 120").code, 0);
  const std::string out = tessera::testing::makeTempDir("cli-segment-config-out");
  auto planeMotions = [&](const std::string& args) {
    const tessera::testing::CommandResult r =
        run("segment " + seq + " --out " + out + " --evaluate --no-overlay " + args);
    EXPECT_EQ(r.code, 0) << r.out;
    std::ifstream in(out + "/metrics.json");
    return nlohmann::json::parse(in).at("plane_motions");
  };
  EXPECT_FALSE(planeMotions("").at("dense_static_median_error_m").is_null());
  const std::string yaml = out + "/run.yaml";
  std::ofstream(yaml) << "multimotion:\n  plane:\n    dense_weight: 0\n";
  const nlohmann::json off = planeMotions("--config " + yaml);
  EXPECT_GT(off.at("static_planes").get<int>(), 0);
  EXPECT_TRUE(off.at("dense_static_median_error_m").is_null());

  const tessera::testing::CommandResult both =
      run("segment " + seq + " --out " + out + " --config " + yaml + " --options " + yaml);
  EXPECT_EQ(both.code, 1);
  EXPECT_NE(both.out.find("--options and --config"), std::string::npos) << both.out;
  std::ofstream(yaml) << "multimotion:\n  plane:\n    dense_iterations: 0\n";
  const tessera::testing::CommandResult bad =
      run("segment " + seq + " --out " + out + " --config " + yaml);
  EXPECT_EQ(bad.code, 1);
  EXPECT_NE(bad.out.find("dense_iterations"), std::string::npos) << bad.out;
}

TEST(CliSegment, CabinetKeyframes) {
  TESSERA_REQUIRE_DATA(seq, "tum-fr3-cabinet-keyframes");
  const std::string out = tessera::testing::makeTempDir("cli-segment-cabinet");
  const tessera::testing::CommandResult r =
      run("segment " + seq + " --out " + out + " --frames 10:12");
  ASSERT_EQ(r.code, 0) << r.out;
  checkFrameJson(out + "/000010.json");
  checkFrameJson(out + "/000011.json");
}

}  // namespace
}  // namespace tessera::segment
