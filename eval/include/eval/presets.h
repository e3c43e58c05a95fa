// What dof eval runs: every preset of every method in postfx::methods(), in registry order,
// named by the preset's name. Adding a method or a preset to the registry adds its rows.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "postfx/dof.h"
#include "postfx/methods.h"

namespace eval {

struct EvalPreset {
  std::string name;  // the registry's Preset::name
  const postfx::MethodInfo* method = nullptr;
  std::size_t method_index = 0;  // in postfx::methods(): the chart's colour
  const postfx::Preset* preset = nullptr;
  postfx::DofSettings settings;  // method and parameters; lens and threads unset
};

std::vector<EvalPreset> eval_presets();

// The presets shown side by side in the gallery's crops, in registry order: each method's
// "medium" tier preset (its first preset when it has no tier), and every preset that sets a
// switch parameter away from its default (a feature turned off, next to the same method with
// it on), so the crops show what such a feature does.
std::vector<std::string> crop_presets(const std::vector<EvalPreset>& presets);

}  // namespace eval
