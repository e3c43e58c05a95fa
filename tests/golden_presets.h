// The presets the golden test runs: every preset of every registered method.
#pragma once

#include <string>
#include <vector>

#include "postfx/dof.h"

namespace golden {

struct Preset {
  std::string name;
  postfx::DofSettings settings;
};

inline std::vector<Preset> presets() {
  std::vector<Preset> out;
  for (const postfx::MethodInfo* m : postfx::methods())
    for (const postfx::Preset& p : m->presets)
      out.push_back({p.name, postfx::with_preset(postfx::DofSettings{}, *m, p)});
  return out;
}

}  // namespace golden
