// Reloads a .glb with tinygltf's loader and checks it against what the renderer relies on and
// the generator promises: no loader errors or warnings, consistent accessors with exact
// POSITION bounds, in-range indices, no degenerate triangles, windings that agree with the
// normals, decoded PNG images with repeating trilinear samplers, a 16:9 camera without zfar,
// and KHR_lights_punctual lights.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace scenes {

struct VerifyReport {
  std::vector<std::string> problems;  // empty: the file passed
  std::size_t triangles = 0;          // drawn triangles (per node instance)
  std::size_t primitives = 0;
  std::size_t materials = 0;
  std::size_t textures = 0;
  std::size_t lights = 0;
  std::size_t cameras = 0;
  bool ok() const { return problems.empty(); }
};

VerifyReport verify_glb(const std::string& path);

}  // namespace scenes
