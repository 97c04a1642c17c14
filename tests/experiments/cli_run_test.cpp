// End-to-end checks of `tessera run` on a short synthetic dynamic sequence (written by
// `tessera synth`): files, run.json, the evaluation, --frames, prior errors, and the CI check
// that ours-prior beats the prior it starts from.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <sstream>

#include "datasets/tum_trajectory.h"
#include "slam/core/se3.h"
#include "tests/testing/command.h"
#include "tests/testing/test_data.h"

namespace {

namespace fs = std::filesystem;
namespace core = tessera::core;
namespace datasets = tessera::datasets;

tessera::testing::CommandResult run(const std::string& args) {
  return tessera::testing::runCommand(std::string(TESSERA_CLI) + " " + args);
}

// 36 frames (1.2 s, so that the RPE over 1 s has pairs) of push-clear at 640x480, generated once
// per test binary (at 320x240 input the dense solver currently drifts on it, docs/run.md).
const std::string& sequence() {
  static const std::string dir = [] {
    const std::string d = tessera::testing::makeTempDir("cli-run-seq");
    const tessera::testing::CommandResult r =
        run("synth --preset push-clear --frames 36 --out " + d);
    EXPECT_EQ(r.code, 0) << r.out;
    return d;
  }();
  return dir;
}

nlohmann::json readJson(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

std::vector<std::string> dataLines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) {
    if (!l.empty() && l[0] != '#') lines.push_back(l);
  }
  return lines;
}

// The test sequence with only `files` copied (and its image folders linked): what a folder
// without the others looks like.
std::string partialCopy(const std::string& tag, std::initializer_list<const char*> files) {
  const std::string dir = tessera::testing::makeTempDir(tag);
  for (const char* f : files) fs::copy_file(sequence() + "/" + f, dir + "/" + f);
  fs::create_directory_symlink(sequence() + "/rgb", dir + "/rgb");
  fs::create_directory_symlink(sequence() + "/depth", dir + "/depth");
  return dir;
}

// Runs `tessera ARGS` and expects exit code 1 with every one of `parts` in the output.
void expectFailure(const std::string& args, std::initializer_list<const char*> parts) {
  const tessera::testing::CommandResult r = run(args);
  EXPECT_EQ(r.code, 1) << r.out;
  for (const char* p : parts) EXPECT_NE(r.out.find(p), std::string::npos) << p << "\n" << r.out;
}

std::size_t pngCount(const std::string& dir) {
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(dir)) n += e.path().extension() == ".png";
  return n;
}

