// atrium.glb: an arcaded courtyard in the spirit of Crytek's Sponza, built procedurally.
//
// Plan (metres, +X along the length, +Y up): the courtyard, open to the sky, is
// x in [-15.5, 15.5], z in [-6, 6]; colonnades stand on z = +-6 with columns every 3 m
// (x = -15 ... 15); behind them run two-storey galleries to the outer walls at z = +-9. The
// ground storey has 4 m columns carrying round arches up to the gallery floor at 6 m; the
// upper storey has 3.2 m columns behind a balustrade, arches up to 11 m and a roof slab. In
// the courtyard: a fountain at the centre, potted plants with cut-out leaves, and cloth
// banners hanging from the upper cornice and on the far end wall. The camera stands near the
// west end wall looking east down the length.
#include <array>
#include <numbers>
#include <string>

#include "props.h"
#include "scenes.h"

namespace scenes {

namespace {

constexpr float kPi = std::numbers::pi_v<float>;

constexpr float kEndWallX = 15.5f;  // inner faces of the end walls
constexpr float kColonnadeZ = 6.0f;
constexpr float kOuterZ = 9.0f;  // inner faces of the outer walls
constexpr float kBay = 3.0f;
constexpr int kColumns = 11;  // x = -15, -12, ..., 15
constexpr float kFirstColumnX = -15.0f;

struct Storey {
  float base_y;  // floor level the columns stand on
  float column_height;
  float column_radius;
  float top_y;      // top of the arcade wall (the floor or roof above)
  float thickness;  // of the arcade wall
  float arch_radius;
};
constexpr Storey kGround{0.0f, 4.0f, 0.28f, 6.0f, 0.6f, 1.1f};
constexpr Storey kUpper{6.3f, 3.2f, 0.22f, 11.0f, 0.5f, 1.18f};

float column_x(int i) {
  return kFirstColumnX + kBay * static_cast<float>(i);
}

// The transform that puts a piece modelled facing +Z onto colonnade `side` (+1: z = +6,
// -1: z = -6), facing the courtyard.
glm::mat4 on_side(float side, float x) {
  return place(glm::vec3(x, 0.0f, side * kColonnadeZ), side > 0.0f ? kPi : 0.0f);
}

}  // namespace

void build_atrium(GltfBuilder& scene) {
  // Materials. Textures repeat per metre as given by each mesh's UVs (masonry: 2 m).
  MaterialDesc floor_m;
  floor_m.name = "floor_tiles";
  floor_m.base_color_texture = scene.add_texture(floor_tile_texture(512, 4, 101));
  floor_m.roughness = 0.6f;
  const int floor_mat = scene.add_material(floor_m);

  MaterialDesc masonry_m;
  masonry_m.name = "masonry";
  masonry_m.base_color_texture =
      scene.add_texture(masonry_texture(512, glm::vec3(0.78f, 0.70f, 0.58f), 202));
  const int masonry_mat = scene.add_material(masonry_m);

  MaterialDesc stone_m;
  stone_m.name = "column_stone";
  stone_m.base_color_texture = scene.add_texture(
      mottled_texture(256, glm::vec3(0.82f, 0.77f, 0.68f), 0.12f, 303), "column_stone");
  stone_m.roughness = 0.7f;
  const int stone_mat = scene.add_material(stone_m);

  const int terracotta_mat = [&] {
    MaterialDesc m;
    m.name = "terracotta";
    m.base_color_texture = scene.add_texture(
        mottled_texture(256, glm::vec3(0.72f, 0.38f, 0.24f), 0.15f, 404), "terracotta");
    return scene.add_material(m);
  }();
  const int soil_mat = [&] {
    MaterialDesc m;
    m.name = "soil";
    m.base_color = glm::vec4(0.06f, 0.04f, 0.025f, 1.0f);
    m.roughness = 1.0f;
    return scene.add_material(m);
  }();
  const int leaf_mat = [&] {
    MaterialDesc m;
    m.name = "leaf";
    m.base_color_texture = scene.add_texture(leaf_texture(256));
    m.alpha_mask = true;
    m.alpha_cutoff = 0.5f;
    m.double_sided = true;
    m.roughness = 0.6f;
    return scene.add_material(m);
  }();
  const int bronze_mat = [&] {
    MaterialDesc m;
    m.name = "bronze";
    m.base_color = glm::vec4(0.45f, 0.30f, 0.12f, 1.0f);
    m.metallic = 1.0f;
    m.roughness = 0.4f;
    return scene.add_material(m);
  }();
  const int water_mat = [&] {
    MaterialDesc m;
    m.name = "water";
    m.base_color = glm::vec4(0.03f, 0.08f, 0.10f, 1.0f);
    m.roughness = 0.05f;
    return scene.add_material(m);
  }();
  const int lantern_mat = [&] {
    MaterialDesc m;
    m.name = "lantern_glow";
    m.base_color = glm::vec4(1.0f, 0.8f, 0.5f, 1.0f);
    m.emissive = glm::vec3(1.0f, 0.62f, 0.3f) * 12.0f;  // HDR: well above white
    return scene.add_material(m);
  }();
  struct BannerColours {
    glm::vec3 field, stripe, trim;  // sRGB, as painted into the texture
  };
  constexpr std::array<BannerColours, 3> kBannerColours = {{
      {{0.62f, 0.08f, 0.07f}, {0.85f, 0.66f, 0.18f}, {0.92f, 0.80f, 0.35f}},
      {{0.08f, 0.16f, 0.48f}, {0.80f, 0.78f, 0.70f}, {0.88f, 0.72f, 0.25f}},
      {{0.10f, 0.36f, 0.18f}, {0.86f, 0.82f, 0.66f}, {0.70f, 0.12f, 0.10f}},
  }};
  std::array<int, 3> banner_mats{};
  for (std::size_t i = 0; i < kBannerColours.size(); ++i) {
    MaterialDesc m;
    m.name = "banner_" + std::to_string(i);
    m.base_color_texture =
        scene.add_texture(banner_texture(256, kBannerColours[i].field, kBannerColours[i].stripe,
                                         kBannerColours[i].trim),
                          m.name);
    m.double_sided = true;
    m.roughness = 0.9f;
    banner_mats[i] = scene.add_material(m);
  }

  // Floor: 0.75 m tiles (4 x 4 per texture), one grid cell per metre.
  const float floor_w = 2.0f * kEndWallX, floor_d = 2.0f * kOuterZ;
  scene.add_object(
      "floor",
      make_grid(glm::vec3(-kEndWallX, 0.0f, kOuterZ), glm::vec3(floor_w, 0.0f, 0.0f),
                glm::vec3(0.0f, 0.0f, -floor_d), 31, 18, glm::vec2(floor_w, floor_d) / 3.0f),
      floor_mat);

  // Columns: one mesh per storey, instanced on every column position of both colonnades.
  constexpr int kColumnSegments = 32;
  for (const Storey* storey : {&kGround, &kUpper}) {
    const bool ground = storey == &kGround;
    const std::string name = ground ? "column_ground" : "column_upper";
    const Geometry g = scene.add_geometry(
        make_column(storey->column_height, storey->column_radius, kColumnSegments, 0.5f));
    const int mesh = scene.add_mesh(name, {{g, stone_mat}});
    for (float side : {-1.0f, 1.0f}) {
      for (int i = 0; i < kColumns; ++i) {
        scene.add_node(name, mesh,
                       place(glm::vec3(column_x(i), storey->base_y, side * kColonnadeZ)));
      }
    }
  }

  // Masonry: arcade walls with their arches, fillers at the ends, slabs, cornices, walls.
  MeshData masonry;
  for (const Storey* storey : {&kGround, &kUpper}) {
    const float spring = storey->base_y + storey->column_height;
    const MeshData bay = make_arch_bay(kBay, spring, storey->top_y, storey->arch_radius,
                                       storey->thickness, 32, 0.5f);
    const float hz = 0.5f * storey->thickness;
    for (float side : {-1.0f, 1.0f}) {
      for (int i = 0; i + 1 < kColumns; ++i) {
        masonry.append(bay, on_side(side, column_x(i) + 0.5f * kBay));
      }
      // Between the corner columns and the end walls.
      for (float end : {-1.0f, 1.0f}) {
        masonry.append(make_box(glm::vec3(end * -kFirstColumnX, spring, side * kColonnadeZ - hz),
                                glm::vec3(end * kEndWallX, storey->top_y, side * kColonnadeZ + hz),
                                0.5f));
      }
    }
  }
  for (float side : {-1.0f, 1.0f}) {
    // A slab the length of the courtyard from height y0 to y1, from z0 to z1 out from the axis.
    auto slab = [&](float y0, float y1, float z0, float z1) {
      masonry.append(make_box(glm::vec3(-kEndWallX, y0, side * z0),
                              glm::vec3(kEndWallX, y1, side * z1), 0.5f));
    };
    const float ground_front = kColonnadeZ - 0.5f * kGround.thickness;
    const float upper_front = kColonnadeZ - 0.5f * kUpper.thickness;
    slab(kGround.top_y, kUpper.base_y, ground_front, kOuterZ);  // gallery floor
    slab(kUpper.top_y, 11.4f, upper_front, kOuterZ);            // roof
    slab(kGround.top_y, 6.36f, 5.58f, ground_front);            // cornices
    slab(kUpper.top_y, 11.5f, 5.55f, upper_front);
    // The outer wall, 0.4 m thick, overlapping the end walls at the corners.
    masonry.append(make_box(glm::vec3(-kEndWallX - 0.4f, 0.0f, side * kOuterZ),
                            glm::vec3(kEndWallX + 0.4f, 11.4f, side * (kOuterZ + 0.4f)), 0.5f));
  }
  for (float end : {-1.0f, 1.0f}) {
    masonry.append(make_box(glm::vec3(end * kEndWallX, 0.0f, -kOuterZ - 0.4f),
                            glm::vec3(end * (kEndWallX + 0.4f), 12.4f, kOuterZ + 0.4f), 0.5f));
  }
  scene.add_object("arcades_and_walls", masonry, masonry_mat);

  // Balustrade along the upper gallery: plinth rail, eight balusters and a handrail per bay,
  // one mesh instanced on all twenty bays.
  {
    const float half_gap = column_abacus_half_width(kUpper.column_radius);
    const float run = kBay - 2.0f * half_gap;
    constexpr int kBalusters = 8;
    MeshData bay;
    const MeshData baluster = make_baluster(0.7f, 12);
    for (int k = 0; k < kBalusters; ++k) {
      const float x = -0.5f * run + (static_cast<float>(k) + 0.5f) * run / kBalusters;
      bay.append(baluster, place(glm::vec3(x, kUpper.base_y + 0.15f, 0.0f)));
    }
    bay.append(make_box(glm::vec3(-0.5f * run, kUpper.base_y, -0.14f),
                        glm::vec3(0.5f * run, kUpper.base_y + 0.15f, 0.14f), 0.5f));
    bay.append(make_box(glm::vec3(-0.5f * run, kUpper.base_y + 0.85f, -0.16f),
                        glm::vec3(0.5f * run, kUpper.base_y + 0.97f, 0.16f), 0.5f));
    const int mesh = scene.add_mesh("balustrade", {{scene.add_geometry(bay), stone_mat}});
    for (float side : {-1.0f, 1.0f}) {
      for (int i = 0; i + 1 < kColumns; ++i) {
        scene.add_node("balustrade", mesh, on_side(side, column_x(i) + 0.5f * kBay));
      }
    }
  }

  // Banners: four per side hanging from the upper cornice, two large ones on the far wall.
  MeshData rods;
  int banner_index = 0;
  auto hang = [&](const glm::vec3& top_centre, const glm::vec3& front, float width, float length,
                  int cells_u, int cells_v) {
    // Seen from the front, the viewer's right is cross(-front, up).
    const glm::vec3 right = glm::cross(-front, glm::vec3(0.0f, 1.0f, 0.0f));
    const MeshData cloth =
        make_banner(top_centre - 0.5f * width * right, width * right, length, front, cells_u,
                    cells_v, 500u + static_cast<std::uint64_t>(banner_index));
    const int mat = banner_mats[static_cast<std::size_t>(banner_index) % banner_mats.size()];
    scene.add_object("banner_" + std::to_string(banner_index), cloth, mat);
    const glm::vec3 rod_end = (0.5f * width + 0.12f) * right;
    rods.append(make_rod(top_centre - rod_end, top_centre + rod_end, 0.025f, 12));
    for (float e : {-1.0f, 1.0f}) {
      MeshData finial = make_sphere(0.05f, 8, 12);
      finial.transform(place(top_centre + e * rod_end));
      rods.append(finial);
    }
    ++banner_index;
  };
  for (float side : {-1.0f, 1.0f}) {
    for (int bay : {1, 3, 6, 8}) {
      hang(glm::vec3(column_x(bay) + 0.5f * kBay, 10.95f, side * 5.45f),
           glm::vec3(0.0f, 0.0f, -side), 1.5f, 3.4f, 20, 48);
    }
  }
  for (float z : {-3.2f, 3.2f}) {
    hang(glm::vec3(kEndWallX - 0.08f, 10.6f, z), glm::vec3(-1.0f, 0.0f, 0.0f), 2.2f, 6.5f, 24, 64);
  }

  // Lanterns under the arcades and in the upper galleries, each with its point light.
  MeshData glow;
  int lamp = 0;
  for (float side : {-1.0f, 1.0f}) {
    for (float x : {-9.0f, 0.0f, 9.0f}) {
      for (const Storey* storey : {&kGround, &kUpper}) {
        const bool ground = storey == &kGround;
        const glm::vec3 at(x, storey->top_y - (ground ? 0.9f : 0.8f), side * 7.6f);
        MeshData bulb = make_sphere(0.09f, 10, 16);
        bulb.transform(place(at));
        glow.append(bulb);
        rods.append(make_rod(at + glm::vec3(0.0f, 0.08f, 0.0f),
                             glm::vec3(at.x, storey->top_y, at.z), 0.012f, 8));
        // The light sits at the bulb's centre: the bulb's own surface faces away from it
        // and is not lit at point-blank range.
        scene.add_point_light(std::string(ground ? "lamp_ground_" : "lamp_upper_") +
                                  (side > 0 ? "north_" : "south_") + std::to_string(lamp++),
                              glm::vec3(1.0f, 0.72f, 0.42f), ground ? 40.0f : 25.0f, at, 16.0f);
      }
    }
  }
  scene.add_object("lantern_glow", glow, lantern_mat);
  scene.add_object("bronze_rods", rods, bronze_mat);

  // The fountain: a round basin, water, a pedestal bowl.
  {
    std::vector<glm::vec2> basin = {{1.8f, 0.0f}, {1.8f, 0.45f}, {1.9f, 0.5f}, {1.9f, 0.6f},
                                    {1.6f, 0.6f}, {1.6f, 0.2f},  {0.0f, 0.2f}};
    std::vector<glm::vec2> bowl = {{0.32f, 0.2f}, {0.28f, 0.3f}, {0.2f, 0.4f},  {0.18f, 1.0f},
                                   {0.25f, 1.1f}, {0.5f, 1.25f}, {0.75f, 1.4f}, {0.8f, 1.5f},
                                   {0.72f, 1.5f}, {0.4f, 1.4f},  {0.0f, 1.38f}};
    MeshData fountain = make_lathe(basin, 64, 4.0f, 0.5f);
    fountain.append(make_lathe(bowl, 40, 2.0f, 0.5f));
    scene.add_object("fountain", fountain, stone_mat);
    scene.add_object("water", make_lathe({{1.6f, 0.5f}, {0.0f, 0.5f}}, 64), water_mat);
  }

  // Potted plants: four along each side of the courtyard and one near the camera.
  {
    MeshData pots, soil, leaves;
    std::vector<glm::vec3> spots;
    for (float side : {-1.0f, 1.0f}) {
      for (float x : {-12.0f, -6.0f, 6.0f, 12.0f}) spots.emplace_back(x, 0.0f, side * 4.3f);
    }
    spots.emplace_back(-11.0f, 0.0f, -1.4f);  // 3 m from the camera, lower left
    std::uint64_t seed = 900;
    for (const glm::vec3& at : spots) {
      const glm::mat4 m = place(at, 0.0f);
      pots.append(make_pot(0.32f, 0.55f, 32), m);
      soil.append(make_soil(0.3f, 0.5f, 32), m);
      leaves.append(make_leaves(40, 0.62f, 0.18f, 0.48f, seed++), m);
    }
    scene.add_object("pots", pots, terracotta_mat);
    scene.add_object("soil", soil, soil_mat);
    scene.add_object("leaves", leaves, leaf_mat);
  }

  scene.add_camera("camera", glm::vec3(-14.0f, 1.7f, 0.6f), glm::vec3(kEndWallX, 4.0f, 0.0f),
                   0.85f);
  // The sun from the south, high, slightly from the west: it lights the north colonnade's
  // face and throws the south one into shade.
  scene.add_directional_light("sun", glm::vec3(1.0f, 0.93f, 0.82f), 3.2f,
                              glm::vec3(0.3f, -0.8f, 0.5f));
  scene.add_spot_light("far_wall_spot", glm::vec3(1.0f, 0.85f, 0.65f), 80.0f,
                       glm::vec3(8.0f, 9.0f, 0.0f), glm::vec3(1.0f, -0.2f, 0.0f), 0.25f, 0.5f);
}

}  // namespace scenes
