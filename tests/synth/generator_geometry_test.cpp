// Ground truth consistency of generated sequences (sensor model off): depth lies on the
// surfaces' planes, object poses agree with the masks, masks agree with surfaces, and the
// output opens as a TUM sequence with ground truth for every frame.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <set>

#include "datasets/synth/generator.h"
#include "datasets/synth/scene_geometry.h"
#include "datasets/synth/scene_model.h"
#include "datasets/tum_sequence.h"
#include "datasets/tum_trajectory.h"
#include "eval/rpe.h"
#include "slam/render/renderer.h"
#include "synth_test_scene.h"
#include "tests/testing/test_data.h"

namespace tessera::synth {
namespace {

using core::Vec3;

struct Plane {
  std::uint16_t instance = 0;
  bool object_frame = false;
  Vec3 n;
  double d = 0;
};

class GeneratedSequence : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string(tessera::testing::makeTempDir("synth-geometry"));
    Scene s = testing::smallScene();
    s.sensor_enabled = false;
    GeneratorOptions opt;
    opt.out_dir = *dir_;
    opt.frames = 6;
    generateSequence(s, opt);
  }
  static void TearDownTestSuite() { delete dir_; }

  static nlohmann::json sceneJson() {
    return nlohmann::json::parse(testing::readFile(*dir_ + "/scene.json"));
  }
  static std::map<std::uint16_t, Plane> planes() {
    std::map<std::uint16_t, Plane> out;
    const nlohmann::json j = sceneJson();  // a named copy: iterating a temporary's member dangles
    for (const auto& f : j["surfaces"]) {
      Plane p;
      p.instance = f["instance_id"].get<std::uint16_t>();
      p.object_frame = f["frame"] == "object";
      p.n = Vec3(f["n"][0].get<double>(), f["n"][1].get<double>(), f["n"][2].get<double>());
      p.d = f["d"].get<double>();
      out[f["id"].get<std::uint16_t>()] = p;
    }
    return out;
  }
  static std::string* dir_;
};
std::string* GeneratedSequence::dir_ = nullptr;

cv::Mat read16(const std::string& path) {
  cv::Mat m = cv::imread(path, cv::IMREAD_UNCHANGED);
  EXPECT_EQ(m.type(), CV_16U) << path;
  return m;
}

TEST_F(GeneratedSequence, OpensAsTumSequenceWithGroundTruthForEveryFrame) {
  const datasets::TumSequence seq(*dir_);
  ASSERT_EQ(seq.size(), 6u);
  EXPECT_EQ(seq.groundTruthInfo().covered, 6u);
  EXPECT_EQ(seq.intrinsics().source, datasets::IntrinsicsSource::kIntrinsicsYaml);
  EXPECT_NEAR(seq.frameRate(), 30.0, 1e-6);
  EXPECT_NEAR(seq.frame(0).stamp, kStampEpoch, 1e-9);
  const datasets::TumFrame f = seq.loadFrame(3);
  EXPECT_EQ(f.rgb.cols, 160);
  EXPECT_EQ(f.depth.rows, 120);
  ASSERT_TRUE(f.groundtruth);
  const SceneModel model(testing::smallScene(), 1);
  const core::SE3 T = model.cameraPose(3.0 / 30.0);
  EXPECT_LT((f.groundtruth->translation() - T.translation()).norm(), 1e-8);
  EXPECT_DOUBLE_EQ(seq.depthScale(), 5000.0);
  const core::Intrinsics K = seq.intrinsics().K;
  EXPECT_TRUE(K == model.intrinsics());
}

