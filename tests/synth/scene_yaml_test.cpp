#include "datasets/synth/scene_yaml.h"

#include <gtest/gtest.h>

#include <fstream>

#include "datasets/synth/presets.h"
#include "slam/core/error.h"
#include "synth_test_scene.h"
#include "tests/testing/test_data.h"

namespace tessera::synth {
namespace {

/// The message of the InputError that parsing `text` throws ("" if none).
std::string errorOf(const std::string& text) {
  try {
    parseSceneYaml(text, "scene.yaml");
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "";
}

const char* kMinimal =
    "name: tiny\n"                          // 1
    "duration: 2\n"                         // 2
    "camera:\n"                             // 3
    "  height: 1.1\n"                       // 4
    "  path:\n"                             // 5
    "    - {t: 0, x: 0, y: 0, yaw: 0}\n"    // 6
    "    - {t: 2, x: 1, y: 0, yaw: 10}\n";  // 7

TEST(SceneYaml, MinimalFileTakesTheDefaults) {
  const Scene s = parseSceneYaml(kMinimal, "scene.yaml");
  EXPECT_EQ(s.name, "tiny");
  EXPECT_EQ(s.width, 640);
  EXPECT_DOUBLE_EQ(s.fps, 30.0);
  EXPECT_DOUBLE_EQ(s.camera.height, 1.1);
  ASSERT_EQ(s.camera.path.size(), 2u);
  EXPECT_DOUBLE_EQ(s.camera.path[1].yaw_deg, 10.0);
  EXPECT_EQ(s.room.floor.kind, "concrete");
  EXPECT_TRUE(s.sensor_enabled);
}

TEST(SceneYaml, EveryPresetRoundTripsExactly) {
  for (const PresetInfo& p : presetList()) {
    SCOPED_TRACE(p.name);
    const Scene s = makePreset(p.name);
    const std::string text = sceneToYaml(s);
    const Scene back = parseSceneYaml(text, p.name + ".yaml");
    EXPECT_EQ(sceneToYaml(back), text);
    EXPECT_EQ(back.objects.size(), s.objects.size());
    EXPECT_EQ(back.people.size(), s.people.size());
  }
  // Also optional fields: explicit intrinsics, seeds, t_end, stops, sensor off.
  Scene s = testing::smallScene();
  s.intrinsics = core::Intrinsics{131.25, 131.0, 79.625, 59.5, 160, 120};
  s.objects[1].t_end = 0.5;
  s.objects[1].boxes[0].texture.seed = 99;
  s.camera.path[0].stop = true;
  s.sensor_enabled = false;
  s.sensor.colour_sigma = 1.25;
  const std::string text = sceneToYaml(s);
  EXPECT_EQ(sceneToYaml(parseSceneYaml(text, "x.yaml")), text);
}

TEST(SceneYaml, LoadsFromAFile) {
  const std::string dir = tessera::testing::makeTempDir("synth-yaml");
  saveSceneYaml(dir + "/s.yaml", testing::smallScene());
  const Scene s = loadSceneYaml(dir + "/s.yaml");
  EXPECT_EQ(s.name, "small");
  EXPECT_THROW(loadSceneYaml(dir + "/missing.yaml"), core::InputError);
}

TEST(SceneYaml, UnknownKeyNamesFileAndLine) {
  const std::string e = errorOf(std::string(kMinimal) + "objects:\n  - name: a\n    colour: red\n");
  EXPECT_NE(e.find("scene.yaml:10:"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key 'colour'"), std::string::npos) << e;
  const std::string top = errorOf(std::string("fsp: 30\n") + kMinimal);
  EXPECT_NE(top.find("scene.yaml:1:"), std::string::npos) << top;
}

TEST(SceneYaml, WrongTypeNamesFileAndLine) {
  const std::string e = errorOf(std::string("width: wide\n") + kMinimal);
  EXPECT_NE(e.find("scene.yaml:1:"), std::string::npos) << e;
  EXPECT_NE(e.find("integer"), std::string::npos) << e;
  const std::string v =
      errorOf(std::string(kMinimal) + "furniture:\n  - {name: t, size: [1, 2], texture: wood}\n");
  EXPECT_NE(v.find("scene.yaml:9:"), std::string::npos) << v;
  const std::string k =
      errorOf(std::string(kMinimal) + "furniture:\n  - {name: t, texture: {kind: marble}}\n");
  EXPECT_NE(k.find("scene.yaml:9:"), std::string::npos) << k;
  EXPECT_NE(k.find("marble"), std::string::npos) << k;
}

TEST(SceneYaml, NonIncreasingWaypointTimesNameFileAndLine) {
  const std::string e = errorOf(
      "camera:\n"
      "  path:\n"
      "    - {t: 0, x: 0, y: 0, hold: 2}\n"
      "    - {t: 1.5, x: 1, y: 0}\n");
  EXPECT_NE(e.find("scene.yaml:4:"), std::string::npos) << e;
  EXPECT_NE(e.find("times must increase"), std::string::npos) << e;
}

TEST(SceneYaml, OtherErrorsNameTheLine) {
  EXPECT_NE(errorOf(std::string(kMinimal) + "people:\n  - {name: p, pushes: nothing}\n")
                .find("scene.yaml:9:"),
            std::string::npos);
  EXPECT_NE(errorOf("camera: [1, 2\n").find("scene.yaml:"), std::string::npos);  // syntax
  EXPECT_NE(errorOf(std::string(kMinimal) + "intrinsics: kinect-9\n").find("scene.yaml:8:"),
            std::string::npos);
  EXPECT_NE(errorOf("duration: 1\n").find("camera"), std::string::npos);
}

}  // namespace
}  // namespace tessera::synth
