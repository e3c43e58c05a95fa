// The iron sights as part of the frame: drawn into its colour and depth before the depth of
// field, so they blur as anything that near would through the lens (the focus on a far
// target leaves them soft; focused near, they sharpen). A rear sight (two blocks either side
// of a notch) and a front post whose tip is the point of aim, on a wider base, with a glowing
// dot on its tip; sized in pixels of a 720-line frame about its centre, scaled to the frame.
#pragma once

#include <vector>

#include <glm/glm.hpp>

#include "engine/renderer.h"

namespace game {

struct SightsLook {
  // Distances from the eye along the view axis: a rifle held to the cheek, as eval's
  // atrium-ads shot models it.
  float rear_m = 0.3f;
  float front_m = 0.6f;
  glm::vec3 metal{0.007f, 0.007f, 0.008f};  // linear, dark blued steel
  glm::vec3 dot{1.0f, 0.26f, 0.02f};        // linear, an orange fibre-optic dot
  float rise = 0.45f;  // lowered, the sights sit this fraction of the height further down
};

// What the sights put on a frame's pixels [x0, x0 + width) x [y0, y0 + height): colour
// premultiplied by coverage in rgb, the coverage in a, and the depth of the nearest sight
// covering at least half the pixel (+inf where none does). Already depth-tested: where the
// scene is nearer than a sight (a wall the barrel would be in), the scene hides it.
struct SightsLayer {
  int x0 = 0, y0 = 0, width = 0, height = 0;
  std::vector<float> rgba;   // width * height * 4, row by row
  std::vector<float> depth;  // width * height
  bool empty() const { return width <= 0 || height <= 0; }
};

// Draws the sights raised by blend (0: lowered out of view, the layer empty; 1: up, the
// front post's tip at the centre) for this frame, against its depth. Keeps the layer's
// buffers between frames.
void draw_sights(float blend, const SightsLook& look, const engine::Frame& frame,
                 SightsLayer& layer);

// The layer over the frame: colour = layer.rgb + (1 - layer.a) colour; depth = the layer's
// where it has one.
void composite_sights(const SightsLayer& layer, engine::Frame& frame);

}  // namespace game
