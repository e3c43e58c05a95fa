// teapots.glb: the thesis's scene. Three Utah teapots in a row on a checkered floor, one
// near the camera (1.5 m), one at the focus distance (4 m) and one far (12 m), staggered so
// that none hides another; the camera sits at tabletop-photographer height looking down the
// row at the middle teapot.
#include <cmath>
#include <numbers>
#include <string>

#include "scenes.h"
#include "teapot.h"

namespace scenes {

void build_teapots(GltfBuilder& scene) {
  constexpr float kPi = std::numbers::pi_v<float>;
  const glm::vec3 eye(0.0f, 0.6f, 0.0f);

  // Floor: 40 m x 40 m, a 1 m checker (the texture holds 2 x 2 squares, so it repeats every
  // 2 m). Split into 2 m cells so no triangle is huge (kinder to clipping and interpolation).
  MaterialDesc floor;
  floor.name = "checker_floor";
  floor.base_color_texture = scene.add_texture(
      checker_texture(512, 2, glm::vec3(0.86f, 0.85f, 0.82f), glm::vec3(0.16f, 0.17f, 0.19f)));
  floor.roughness = 0.9f;
  scene.add_object("floor",
                   make_grid(glm::vec3(-20.0f, 0.0f, 8.0f), glm::vec3(40.0f, 0.0f, 0.0f),
                             glm::vec3(0.0f, 0.0f, -40.0f), 20, 20, glm::vec2(20.0f)),
                   scene.add_material(floor));

  // One tessellation shared by the three teapots; each node gets its own coloured mesh.
  constexpr float kTeapotHeight = 0.3f;
  const Geometry teapot = scene.add_geometry(make_teapot(12, kTeapotHeight), /*with_uvs=*/false);
  struct Placement {
    const char* name;
    glm::vec3 colour;  // linear
    float distance;    // from the eye, metres, along the floor
    float across;      // to the right of the view line
    float yaw;         // spout direction
  };
  const Placement kTeapots[] = {
      {"teapot_near", {0.70f, 0.06f, 0.04f}, 1.5f, -0.36f, -0.30f * kPi},
      {"teapot_focus", {0.05f, 0.20f, 0.60f}, 4.0f, 0.35f, -0.20f * kPi},
      {"teapot_far", {0.80f, 0.52f, 0.06f}, 12.0f, 1.30f, -0.35f * kPi},
  };
  for (const Placement& p : kTeapots) {
    MaterialDesc glaze;
    glaze.name = std::string(p.name) + "_glaze";
    glaze.base_color = glm::vec4(p.colour, 1.0f);
    glaze.roughness = 0.3f;
    // Newell's teapot is a shell with openings (spout tip, under the lid): its inside must
    // render, not vanish to back-face culling.
    glaze.double_sided = true;
    const int material = scene.add_material(glaze);
    // The distance is measured from the eye to the teapot's foot, on the floor plane.
    const glm::vec3 at(p.across, 0.0f, -std::sqrt(p.distance * p.distance - p.across * p.across));
    scene.add_node(p.name, scene.add_mesh(p.name, {{teapot, material}}), place(at, p.yaw));
  }

  // Aim at the foot of the focused teapot (which keeps the near one in frame); yfov 0.55 rad is
  // about a 42 mm lens on 35 mm film.
  scene.add_camera("camera", eye, glm::vec3(0.35f, 0.0f, -3.985f), 0.55f);

  scene.add_directional_light("sun", glm::vec3(1.0f, 0.95f, 0.88f), 3.0f,
                              glm::vec3(0.45f, -0.75f, -0.5f));
  scene.add_point_light("fill", glm::vec3(0.75f, 0.85f, 1.0f), 3.0f, glm::vec3(1.4f, 1.3f, -2.8f));
}

}  // namespace scenes