TEST(CliRun, WritesTrajectoryLabelsAndRunJsonAndEvaluates) {
  const std::string out = tessera::testing::makeTempDir("cli-run-ours");
  const tessera::testing::CommandResult r = run("run " + sequence() + " --out " + out);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("ours-prior"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("ATE"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("IoU"), std::string::npos) << r.out;
  EXPECT_EQ(dataLines(out + "/trajectory.txt").size(), 36u);
  EXPECT_EQ(pngCount(out + "/labels"), 36u);
  EXPECT_TRUE(fs::exists(out + "/labels/1000.000000.png"));
  const nlohmann::json j = readJson(out + "/run.json");
  EXPECT_EQ(j["variant"], "ours-prior");
  EXPECT_EQ(j["frames"]["count"], 36);
  EXPECT_EQ(j["frames"]["first"], 0);
  EXPECT_EQ(j["start_pose"], "groundtruth");
  EXPECT_NE(j["prior"].get<std::string>().find("prior/drift-0.07.txt"), std::string::npos);
  for (const char* stage : {"segment", "features", "multimotion", "pyramid", "track", "total"}) {
    EXPECT_GT(j["timings_ms"][stage]["median"].get<double>(), 0.0) << stage;
    EXPECT_GE(j["timings_ms"][stage]["p95"].get<double>(),
              j["timings_ms"][stage]["median"].get<double>())
        << stage;
  }
  EXPECT_GT(j["fps"].get<double>(), 0.0);
  EXPECT_GT(j["peak_rss_mb"].get<double>(), 10.0);
  EXPECT_GT(j["eval"]["ate"]["rmse"].get<double>(), 0.0);
  EXPECT_EQ(j["eval"]["ate"]["pairs"], 36);
  EXPECT_TRUE(j["eval"]["rpe"]["trans"].contains("rmse"));
  EXPECT_EQ(j["eval"]["iou"]["frames"], 36);
  EXPECT_EQ(j["eval"]["iou"]["pixel_rule"], "valid-depth");
  EXPECT_EQ(j["eval"]["iou"]["gt_rule"], "instances");
  // The synthetic sequence has objects/<id>.txt: the "moving" rule is evaluated too.
  EXPECT_EQ(j["eval"]["iou_moving"]["gt_rule"], "moving");
  EXPECT_EQ(j["eval"]["iou_moving"]["frames"], 36);
  EXPECT_NE(r.out.find("(moving "), std::string::npos) << r.out;
  EXPECT_TRUE(j["parameters"]["track"].contains("static_threshold"));
  EXPECT_EQ(j["frames"]["fallback"].size(), 1u);  // the first frame
}

TEST(CliRun, OursPriorBeatsPriorOnly) {
  const std::string a = tessera::testing::makeTempDir("cli-run-a");
  const std::string b = tessera::testing::makeTempDir("cli-run-b");
  ASSERT_EQ(run("run " + sequence() + " --out " + a + " --variant ours-prior").code, 0);
  const tessera::testing::CommandResult r =
      run("run " + sequence() + " --out " + b + " --variant prior-only");
  ASSERT_EQ(r.code, 0) << r.out;
  const double ours = readJson(a + "/run.json")["eval"]["ate"]["rmse"].get<double>();
  const double prior = readJson(b + "/run.json")["eval"]["ate"]["rmse"].get<double>();
  std::printf("ATE ours-prior %.4f m, prior-only %.4f m\n", ours, prior);
  EXPECT_LT(ours, prior);
}

TEST(CliRun, FrameRangeStartsAtTheGroundTruthOfItsFirstFrame) {
  const std::string out = tessera::testing::makeTempDir("cli-run-frames");
  const tessera::testing::CommandResult r =
      run("run " + sequence() + " --out " + out + " --variant opencv-rgbd --frames 5:12");
  ASSERT_EQ(r.code, 0) << r.out;
  const std::vector<std::string> traj = dataLines(out + "/trajectory.txt");
  ASSERT_EQ(traj.size(), 7u);
  const std::vector<std::string> gt = dataLines(sequence() + "/groundtruth.txt");
  EXPECT_EQ(traj[0], gt[5]);  // same stamp and pose, same formatting
  EXPECT_EQ(pngCount(out + "/labels"), 7u);
  const nlohmann::json j = readJson(out + "/run.json");
  EXPECT_EQ(j["frames"]["first"], 5);
  EXPECT_EQ(j["frames"]["last"], 11);
  EXPECT_EQ(j["variant"], "opencv-rgbd");
  EXPECT_TRUE(j["prior"].is_null());
  // A second run into the same folder with fewer frames leaves no stale label image.
  ASSERT_EQ(run("run " + sequence() + " --out " + out + " --variant prior-only --frames 0:3").code,
            0);
  EXPECT_EQ(pngCount(out + "/labels"), 3u);
}

TEST(CliRun, PriorWithNanRowIsAnErrorNamingFileAndLine) {
  const std::string dir = tessera::testing::makeTempDir("cli-run-nan");
  std::ifstream in(sequence() + "/prior/drift-0.07.txt");
  std::ofstream out(dir + "/prior.txt");
  int line = 0;
  for (std::string l; std::getline(in, l);) {
    ++line;
    if (line == 4) l = "1000.1 nan 0 0 0 0 0 1";
    out << l << "\n";
  }
  out.close();
  const std::string where = dir + "/prior.txt:4";
  expectFailure("run " + sequence() + " --out " + dir + "/o --prior " + dir + "/prior.txt",
                {where.c_str()});
}

// Odometry at its own rate: a prior with every third pose (10 Hz against the 30 Hz frames) is
// interpolated at the frame stamps; a gap wider than --prior-max-gap is an error naming the frame.
TEST(CliRun, PriorIsInterpolatedAtTheFrameStamps) {
  const std::string dir = tessera::testing::makeTempDir("cli-run-gap");
  const std::vector<std::string> poses = dataLines(sequence() + "/prior/drift-0.07.txt");
  ASSERT_EQ(poses.size(), 36u);
  {
    std::ofstream out(dir + "/prior.txt");
    for (std::size_t k = 0; k < poses.size(); ++k) {
      if (k % 3 == 0 || k + 1 == poses.size()) out << poses[k] << "\n";
    }
  }
  const tessera::testing::CommandResult full =
      run("run " + sequence() + " --out " + dir + "/full --variant prior-only");
  ASSERT_EQ(full.code, 0) << full.out;
  const tessera::testing::CommandResult r =
      run("run " + sequence() + " --out " + dir + "/o --variant prior-only --prior " + dir +
          "/prior.txt");
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json j = readJson(dir + "/o/run.json");
  EXPECT_EQ(j["prior_at_frames"]["exact"], 13);
  EXPECT_EQ(j["prior_at_frames"]["interpolated"], 23);
  EXPECT_EQ(j["prior_at_frames"]["nearest"], 0);
  EXPECT_EQ(j["prior_at_frames"]["max_gap_s"], 0.25);
  EXPECT_EQ(readJson(dir + "/full/run.json")["prior_at_frames"]["exact"], 36);
  // prior-only re-anchors the prior by one rigid transform, so between two exact poses the
  // interpolated translations lie evenly on the straight line (the printed precision: 1e-6 m).
  const std::vector<std::string> a = dataLines(dir + "/full/trajectory.txt");
  const std::vector<std::string> b = dataLines(dir + "/o/trajectory.txt");
  ASSERT_EQ(a.size(), b.size());
  auto position = [](const std::string& line) {
    std::istringstream in(line);
    double t;
    std::array<double, 3> x{};
    in >> t >> x[0] >> x[1] >> x[2];
    return x;
  };
  for (std::size_t k = 0; k + 3 < b.size(); k += 3) {
    EXPECT_EQ(a[k], b[k]) << "frame " << k;  // exact poses are used as they are
    const std::array<double, 3> p0 = position(b[k]), p3 = position(b[k + 3]);
    for (std::size_t m : {1u, 2u}) {
      const std::array<double, 3> p = position(b[k + m]);
      for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(p[c], p0[c] + (p3[c] - p0[c]) * static_cast<double>(m) / 3.0, 2e-6)
            << "frame " << k + m;
      }
    }
  }
  // 10 Hz poses are 0.1 s apart: with a 0.05 s limit, frame 1 has neither.
  expectFailure("run " + sequence() + " --out " + dir + "/n --variant prior-only --prior " + dir +
                    "/prior.txt --prior-max-gap 0.05",
                {"prior.txt: no pose within 0.02 s of frame 1 (stamp",
                 "and no two poses at most 0.05 s apart around it"});
}

