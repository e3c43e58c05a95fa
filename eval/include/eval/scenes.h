// The project scenes dof eval runs on, each with its lens focused on its subject (as
// scripts/run.sh uses them), on a full-frame (36 mm) sensor.
#pragma once

#include <span>
#include <string>
#include <string_view>

#include "base/lens.h"

namespace eval {

struct SceneLens {
  std::string_view name;  // the scene is NAME.glb in the scene folder
  base::ThinLens lens;
};

// teapots, bokeh, atrium, fence: the default order of --scenes.
std::span<const SceneLens> scene_lenses();
// nullptr when no scene has this name.
const SceneLens* find_scene_lens(std::string_view name);
// "teapots, bokeh, atrium, fence" (separator ", ") or "teapots,bokeh,atrium,fence" (",").
std::string scene_names(std::string_view separator);

}  // namespace eval
