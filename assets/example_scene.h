// The project's example frame: a small scene ray-cast analytically, so the colour and depth
// are exact and the same on every machine. Nothing generated is committed; `dof example`
// writes it (scripts/run.sh puts it in out/).
//
// Camera at 0.5 m above a checkered ground plane, looking 1 degree down, with the horizontal
// field of view of a 50 mm lens on a 36 mm sensor (dof apply's defaults). In view:
//   near   ~1.5 m: a red sphere, lower left
//   focus  ~5 m:   a checkered box resting on the ground and a striped sphere
//   far    ~20 m:  a green sphere and a blue box
//   lights ~40 m:  nine tiny emissive spheres, 40x brighter than white, for bokeh discs
//   sky:           a dusk gradient, depth +inf
// Lambert shading, one directional sun with hard shadows, sky ambient, distance haze.
#pragma once

#include "postfx/image.h"

namespace assets {

inline constexpr float kExampleFocalLengthMm = 50.0f;
inline constexpr float kExampleSensorWidthMm = 36.0f;

struct ExampleFrameOptions {
  int width = 1920;
  int height = 1080;
  int samples = 3;  // per axis per pixel for colour (samples^2 rays); depth: the pixel centre
  int threads = 0;  // 0: one per hardware thread
};

struct ExampleFrame {
  postfx::RgbImage color;  // linear HDR
  postfx::Plane depth;     // metres along the view axis, +inf for sky
};

// Throws std::invalid_argument for sizes outside 1..16384 or samples outside 1..16.
ExampleFrame render_example_frame(const ExampleFrameOptions& options);

}  // namespace assets