// Wheel odometry describes the robot's base, not the camera: with the camera's pose in the base
// given, a base-frame prior gives the camera prior back.
TEST(CliRun, PriorOfTheRobotBaseIsMovedToTheCamera) {
  const std::string dir = tessera::testing::makeTempDir("cli-run-base");
  const std::string mount = "0.10 -0.02 0.35 -0.5 0.5 -0.5 0.5";  // optical frame on a base
  const core::SE3 camera_in_base = datasets::parseTumPose(mount, "test");
  const core::Trajectory camera = datasets::readTumTrajectory(sequence() + "/prior/drift-0.07.txt");
  datasets::writeTumTrajectory(dir + "/base.txt",
                               camera.transformed(core::SE3(), camera_in_base.inverse()));
  ASSERT_EQ(run("run " + sequence() + " --out " + dir + "/cam --variant prior-only").code, 0);
  const tessera::testing::CommandResult r =
      run("run " + sequence() + " --out " + dir + "/o --variant prior-only --prior " + dir +
          "/base.txt --prior-camera-pose '" + mount + "'");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(readJson(dir + "/o/run.json")["prior_camera_pose"], mount);
  const core::Trajectory a = datasets::readTumTrajectory(dir + "/cam/trajectory.txt");
  const core::Trajectory b = datasets::readTumTrajectory(dir + "/o/trajectory.txt");
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_LT((a[k].pose.matrix() - b[k].pose.matrix()).norm(), 1e-6) << "frame " << k;
  }
  // Without the mount the base's motion is taken for the camera's: far off.
  ASSERT_EQ(run("run " + sequence() + " --out " + dir + "/raw --variant prior-only --prior " + dir +
                "/base.txt")
                .code,
            0);
  const core::Trajectory c = datasets::readTumTrajectory(dir + "/raw/trajectory.txt");
  EXPECT_GT((a.back().pose.translation() - c.back().pose.translation()).norm(), 0.05);
  expectFailure("run " + sequence() + " --out " + dir + "/x --variant prior-only --prior " + dir +
                    "/base.txt --prior-camera-pose '1 2 3 0 0 0'",
                {"--prior-camera-pose: expected 7 values (tx ty tz qx qy qz qw), found 6"});
}

