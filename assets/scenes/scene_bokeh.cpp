// bokeh.glb: the bokeh test. A teapot on a stone pedestal 2.5 m from the camera, in focus;
// far behind it (20-60 m) some seventy small emissive spheres, fairy lights, street lamps
// and city lights in eight colours, 40 to 200 times brighter than white, in front of dark
// building silhouettes. The whole scene sits inside a large near-black box so that no bright
// sky shows; the lighting is dim (a weak key and rim light and faint moonlight), so the
// highlights are far above everything else in the frame.
#include <array>
#include <numbers>
#include <string>
#include <vector>

#include "prng.h"
#include "props.h"
#include "scenes.h"
#include "teapot.h"

namespace scenes {

namespace {

struct Glow {
  const char* name;
  glm::vec3 colour;  // linear, brightest component 1
  float strength;    // KHR_materials_emissive_strength
};
constexpr std::array<Glow, 8> kGlows = {{
    {"fairy_warm", {1.0f, 0.78f, 0.45f}, 40.0f},
    {"sodium", {1.0f, 0.55f, 0.15f}, 150.0f},
    {"white", {0.9f, 0.95f, 1.0f}, 100.0f},
    {"red", {1.0f, 0.08f, 0.05f}, 60.0f},
    {"green", {0.1f, 1.0f, 0.3f}, 60.0f},
    {"blue", {0.15f, 0.3f, 1.0f}, 80.0f},
    {"magenta", {1.0f, 0.15f, 0.8f}, 50.0f},
    {"amber", {1.0f, 0.7f, 0.1f}, 200.0f},
}};
enum GlowIndex { kFairy = 0, kSodium = 1, kFirstCityColour = 2 };

}  // namespace

void build_bokeh(GltfBuilder& scene) {
  constexpr float kPi = std::numbers::pi_v<float>;
  SplitMix64 rng(0xB0CE);

  auto plain = [&](const char* name, const glm::vec3& colour, float roughness) {
    MaterialDesc m;
    m.name = name;
    m.base_color = glm::vec4(colour, 1.0f);
    m.roughness = roughness;
    return scene.add_material(m);
  };
  const int night_mat = plain("night", glm::vec3(0.006f, 0.008f, 0.015f), 1.0f);
  const int building_mat = plain("building", glm::vec3(0.025f, 0.025f, 0.03f), 0.9f);
  const int iron_mat = plain("dark_iron", glm::vec3(0.03f, 0.03f, 0.03f), 0.5f);

  // The enclosure: everything inside a 300 m box seen from within, so the background is dark
  // whatever the renderer's sky.
  MeshData enclosure =
      make_box(glm::vec3(-150.0f, -1.0f, -150.0f), glm::vec3(150.0f, 120.0f, 150.0f));
  flip_inside_out(enclosure);
  scene.add_object("night_enclosure", enclosure, night_mat);

  // Ground: dark paving, 0.75 m slabs (the tile texture darkened by the colour factor).
  MaterialDesc ground_m;
  ground_m.name = "wet_paving";
  ground_m.base_color = glm::vec4(0.12f, 0.12f, 0.13f, 1.0f);
  ground_m.base_color_texture = scene.add_texture(floor_tile_texture(512, 4, 77), "paving");
  ground_m.roughness = 0.3f;
  scene.add_object("ground",
                   make_grid(glm::vec3(-60.0f, 0.0f, 10.0f), glm::vec3(120.0f, 0.0f, 0.0f),
                             glm::vec3(0.0f, 0.0f, -90.0f), 30, 23, glm::vec2(40.0f, 30.0f)),
                   scene.add_material(ground_m));

  // The subject: a cream teapot on a stone pedestal, 2.5 m from the camera.
  constexpr float kPedestalHeight = 0.95f, kTeapotHeight = 0.25f;
  const glm::vec3 subject(0.0f, 0.0f, -2.5f);
  MaterialDesc stone_m;
  stone_m.name = "pedestal_stone";
  stone_m.base_color_texture = scene.add_texture(
      mottled_texture(256, glm::vec3(0.70f, 0.68f, 0.64f), 0.18f, 31), "pedestal_stone");
  scene.add_object("pedestal", make_pedestal(kPedestalHeight, 0.16f, 48),
                   scene.add_material(stone_m), place(subject));
  MaterialDesc glaze;
  glaze.name = "porcelain";
  glaze.base_color = glm::vec4(0.80f, 0.76f, 0.68f, 1.0f);
  glaze.roughness = 0.25f;
  glaze.double_sided = true;  // the teapot shell is open at the spout and under the lid
  scene.add_object("teapot", make_teapot(16, kTeapotHeight), scene.add_material(glaze),
                   place(subject + glm::vec3(0.0f, kPedestalHeight, 0.0f), -0.25f * kPi));

  // The lights, one mesh per colour.
  std::array<MeshData, kGlows.size()> glows;
  auto bulb = [&](int glow, const glm::vec3& at, float radius) {
    MeshData s = make_sphere(radius, 8, 12);
    s.transform(place(at));
    glows[static_cast<std::size_t>(glow)].append(s);
  };
  MeshData ironwork;
  // A string of fairy lights 20 m away, sagging between two poles.
  {
    constexpr int kBulbs = 21;
    constexpr float kHalfSpan = 7.0f, kTop = 3.0f, kSag = 1.0f, kZ = -20.0f;
    auto string_at = [&](float x) {
      const float u = x / kHalfSpan;
      return glm::vec3(x, kTop - kSag * (1.0f - u * u), kZ);
    };
    for (int i = 0; i < kBulbs; ++i) {
      const float x = -kHalfSpan + 2.0f * kHalfSpan * static_cast<float>(i) / (kBulbs - 1);
      bulb(kFairy, string_at(x) - glm::vec3(0.0f, 0.06f, 0.0f), 0.05f);
      if (i + 1 < kBulbs) {
        const float x1 = x + 2.0f * kHalfSpan / (kBulbs - 1);
        ironwork.append(make_rod(string_at(x), string_at(x1), 0.006f, 6));
      }
    }
    for (float x : {-kHalfSpan, kHalfSpan}) {
      ironwork.append(make_rod(glm::vec3(x, 0.0f, kZ), glm::vec3(x, kTop + 0.1f, kZ), 0.05f, 12));
    }
  }
  // Sodium street lamps along both sides of a street, 25-57 m away.
  for (float z = -25.0f; z >= -57.0f; z -= 8.0f) {
    for (float x : {-9.0f, 7.0f}) {
      const glm::vec3 head(x, 5.5f, z);
      bulb(kSodium, head, 0.14f);
      ironwork.append(
          make_rod(glm::vec3(x, 0.0f, z), head - glm::vec3(0.0f, 0.12f, 0.0f), 0.07f, 12));
    }
  }
  // City lights: windows, signs and signals scattered 38-60 m away.
  for (int i = 0; i < 36; ++i) {
    const int glow =
        kFirstCityColour + rng.below(static_cast<int>(kGlows.size()) - kFirstCityColour);
    const glm::vec3 at(rng.uniform(-22.0f, 22.0f), rng.uniform(0.3f, 8.0f),
                       rng.uniform(-60.0f, -38.0f));
    bulb(glow, at, rng.uniform(0.06f, 0.12f));
  }
  for (std::size_t g = 0; g < kGlows.size(); ++g) {
    MaterialDesc m;
    m.name = std::string("glow_") + kGlows[g].name;
    m.base_color = glm::vec4(kGlows[g].colour, 1.0f);
    m.emissive = kGlows[g].colour * kGlows[g].strength;
    scene.add_object(m.name, glows[g], scene.add_material(m));
  }
  scene.add_object("poles_and_wire", ironwork, iron_mat);

  // Dark building silhouettes behind the lights.
  MeshData buildings;
  for (float x = -40.0f; x < 40.0f;) {
    const float width = rng.uniform(6.0f, 12.0f);
    const float height = rng.uniform(8.0f, 28.0f);
    const float z = rng.uniform(-75.0f, -62.0f);
    buildings.append(make_box(glm::vec3(x, 0.0f, z - 10.0f), glm::vec3(x + width, height, z)));
    x += width + rng.uniform(0.5f, 3.0f);
  }
  scene.add_object("buildings", buildings, building_mat);

  // At the teapot's height, so the horizon and the lights run behind it; a short telephoto
  // (yfov 0.45 rad: about 57 mm on 35 mm film).
  scene.add_camera("camera", glm::vec3(0.0f, 1.12f, 0.0f),
                   subject + glm::vec3(0.0f, kPedestalHeight + 0.45f * kTeapotHeight, 0.0f), 0.45f);
  // Dim: a warm key from the upper left, a cool rim from behind, faint moonlight.
  scene.add_point_light("key", glm::vec3(1.0f, 0.85f, 0.7f), 2.0f, glm::vec3(-0.9f, 1.9f, -1.4f));
  scene.add_point_light("rim", glm::vec3(0.6f, 0.75f, 1.0f), 1.2f, glm::vec3(0.8f, 1.6f, -3.4f));
  scene.add_directional_light("moon", glm::vec3(0.6f, 0.7f, 1.0f), 0.08f,
                              glm::vec3(-0.2f, -0.6f, 0.77f));
}

}  // namespace scenes
