// fence.glb: thin near occluders over a sharp subject. A chain-link fence 1 m in front of the
// camera (an alpha-cut-out wire mesh, MASK and double-sided, on round steel posts with a top
// rail and a bottom wire, all a few centimetres thick), and behind it, 5 m away and in focus,
// a teapot on a stone pedestal beside a wooden crate and a ball on a tiled floor; a brick
// wall at 12 m and the sky close the view.
#include <numbers>

#include "props.h"
#include "scenes.h"
#include "teapot.h"

namespace scenes {

void build_fence(GltfBuilder& scene) {
  constexpr float kPi = std::numbers::pi_v<float>;

  MaterialDesc floor_m;
  floor_m.name = "floor_tiles";
  floor_m.base_color_texture = scene.add_texture(floor_tile_texture(512, 4, 55), "floor_tiles");
  floor_m.roughness = 0.7f;
  scene.add_object("floor",
                   make_grid(glm::vec3(-15.0f, 0.0f, 5.0f), glm::vec3(30.0f, 0.0f, 0.0f),
                             glm::vec3(0.0f, 0.0f, -30.0f), 15, 15, glm::vec2(10.0f)),
                   scene.add_material(floor_m));

  // Brick wall across the back, its texture one metre square (4 bricks by 8 courses).
  MaterialDesc brick_m;
  brick_m.name = "brick";
  brick_m.base_color_texture = scene.add_texture(brick_texture(512, 66), "brick");
  brick_m.roughness = 0.9f;
  scene.add_object("brick_wall",
                   make_box(glm::vec3(-15.0f, 0.0f, -12.6f), glm::vec3(15.0f, 5.0f, -12.0f), 1.0f),
                   scene.add_material(brick_m));

  // The subject group, 5 m away.
  const glm::vec3 subject(0.25f, 0.0f, -5.0f);
  constexpr float kPedestalHeight = 0.8f, kTeapotHeight = 0.3f;
  MaterialDesc stone_m;
  stone_m.name = "pedestal_stone";
  stone_m.base_color_texture = scene.add_texture(
      mottled_texture(256, glm::vec3(0.75f, 0.73f, 0.68f), 0.18f, 12), "pedestal_stone");
  scene.add_object("pedestal", make_pedestal(kPedestalHeight, 0.17f, 48),
                   scene.add_material(stone_m), place(subject));
  MaterialDesc glaze;
  glaze.name = "teapot_glaze";
  glaze.base_color = glm::vec4(0.08f, 0.35f, 0.30f, 1.0f);
  glaze.roughness = 0.3f;
  glaze.double_sided = true;  // the teapot shell is open at the spout and under the lid
  scene.add_object("teapot", make_teapot(16, kTeapotHeight), scene.add_material(glaze),
                   place(subject + glm::vec3(0.0f, kPedestalHeight, 0.0f), -0.3f * kPi));

  MaterialDesc wood_m;
  wood_m.name = "crate_wood";
  wood_m.base_color_texture = scene.add_texture(
      wood_texture(256, glm::vec3(0.72f, 0.55f, 0.34f), glm::vec3(0.45f, 0.30f, 0.16f), 8), "wood");
  MeshData crate = make_box(glm::vec3(-0.3f, 0.0f, -0.3f), glm::vec3(0.3f, 0.6f, 0.3f), 1.6f);
  scene.add_object("crate", crate, scene.add_material(wood_m),
                   place(glm::vec3(-0.95f, 0.0f, -5.5f), 0.35f));
  MaterialDesc ball_m;
  ball_m.name = "ball_red";
  ball_m.base_color = glm::vec4(0.75f, 0.08f, 0.06f, 1.0f);
  ball_m.roughness = 0.4f;
  scene.add_object("ball", make_sphere(0.18f, 24, 48), scene.add_material(ball_m),
                   place(glm::vec3(1.2f, 0.18f, -4.6f)));

  // The fence, 1 m from the camera: 8 m of chain-link mesh 2.1 m high, with 6 cm diamonds
  // (four per texture repeat of 24 cm) of 3.6 mm wire.
  constexpr float kFenceZ = -1.0f, kFenceHeight = 2.1f, kHalfLength = 4.0f;
  constexpr float kRepeat = 0.24f;
  MaterialDesc wire_m;
  wire_m.name = "chain_link";
  wire_m.base_color_texture = scene.add_texture(chain_link_texture(256, 4, 0.06f), "chain_link");
  wire_m.metallic = 1.0f;
  wire_m.roughness = 0.5f;
  wire_m.alpha_mask = true;
  wire_m.alpha_cutoff = 0.5f;
  wire_m.double_sided = true;
  scene.add_object(
      "chain_link",
      make_grid(glm::vec3(-kHalfLength, 0.0f, kFenceZ), glm::vec3(2.0f * kHalfLength, 0.0f, 0.0f),
                glm::vec3(0.0f, kFenceHeight, 0.0f), 8, 2,
                glm::vec2(2.0f * kHalfLength, kFenceHeight) / kRepeat),
      scene.add_material(wire_m));

  // Steel posts (6 cm; the one at x = -0.42 is in view), a top rail (4 cm), a mid rail (3 cm)
  // that crosses in front of the teapot, and a bottom tension wire (1 cm), behind the mesh.
  MaterialDesc steel_m;
  steel_m.name = "galvanised_steel";
  steel_m.base_color = glm::vec4(0.55f, 0.56f, 0.58f, 1.0f);
  steel_m.metallic = 1.0f;
  steel_m.roughness = 0.45f;
  MeshData steel;
  for (float x : {-4.0f, -2.2f, -0.42f, 1.6f, 4.0f}) {
    steel.append(make_rod(glm::vec3(x, 0.0f, kFenceZ - 0.035f),
                          glm::vec3(x, kFenceHeight + 0.05f, kFenceZ - 0.035f), 0.03f, 24));
    MeshData cap = make_sphere(0.04f, 8, 24);
    cap.transform(place(glm::vec3(x, kFenceHeight + 0.05f, kFenceZ - 0.035f)));
    steel.append(cap);
  }
  steel.append(make_rod(glm::vec3(-kHalfLength, kFenceHeight - 0.02f, kFenceZ - 0.025f),
                        glm::vec3(kHalfLength, kFenceHeight - 0.02f, kFenceZ - 0.025f), 0.02f, 16));
  steel.append(make_rod(glm::vec3(-kHalfLength, 1.28f, kFenceZ - 0.02f),
                        glm::vec3(kHalfLength, 1.28f, kFenceZ - 0.02f), 0.015f, 16));
  steel.append(make_rod(glm::vec3(-kHalfLength, 0.06f, kFenceZ - 0.01f),
                        glm::vec3(kHalfLength, 0.06f, kFenceZ - 0.01f), 0.005f, 8));
  scene.add_object("fence_steel", steel, scene.add_material(steel_m));

  scene.add_camera("camera", glm::vec3(0.0f, 1.35f, 0.0f),
                   subject + glm::vec3(0.0f, kPedestalHeight + 0.5f * kTeapotHeight, 0.0f), 0.6f);
  scene.add_directional_light("sun", glm::vec3(1.0f, 0.95f, 0.88f), 3.0f,
                              glm::vec3(-0.4f, -0.75f, -0.5f));
  scene.add_point_light("fill", glm::vec3(0.8f, 0.85f, 1.0f), 4.0f, glm::vec3(1.5f, 2.0f, -3.5f));
}

}  // namespace scenes
