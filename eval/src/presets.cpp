#include "eval/presets.h"

#include <algorithm>

namespace eval {

std::vector<EvalPreset> eval_presets() {
  std::vector<EvalPreset> out;
  const auto& all = postfx::methods();
  for (std::size_t i = 0; i < all.size(); ++i)
    for (const postfx::Preset& p : all[i]->presets)
      out.push_back({p.name, all[i], i, &p, postfx::with_preset({}, *all[i], p)});
  return out;
}

std::vector<std::string> crop_presets(const std::vector<EvalPreset>& presets) {
  std::vector<std::string> out;
  for (const EvalPreset& e : presets) {
    const postfx::Preset* medium = postfx::find_tier(*e.method, "medium");
    if (!medium && !e.method->presets.empty()) medium = &e.method->presets.front();
    const bool toggles =
        std::any_of(e.preset->values.begin(), e.preset->values.end(), [&](const auto& value) {
          const postfx::ParamSpec* spec = postfx::find_param(*e.method, value.first);
          return spec && spec->kind == postfx::ParamKind::Switch &&
                 value.second != spec->default_value;
        });
    if (e.preset == medium || toggles) out.push_back(e.name);
  }
  return out;
}

}  // namespace eval
