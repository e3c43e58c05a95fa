// A game's frame loop through the installed package (bokeh::engine, bokeh::postfx): the
// renderer draws a glTF scene into its frame each frame, and postfx blurs the frame's planes
// where they are (no copy) with the lens of that frame: here the focus pulls from 1 m to 8 m.
// docs/integration.md quotes it.
//   frame_loop SCENE.glb OUT.exr [FRAMES]                 (320x180, 35 mm, f/2)
#include <cmath>
#include <cstdio>
#include <exception>
#include <string>

#include "engine/renderer.h"
#include "exr.h"
#include "postfx/dof.h"

int main(int argc, char** argv) try {
  if (argc < 3 || argc > 4) {
    std::fputs("usage: frame_loop SCENE.glb OUT.exr [FRAMES]\n", stderr);
    return 2;
  }
  const int frames = argc > 3 ? std::stoi(argv[3]) : 8;
  if (frames < 1) throw std::invalid_argument("FRAMES must be at least 1");
  const engine::Scene scene = engine::load_gltf(argv[1]);
  engine::Renderer renderer(scene, 0);  // 0: a thread per core
  engine::RenderSettings render;
  render.width = 320;
  render.height = 180;

  // The lens frames the image: the camera's vertical field of view is the lens's.
  postfx::DofSettings settings;
  settings.coc.lens = {.focal_length_mm = 35, .f_number = 2, .focus_m = 1, .sensor_width_mm = 36};
  settings.coc.max_coc_px = 24;  // one clamp for every frame
  const float aspect = float(render.width) / float(render.height);
  engine::Camera camera = scene.camera.value_or(engine::Camera{});
  camera.yfov = 2 * std::atan(settings.coc.lens.sensor_width_mm / aspect / 2 /
                              settings.coc.lens.focal_length_mm);

  // Made once, kept for the game's life: the chain (its threads, kernels and buffers, sized
  // on the first frame) and the frames it reads and writes.
  postfx::DepthOfField dof(settings);
  engine::Frame frame;
  postfx::RgbImage out(render.width, render.height);
  for (int i = 0; i < frames; ++i) {
    renderer.render(camera, render, frame);
    postfx::CocSettings coc = dof.settings().coc;
    coc.lens.focus_m = std::pow(8.0f, frames > 1 ? float(i) / float(frames - 1) : 1.0f);
    dof.set_coc(coc);  // this frame's focus (and aperture, focal length): no reallocation
    dof.apply(frame.color(), frame.depth_view(), out.view());
  }
  write_rgb_exr(argv[2], out.view());
  std::printf("%s: %d frames of %dx%d, last focused at %.2f m\n", argv[2], frames, out.width(),
              out.height(), dof.settings().coc.lens.focus_m);
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "frame_loop: %s\n", e.what());
  return 1;
}
