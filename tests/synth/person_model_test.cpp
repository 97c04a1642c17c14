#include "datasets/synth/person_model.h"

#include <gtest/gtest.h>

#include "datasets/synth/presets.h"
#include "datasets/synth/scene_geometry.h"
#include "datasets/synth/scene_model.h"

namespace tessera::synth {
namespace {

TEST(PersonModel, PusherKeepsBothHandsOnTheBackFace) {
  Scene s = makePreset("push-clear");
  resizeScene(s, 80, 60);
  const SceneModel model(s, 2);
  const StackBounds b = stackBounds(s.objects[0]);
  const double H = s.people[0].height;
  for (double t : {0.0, 6.0, 8.0, 12.0}) {
    const core::SE3 T_wo = model.objectPose(0, t);
    int hands = 0;
    for (const BodyPart& p : model.personParts(0, t)) {
      if (p.mesh != PersonModel::handMesh()) continue;
      ++hands;
      const core::Vec3 tip = T_wo.inverse() * (p.T_person_part * core::Vec3(0, 0, 0.05 * H));
      EXPECT_NEAR(tip.x(), b.min.x(), 0.03) << "t " << t;  // touching the back face
      EXPECT_GT(tip.y(), b.min.y());
      EXPECT_LT(tip.y(), b.max.y());
      EXPECT_GT(tip.z(), 0.5);
      EXPECT_LT(tip.z(), b.max.z());
    }
    EXPECT_EQ(hands, 2);
  }
}

TEST(PersonModel, WalkersKeepAFootOnTheFloorAndSwingTheirLegs) {
  Scene s = makePreset("walking");
  resizeScene(s, 80, 60);
  const SceneModel model(s, 2);
  double min_gap = 1.0, max_lift = 0.0;
  for (double t = 1.0; t < 5.0; t += 0.1) {
    double lowest = 1e9, highest = -1e9;
    for (const BodyPart& p : model.personParts(0, t)) {
      if (p.mesh != PersonModel::footMesh()) continue;
      const double z = p.T_person_part.translation().z();
      lowest = std::min(lowest, z);
      highest = std::max(highest, z);
    }
    min_gap = std::min(min_gap, lowest);
    max_lift = std::max(max_lift, highest - lowest);
    EXPECT_LT(lowest, 0.06) << t;  // the stance foot is down (foot centre ~2 cm up)
  }
  EXPECT_GT(min_gap, 0.0);    // never below the floor
  EXPECT_GT(max_lift, 0.02);  // the swing foot lifts
}

TEST(PersonModel, SittingPeopleStayOnTheirSeat) {
  const Scene s = makePreset("sitting");
  const SceneModel model(s, 2);
  for (double t : {0.0, 5.0, 13.0}) {
    for (const BodyPart& p : model.personParts(0, t)) {
      EXPECT_GT(p.T_person_part.translation().z(), 0.0);
      EXPECT_LT(p.T_person_part.translation().z(), 1.5);
    }
  }
}

}  // namespace
}  // namespace tessera::synth
