#pragma once
// A small scene for the synth tests: a 6 x 5 m room, a cabinet, a poster, two moving stacks
// (one pushed by a person), a walking person, and a camera creeping forward, all in view at
// 160 x 120. Plus file helpers.
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "datasets/synth/scene.h"

namespace tessera::synth::testing {

inline Scene smallScene() {
  Scene s;
  s.name = "small";
  s.description = "test scene";
  s.width = 160;
  s.height = 120;
  s.duration = 1.0;
  s.seed = 7;
  s.room.size = core::Vec3(6.0, 5.0, 3.0);
  s.room.floor = TextureSpec("concrete");
  s.room.wall_east = TextureSpec("blocks");
  s.camera.height = 1.0;
  s.camera.tilt_deg = 5.0;
  s.camera.path = {{0.0, -2.4, 0.0, 0.0, 0.0, false}, {1.0, -2.2, 0.05, 3.0, 0.0, false}};
  s.furniture.push_back(
      FurnitureBox{"cabinet", {0.5, 1.0, 1.8}, {2.6, -1.5, 0.0}, 0.0, TextureSpec("metal")});
  s.posters.push_back(Poster{"poster", "east", 0.5, 1.6, 0.6, 0.8, TextureSpec("poster")});
  PlanarObject a;
  a.name = "a";
  a.boxes = {StackBox{{0.6, 0.8, 0.5}, 0, 0, 0, TextureSpec("cardboard")},
             StackBox{{0.5, 0.7, 0.4}, 0.02, 0.01, 4.0, TextureSpec("cardboard")}};
  a.path = {{0.0, 0.5, 0.6, 180.0, 0.0, false}, {1.0, 0.3, 0.7, 190.0, 0.0, false}};
  PlanarObject b;
  b.name = "b";
  b.boxes = {StackBox{{0.5, 0.6, 0.6}, 0, 0, 0, TextureSpec("cardboard")}};
  b.path = {{0.0, 0.8, -0.7, 0.0, 0.0, false}, {1.0, 0.8, -0.9, -10.0, 0.0, false}};
  s.objects = {a, b};
  Person walker;
  walker.name = "walker";
  walker.height = 1.7;
  walker.path = {{0.0, 2.0, 0.8, -90.0, 0.0, false}, {1.0, 2.0, -0.2, -90.0, 0.0, false}};
  Person pusher;
  pusher.name = "pusher";
  pusher.pushes = "a";
  s.people = {walker, pusher};
  return s;
}

inline std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Relative path -> content of every regular file under `dir`.
inline std::map<std::string, std::string> readTree(const std::string& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir)) {
    if (e.is_regular_file()) {
      files[std::filesystem::relative(e.path(), dir).string()] = readFile(e.path().string());
    }
  }
  return files;
}

}  // namespace tessera::synth::testing
