// The project's scenes. Each builder fills a GltfBuilder; make_scenes writes the result.
//
// Light intensities follow KHR_lights_punctual's units (lux, candela) but are scaled for the
// engine's default exposure of 1: a Lambert surface of albedo a under a sun of E lux shows
// a * E / pi, so E ~ 3 puts a white wall in sunlight near 1.0. Emissive highlights are far
// above that on purpose (HDR bokeh sources).
#pragma once

#include <span>
#include <string_view>

#include "gltf_builder.h"

namespace scenes {

struct SceneEntry {
  std::string_view name;         // file is <name>.glb
  std::string_view description;  // one line for --help
  void (*build)(GltfBuilder&);
};

void build_teapots(GltfBuilder& scene);
void build_atrium(GltfBuilder& scene);
void build_bokeh(GltfBuilder& scene);
void build_fence(GltfBuilder& scene);

// All scenes in the order they are written.
std::span<const SceneEntry> all_scenes();

}  // namespace scenes