TEST_F(GeneratedSequence, DepthOfEveryPlanarSurfaceLiesOnItsPlane) {
  const datasets::TumSequence seq(*dir_);
  const auto table = planes();
  const core::Intrinsics K = seq.intrinsics().K;
  std::vector<core::Trajectory> objects;
  for (int id = 1; id <= 2; ++id) {
    objects.push_back(
        datasets::readTumTrajectory(*dir_ + "/objects/" + std::to_string(id) + ".txt"));
  }
  std::size_t checked = 0;
  for (std::size_t i = 0; i < seq.size(); ++i) {
    const datasets::TumFrame f = seq.loadFrame(i);
    const cv::Mat surf = read16(*dir_ + "/surfaces/" + datasets::formatStamp(f.stamp) + ".png");
    for (int v = 0; v < surf.rows; ++v) {
      for (int u = 0; u < surf.cols; ++u) {
        const std::uint16_t s = surf.at<std::uint16_t>(v, u);
        const float z = f.depth.at<float>(v, u);
        if (s == 0 || z <= 0) continue;
        const Plane& p = table.at(s);
        Vec3 x = *f.groundtruth * K.backProject(u, v, z);
        if (p.object_frame) x = objects[p.instance - 1][i].pose.inverse() * x;
        // PNG depth is quantised to 1/5000 m: half a step along the ray, plus the 1e-4 m rule.
        const double ray = K.backProject(u, v, 1.0).norm();
        EXPECT_LE(std::abs(p.n.dot(x) + p.d), 0.5 / 5000.0 * ray + 1e-4) << "surface " << s;
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 6u * 160u * 100u);
}

TEST(RenderedDepth, LiesOnThePlanesToATenthOfAMillimetre) {
  // Straight from the renderer (float depth, no PNG quantisation).
  Scene s = testing::smallScene();
  const SceneModel model(s, 1);
  render::Renderer renderer;
  std::vector<render::MeshInstance> inst;
  double worst = 0;
  for (double t : {0.0, 0.5, 1.0}) {
    model.instancesAt(t, inst);
    const core::SE3 T = model.cameraPose(t);
    const render::RenderOutput out = renderer.render(inst, T, model.intrinsics());
    for (int v = 0; v < out.depth.rows; ++v) {
      for (int u = 0; u < out.depth.cols; ++u) {
        const std::uint16_t id = out.surface.at<std::uint16_t>(v, u);
        if (id == 0) continue;
        const auto [n, d] = model.worldPlane(model.surfaces()[id - 1u], t);
        const Vec3 x = T * model.intrinsics().backProject(u, v, out.depth.at<float>(v, u));
        worst = std::max(worst, std::abs(n.dot(x) + d));
      }
    }
  }
  EXPECT_LT(worst, 1e-4);
}

TEST_F(GeneratedSequence, ObjectPosesAgreeWithMasks) {
  const datasets::TumSequence seq(*dir_);
  const Scene scene = testing::smallScene();
  const core::Intrinsics K = seq.intrinsics().K;
  std::size_t boxes_checked = 0;
  for (std::size_t k = 0; k < scene.objects.size(); ++k) {
    const std::uint16_t id = static_cast<std::uint16_t>(k + 1);
    const core::Trajectory traj =
        datasets::readTumTrajectory(*dir_ + "/objects/" + std::to_string(id) + ".txt");
    ASSERT_EQ(traj.size(), seq.size());
    const std::vector<core::SE3> box_poses = stackBoxPoses(scene.objects[k]);
    const StackBounds bounds = stackBounds(scene.objects[k]);
    for (std::size_t i = 0; i < seq.size(); ++i) {
      const datasets::TumFrame f = seq.loadFrame(i);
      const cv::Mat mask = read16(*dir_ + "/masks/" + datasets::formatStamp(f.stamp) + ".png");
      const cv::Mat mine = mask == id;
      ASSERT_GT(cv::countNonZero(mine), 50) << "object " << id << " frame " << i;
      const cv::Rect bb = cv::boundingRect(mine);
      // The projected centre of the stack lies inside its mask's bounding box.
      const Vec3 centre = traj[i].pose * Vec3(0, 0, 0.5 * bounds.max.z());
      const Vec3 c_cam = f.groundtruth->inverse() * centre;
      const Eigen::Vector2d uv = K.project(c_cam);
      EXPECT_TRUE(bb.contains(
          cv::Point(static_cast<int>(std::lround(uv.x())), static_cast<int>(std::lround(uv.y())))))
          << "object " << id << " frame " << i;
      // Every mask pixel back-projects into one of the stack's boxes (1 cm margin).
      for (int v = 0; v < mask.rows; ++v) {
        for (int u = 0; u < mask.cols; ++u) {
          if (mask.at<std::uint16_t>(v, u) != id) continue;
          const Vec3 x = traj[i].pose.inverse() *
                         (*f.groundtruth * K.backProject(u, v, f.depth.at<float>(v, u)));
          bool inside = false;
          for (std::size_t b = 0; b < box_poses.size() && !inside; ++b) {
            const Vec3 local = box_poses[b].inverse() * x;
            inside = (local.cwiseAbs() - scene.objects[k].boxes[b].size / 2).maxCoeff() < 0.01;
          }
          EXPECT_TRUE(inside) << "object " << id << " frame " << i << " pixel " << u << "," << v;
          ++boxes_checked;
        }
      }
    }
  }
  EXPECT_GT(boxes_checked, 1000u);
}

TEST_F(GeneratedSequence, EverySurfaceIdMapsToOneInstanceAndPeopleAreNonPlanar) {
  const datasets::TumSequence seq(*dir_);
  const auto table = planes();
  const nlohmann::json j = sceneJson();
  std::set<std::uint16_t> people;
  for (const auto& i : j["instances"]) {
    if (i["kind"] == "person") people.insert(i["id"].get<std::uint16_t>());
  }
  ASSERT_EQ(people.size(), 2u);
  std::set<std::uint16_t> seen_people;
  for (std::size_t i = 0; i < seq.size(); ++i) {
    const std::string name = datasets::formatStamp(seq.frame(i).stamp) + ".png";
    const cv::Mat mask = read16(*dir_ + "/masks/" + name);
    const cv::Mat surf = read16(*dir_ + "/surfaces/" + name);
    std::map<std::uint16_t, std::set<std::uint16_t>> instances_of;
    for (int v = 0; v < mask.rows; ++v) {
      for (int u = 0; u < mask.cols; ++u) {
        const std::uint16_t s = surf.at<std::uint16_t>(v, u), m = mask.at<std::uint16_t>(v, u);
        if (s == 0) {
          EXPECT_TRUE(people.count(m)) << "non-planar pixel not a person, frame " << i;
          seen_people.insert(m);
        } else {
          instances_of[s].insert(m);
          EXPECT_EQ(table.at(s).instance, m) << "surface " << s << " frame " << i;
        }
      }
    }
    for (const auto& [s, ids] : instances_of) EXPECT_EQ(ids.size(), 1u) << s;
  }
  EXPECT_EQ(seen_people, people);
}

TEST_F(GeneratedSequence, SceneJsonDescribesIdsAndDynamicShare) {
  const nlohmann::json j = sceneJson();
  EXPECT_EQ(j["generator"]["seed"], 7);
  EXPECT_EQ(j["instances"][0]["kind"], "static");
  EXPECT_EQ(j["instances"][1]["kind"], "planar_rigid");
  EXPECT_EQ(j["instances"][1]["name"], "a");
  const auto& share = j["dynamic_share"];
  ASSERT_EQ(share["per_frame"].size(), 6u);
  double mx = 0;
  for (const auto& v : share["per_frame"]) mx = std::max(mx, v.get<double>());
  EXPECT_GT(mx, 0.05);
  EXPECT_NEAR(share["max"].get<double>(), mx, 1e-9);
  // Static surfaces include walls, floor and furniture faces.
  std::size_t static_faces = 0;
  for (const auto& f : j["surfaces"]) static_faces += f["instance_id"] == 0;
  EXPECT_EQ(static_faces, 6u + 6u + 1u);
}

TEST(GeneratedPrior, HasTheRequestedDriftPerSecond) {
  Scene s = testing::smallScene();
  s.width = 32;
  s.height = 24;
  s.duration = 12.0;
  s.sensor_enabled = false;
  s.camera.path = {
      {0, -2.4, 0, 0, 0, false}, {6, -1.0, 0.6, 30, 0, false}, {12, -2.2, -0.4, -10, 0, false}};
  const std::string dir = tessera::testing::makeTempDir("synth-prior");
  GeneratorOptions opt;
  opt.out_dir = dir;
  generateSequence(s, opt);
  const core::Trajectory gt = datasets::readTumTrajectory(dir + "/groundtruth.txt");
  const core::Trajectory prior = datasets::readTumTrajectory(dir + "/prior/drift-0.07.txt");
  ASSERT_EQ(prior.size(), gt.size());
  const eval::RpeResult r = eval::computeRpe(gt, prior);
  EXPECT_NEAR(r.trans.rmse, 0.07, 0.007);
}

}  // namespace
}  // namespace tessera::synth

