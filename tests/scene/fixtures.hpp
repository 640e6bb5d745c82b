// Shared pieces of the scene tests: the message parseScene throws, and a
// scene with lights, a material and three kinds of object.
#pragma once
#include <string>

#include "proc/core/error.hpp"
#include "proc/scene/scene.hpp"

namespace proc::scene::test {

inline std::string errorOf(const std::string& text) {
  try {
    parseScene(text, "s.toml");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

inline const char* kScene = R"(
[render]
size = [96, 64]
spp = 4
[camera]
fov = 30
[[light]]
type = "directional"
direction = [-1, -2, -0.5]
[[light]]
type = "spot"
position = [3, 4, 2]
direction = [-3, -4, -2]
cutoff = 25
exponent = 4
diffuse = [0.5, 0.4, 0.3]
[material.clay]
diffuse = [0.7, 0.4, 0.3]
specular = 0.3
shininess = 25
[object.ball]
type = "sphere"
radius = 0.7
center = [0, 0.7, 0]
material = "clay"
[object.floor]
type = "plane"
size = [6, 6]
[object.hill]
type = "terrain"
size = 33
amplitude = 0.3
cell = 0.1
seed = "12345678901234567890"
translate = [1, 0, -1]
rotate = [0, 30, 0]
)";

}  // namespace proc::scene::test
