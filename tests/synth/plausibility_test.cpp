#include "datasets/synth/plausibility.h"

#include <gtest/gtest.h>

#include "synth_test_scene.h"

namespace tessera::synth {
namespace {

bool mentions(const std::vector<std::string>& problems, const std::string& what) {
  for (const std::string& p : problems) {
    if (p.find(what) != std::string::npos) return true;
  }
  return false;
}

TEST(Plausibility, SmallSceneIsPlausible) {
  const auto problems = checkPlausibility(testing::smallScene());
  EXPECT_TRUE(problems.empty()) << problems.front();
}

TEST(Plausibility, FlagsWallsOverlapsAndSpeeds) {
  Scene s = testing::smallScene();
  s.objects[1].path.back().x = 2.95;  // into the east wall
  EXPECT_TRUE(mentions(checkPlausibility(s), "object 'b' is inside a wall"));
  s = testing::smallScene();
  s.objects[1].path = {{0.0, 0.5, 0.4, 180.0, 0.0, false}};  // onto object a
  EXPECT_TRUE(mentions(checkPlausibility(s), "object 'a' intersects object 'b'"));
  s = testing::smallScene();
  s.camera.path.back().x = 0.2;  // 2.6 m in 1 s, and into object a
  const auto problems = checkPlausibility(s);
  EXPECT_TRUE(mentions(problems, "the robot drives at"));
  EXPECT_TRUE(mentions(problems, "the robot intersects object 'a'"));
  s = testing::smallScene();
  s.people[0].path = {{0.0, 2.6, -1.5, 0.0, 0.0, false}};  // inside the cabinet
  EXPECT_TRUE(mentions(checkPlausibility(s), "person 'walker' intersects furniture 'cabinet'"));
}

}  // namespace
}  // namespace tessera::synth