namespace tessera::synth {
namespace {

TEST(GeneratedExistence, ObjectsExistOnlyDuringTheirInterval) {
  Scene s = testing::smallScene();
  s.width = 80;
  s.height = 60;
  s.sensor_enabled = false;
  s.objects[1].t_begin = 1.0 / 30.0;  // appears in frame 1
  s.objects[1].t_end = 2.0 / 30.0;    // gone after frame 2
  const std::string dir = tessera::testing::makeTempDir("synth-exist");
  GeneratorOptions opt;
  opt.out_dir = dir;
  opt.frames = 5;
  generateSequence(s, opt);
  const core::Trajectory b = datasets::readTumTrajectory(dir + "/objects/2.txt");
  ASSERT_EQ(b.size(), 2u);
  EXPECT_NEAR(b[0].stamp, kStampEpoch + 1.0 / 30.0, 1e-9);
  EXPECT_EQ(datasets::readTumTrajectory(dir + "/objects/1.txt").size(), 5u);
  const datasets::TumSequence seq(dir);
  for (std::size_t i = 0; i < seq.size(); ++i) {
    const cv::Mat mask =
        read16(dir + "/masks/" + datasets::formatStamp(seq.frame(i).stamp) + ".png");
    EXPECT_EQ(cv::countNonZero(mask == 2) > 0, i == 1 || i == 2) << "frame " << i;
  }
}

}  // namespace
}  // namespace tessera::synth
