// dof eval's gallery: per scene the truth, the sharp frame, every preset's output and its
// error heat map, and crops of the halo band, the near edge and a bokeh highlight with the
// crop presets side by side.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "eval/metrics.h"
#include "eval/run.h"

namespace eval {

// |error| of the tone-mapped images, the largest over R, G, B, mapped 0 .. 0.25 onto black,
// blue, red, yellow, white (as display colours; decoded so an sRGB writer gives them back).
postfx::RgbImage error_heat_map(const postfx::ConstRgbView& test,
                                const postfx::ConstRgbView& truth);

class SceneGallery {
 public:
  // Writes truth.png and sharp.png into OUT_DIR/gallery/SCENE/.
  SceneGallery(const Services& services, const std::filesystem::path& out_dir,
               const std::string& scene, std::vector<std::string> crop_presets,
               const postfx::ConstRgbView& truth, const postfx::ConstRgbView& sharp);
  // Writes PRESET.png and PRESET_error.png, and keeps the image when the crops show it.
  void add(const std::string& preset, postfx::RgbImage&& out);
  // Writes the crops (each where its region is densest; the bokeh crop on the middle
  // highlight) and returns them as (what, file relative to OUT_DIR).
  std::vector<std::pair<std::string, std::string>> write_crops(
      const Mask& halo, const Mask& near, const std::vector<Highlight>& lights) const;

 private:
  const Services& services_;
  std::filesystem::path dir_;
  std::string scene_;
  std::vector<std::string> crop_presets_;
  postfx::ConstRgbView truth_;
  std::map<std::string, postfx::RgbImage> kept_;
};

}  // namespace eval
