// The presets the golden test runs, by the names the method registry gives them.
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
  using postfx::Method;
  std::vector<Preset> out;
  auto add = [&](std::string name, Method m, auto edit) {
    postfx::DofSettings s;
    s.method = m;
    edit(s);
    out.push_back({std::move(name), s});
  };
  for (int n : {12, 16, 24, 32, 48, 64})
    add("poisson" + std::to_string(n), Method::Poisson,
        [&](postfx::DofSettings& s) { s.poisson_points = n; });
  add("poisson32-no-halo-fix", Method::Poisson,
      [](postfx::DofSettings& s) { s.poisson_depth_aware = false; });
  for (int n : {7, 13, 25})
    add("gaussian" + std::to_string(n), Method::Gaussian,
        [&](postfx::DofSettings& s) { s.gaussian_taps = n; });
  for (int c = 1; c <= 6; ++c)
    add("circular" + std::to_string(c), Method::Circular,
        [&](postfx::DofSettings& s) { s.circular_components = c; });
  for (int r : {5, 12})
    add("circular2-r" + std::to_string(r), Method::Circular,
        [&](postfx::DofSettings& s) { s.circular_radius = r; });
  return out;
}

}  // namespace golden
