#include "scenes.h"

#include <array>

namespace scenes {

std::span<const SceneEntry> all_scenes() {
  static constexpr std::array<SceneEntry, 4> kScenes = {{
      {"teapots",
       "three Utah teapots near (1.5 m), in focus (4 m) and far (12 m) on a checkered floor",
       build_teapots},
      {"atrium",
       "a two-storey arcaded courtyard, columns, arches, banners, potted plants (~196k tris)",
       build_atrium},
      {"bokeh", "a teapot on a pedestal at 2.5 m before dozens of HDR lights 20-60 m away",
       build_bokeh},
      {"fence", "a chain-link fence at 1 m over a teapot in focus at 5 m and a brick wall",
       build_fence},
  }};
  return kScenes;
}

}  // namespace scenes
