#include "eval/scenes.h"

#include <algorithm>
#include <array>

namespace eval {
namespace {

constexpr float kSensorMm = 36.0f;
const std::array<SceneLens, 4> kScenes = {{
    {"teapots", {35.0f, 1.4f, 4.0f, kSensorMm}},
    {"bokeh", {80.0f, 1.8f, 2.35f, kSensorMm}},
    {"atrium", {24.0f, 1.4f, 3.0f, kSensorMm}},
    {"fence", {35.0f, 1.4f, 5.0f, kSensorMm}},
}};

}  // namespace

std::span<const SceneLens> scene_lenses() {
  return kScenes;
}

const SceneLens* find_scene_lens(std::string_view name) {
  const auto it = std::find_if(kScenes.begin(), kScenes.end(),
                               [&](const SceneLens& s) { return s.name == name; });
  return it == kScenes.end() ? nullptr : &*it;
}

std::string scene_names(std::string_view separator) {
  std::string out;
  for (const SceneLens& s : kScenes) {
    if (!out.empty()) out += separator;
    out += s.name;
  }
  return out;
}

}  // namespace eval