TEST(CliRun, VariantNeedingAPriorFailsClearlyWithoutOne) {
  // The same frames without the prior/ folder.
  const std::string dir = partialCopy(
      "cli-run-noprior", {"rgb.txt", "depth.txt", "intrinsics.yaml", "groundtruth.txt"});
  expectFailure("run " + dir + " --out " + dir + "/o --variant ours-prior",
                {"needs an odometry prior: pass --prior FILE"});
  // `ours` needs none, and without masks/ there is no IoU.
  const tessera::testing::CommandResult ours =
      run("run " + dir + " --out " + dir + "/o --variant ours --frames 0:4");
  ASSERT_EQ(ours.code, 0) << ours.out;
  EXPECT_EQ(ours.out.find("IoU"), std::string::npos) << ours.out;
}

// Intrinsics: a folder without a file runs on the named fallback and says so (stderr and
// run.json); --intrinsics and --depth-scale choose, and run.json records the choice.
TEST(CliRun, IntrinsicsAndDepthScaleAreChosenAndRecorded) {
  const std::string dir =
      partialCopy("cli-run-nointrinsics", {"rgb.txt", "depth.txt", "groundtruth.txt"});
  const tessera::testing::CommandResult guess =
      run("run " + dir + " --out " + dir + "/a --variant dense-static --frames 0:3");
  ASSERT_EQ(guess.code, 0) << guess.out;
  EXPECT_NE(guess.out.find("no intrinsics file; using preset tum-ros-default"), std::string::npos)
      << guess.out;
  nlohmann::json j = readJson(dir + "/a/run.json");
  EXPECT_EQ(j["intrinsics"]["fx"], 525.0);
  EXPECT_NE(j["intrinsics"]["source"].get<std::string>().find("tum-ros-default"),
            std::string::npos);
  EXPECT_EQ(j["depth_scale"], 5000.0);

  const tessera::testing::CommandResult chosen =
      run("run " + dir + " --out " + dir + "/b --variant dense-static --frames 0:3 --intrinsics " +
          sequence() + "/intrinsics.yaml --depth-scale 4000");
  ASSERT_EQ(chosen.code, 0) << chosen.out;
  EXPECT_EQ(chosen.out.find("no intrinsics file"), std::string::npos) << chosen.out;
  j = readJson(dir + "/b/run.json");
  EXPECT_NE(j["intrinsics"]["source"].get<std::string>().find("override"), std::string::npos);
  EXPECT_EQ(j["depth_scale"], 4000.0);

  const tessera::testing::CommandResult preset =
      run("run " + dir + " --out " + dir +
          "/c --variant dense-static --frames 0:3 --intrinsics "
          "tum-fr3");
  ASSERT_EQ(preset.code, 0) << preset.out;
  EXPECT_EQ(readJson(dir + "/c/run.json")["intrinsics"]["fx"], 535.4);
  const tessera::testing::CommandResult unknown =
      run("run " + dir + " --out " + dir + "/d --variant dense-static --intrinsics kinect");
  EXPECT_EQ(unknown.code, 1) << unknown.out;
  EXPECT_NE(unknown.out.find("unknown intrinsics preset 'kinect'"), std::string::npos)
      << unknown.out;
}

// The test sequence with frame 3 listing frame 2's images again (a driver that re-sent its last
// buffer).
std::string withFrame3Repeating(const std::string& tag) {
  const std::string dir = partialCopy(tag, {"intrinsics.yaml", "groundtruth.txt"});
  for (const char* list : {"rgb.txt", "depth.txt"}) {
    const std::vector<std::string> lines = dataLines(sequence() + "/" + list);
    std::ofstream out(dir + "/" + list);
    for (std::size_t i = 0; i < lines.size(); ++i) {
      const std::string stamp = lines[i].substr(0, lines[i].find(' '));
      const std::size_t src = i == 3 ? 2 : i;
      out << stamp << lines[src].substr(lines[src].find(' ')) << "\n";
    }
  }
  return dir;
}

// The repeated frame is not measured, and run.json says why.
TEST(CliRun, RepeatedFramesAreRecorded) {
  const std::string dir = withFrame3Repeating("cli-run-repeat");
  const tessera::testing::CommandResult r =
      run("run " + dir + " --out " + dir + "/o --variant dense-static --frames 0:6");
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json j = readJson(dir + "/o/run.json");
  EXPECT_EQ(j["frames"]["tracked"], 4);  // not the first frame and not frame 3
  EXPECT_EQ(j["frames"]["repeated"], 1);
  EXPECT_NE(r.out.find(": 6 frames (4 tracked, 1 repeated),"), std::string::npos) << r.out;
  ASSERT_EQ(j["frames"]["fallback"].size(), 2u);
  EXPECT_EQ(j["frames"]["fallback"][1]["frame"], 3);
  EXPECT_EQ(j["frames"]["fallback"][1]["reason"],
            "repeated colour and depth image: the previous frame's pose");
  EXPECT_EQ(j["per_frame"][3]["repeated"], "colour+depth");
  EXPECT_FALSE(j["per_frame"][2].contains("repeated"));
  EXPECT_EQ(j["parameters"]["skip_repeated_frames"], true);
  const std::vector<std::string> traj = dataLines(dir + "/o/trajectory.txt");
  ASSERT_EQ(traj.size(), 6u);
  EXPECT_EQ(traj[3].substr(traj[3].find(' ')), traj[2].substr(traj[2].find(' ')));
}

// `tessera info --check-all` counts them before any run.
TEST(CliInfo, TheFullCheckCountsRepeatedFrames) {
  const std::string dir = withFrame3Repeating("cli-info-repeat");
  const tessera::testing::CommandResult r = run("info " + dir + " --check-all");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("frames_checked 36\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("repeated_frames 1 (colour and depth 1, colour only 0, depth only 0;"),
            std::string::npos)
      << r.out;
  // Without the full check nothing is decoded beyond frame 0, so nothing is claimed.
  const tessera::testing::CommandResult quick = run("info " + dir);
  ASSERT_EQ(quick.code, 0) << quick.out;
  EXPECT_EQ(quick.out.find("repeated_frames"), std::string::npos) << quick.out;
}

TEST(CliRun, UnknownVariantIsRejected) {
  const tessera::testing::CommandResult r =
      run("run " + sequence() + " --out /tmp/x --variant best");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.out.find("--variant"), std::string::npos) << r.out;
}

}  // namespace
