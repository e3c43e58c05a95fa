#include "eval/shots.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "eval/scenes.h"

namespace eval {
namespace {

constexpr float kSensorMm = 36.0f;

// --- props -------------------------------------------------------------------------------

int add_material(engine::Scene& scene, const glm::vec3& colour, const glm::vec3& emissive,
                 const char* name) {
  engine::Material m;
  m.base_color = glm::vec4(colour, 1.0f);
  m.emissive = emissive;
  m.double_sided = true;
  m.name = name;
  scene.materials.push_back(m);
  return static_cast<int>(scene.materials.size()) - 1;
}

// A box: centre c, half-axes a, b, d (orthogonal), flat-shaded.
void add_box(engine::Scene& scene, int material, const glm::vec3& c, const glm::vec3& a,
             const glm::vec3& b, const glm::vec3& d, const char* name) {
  engine::Mesh m;
  m.material = material;
  m.name = name;
  const glm::vec3 axes[3] = {a, b, d};
  for (int k = 0; k < 3; ++k)
    for (float s : {-1.0f, 1.0f}) {
      const glm::vec3 n = s * axes[k], u = axes[(k + 1) % 3], v = axes[(k + 2) % 3];
      const glm::vec3 centre = c + n, normal = glm::normalize(n);
      const auto base = static_cast<std::uint32_t>(m.positions.size());
      for (const auto& [p, q] :
           {std::pair{-1.0f, -1.0f}, {1.0f, -1.0f}, {1.0f, 1.0f}, {-1.0f, 1.0f}}) {
        m.positions.push_back(centre + p * u + q * v);
        m.normals.push_back(normal);
      }
      for (std::uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u}) m.indices.push_back(base + i);
    }
  scene.meshes.push_back(std::move(m));
}

void add_sphere(engine::Scene& scene, int material, const glm::vec3& c, float r, const char* name) {
  constexpr int kRings = 6, kSegments = 10;
  engine::Mesh m;
  m.material = material;
  m.name = name;
  for (int i = 0; i <= kRings; ++i)
    for (int j = 0; j <= kSegments; ++j) {
      const float th = 3.14159265f * static_cast<float>(i) / kRings;
      const float ph = 2.0f * 3.14159265f * static_cast<float>(j) / kSegments;
      const glm::vec3 n(std::sin(th) * std::cos(ph), std::cos(th), std::sin(th) * std::sin(ph));
      m.positions.push_back(c + r * n);
      m.normals.push_back(n);
    }
  for (int i = 0; i < kRings; ++i)
    for (int j = 0; j < kSegments; ++j) {
      const auto a = static_cast<std::uint32_t>(i * (kSegments + 1) + j), b = a + kSegments + 1;
      for (std::uint32_t k : {a, b, a + 1, a + 1, b, b + 1}) m.indices.push_back(k);
    }
  scene.meshes.push_back(std::move(m));
}

struct Frame3 {
  glm::vec3 eye, right, up, forward;
  float tan_half_y, aspect;
};
Frame3 frame_of(const engine::Camera& c, float aspect) {
  const glm::vec3 right = glm::normalize(glm::cross(c.forward, c.up));
  return {c.position, right, glm::cross(right, c.forward), c.forward, std::tan(0.5f * c.yfov),
          aspect};
}
// A point at screen position (sx, sy) in -1..1 (right, up) and `depth` metres along the view.
glm::vec3 on_screen(const Frame3& f, float sx, float sy, float depth) {
  return f.eye +
         depth * (f.forward + sx * f.tan_half_y * f.aspect * f.right + sy * f.tan_half_y * f.up);
}

// Beads of light: tiny emissive spheres about 3 pixels across at 540 lines, 100 times
// brighter than white (as the bokeh scene's lights), at (sx, sy, depth) each.
struct Bead {
  float sx, sy, depth;
};
void add_beads(engine::Scene& scene, const engine::Camera& camera, float aspect,
               std::span<const Bead> beads) {
  const Frame3 f = frame_of(camera, aspect);
  const int glow =
      add_material(scene, {1.0f, 0.85f, 0.6f}, glm::vec3(1.0f, 0.85f, 0.6f) * 100.0f, "shot_bead");
  for (const Bead& b : beads)
    add_sphere(scene, glow, on_screen(f, b.sx, b.sy, b.depth), b.depth * f.tan_half_y * 3.0f / 540,
               "shot_bead");
}

// teapots-low: beads before the focus (1.2-2.2 m) and behind it (9-25 m), several near the
// frame's corners.
void teapots_low_props(engine::Scene& scene, const engine::Camera& camera, float aspect) {
  static constexpr Bead kBeads[] = {
      {-0.78f, 0.62f, 1.3f}, {0.8f, 0.66f, 1.7f},  {0.82f, -0.6f, 2.2f}, {-0.1f, 0.75f, 9.0f},
      {0.55f, 0.3f, 14.0f},  {-0.8f, 0.2f, 25.0f}, {0.86f, 0.0f, 18.0f}};
  add_beads(scene, camera, aspect, kBeads);
}

// bokeh-grille: a window grille 1 m from the camera (vertical iron bars 12 mm thick, 6 cm
// apart) through which the far lights show as cut discs; beads of light before the focus.
void bokeh_grille_props(engine::Scene& scene, const engine::Camera& camera, float aspect) {
  const Frame3 f = frame_of(camera, aspect);
  const int iron = add_material(scene, {0.03f, 0.03f, 0.03f}, glm::vec3(0.0f), "shot_iron");
  const glm::vec3 centre = f.eye + 1.0f * f.forward;
  for (int i = -4; i <= 4; ++i)
    add_box(scene, iron, centre + (0.06f * static_cast<float>(i)) * f.right, 0.006f * f.right,
            glm::vec3(0.0f, 1.0f, 0.0f), 0.006f * f.forward, "shot_grille");
  static constexpr Bead kBeads[] = {
      {-0.75f, 0.6f, 2.0f}, {0.75f, -0.62f, 2.6f}, {0.78f, 0.64f, 3.0f}, {-0.72f, -0.6f, 2.3f}};
  add_beads(scene, camera, aspect, kBeads);
}

// atrium-ads: the game's iron sights (game/src/sights.cpp, aimed) as geometry: a front post
// 0.6 m out whose tip is the point of aim, on a wider base, and the rear sight's two blocks
// either side of its notch 0.3 m out, dark metal, sized from the sights' 720p pixels at the
// shot's field of view.
void atrium_ads_props(engine::Scene& scene, const engine::Camera& camera, float aspect) {
  const Frame3 f = frame_of(camera, aspect);
  const int metal = add_material(scene, {0.007f, 0.007f, 0.008f}, glm::vec3(0.0f), "shot_sights");
  // One 720p pixel of the overlay at `depth`, in metres.
  const auto px = [&](float depth) { return depth * f.tan_half_y / 360.0f; };
  // A block from (x0, y0) to (x1, bottom of the frame and beyond) in overlay pixels about the
  // centre (y down), `depth` deep and 2 cm thick.
  const auto block = [&](float x0, float x1, float y0, float depth) {
    const float u = px(depth), bottom = 400.0f;
    const glm::vec3 c = f.eye + depth * f.forward + (0.5f * (x0 + x1) * u) * f.right -
                        (0.5f * (y0 + bottom) * u) * f.up;
    add_box(scene, metal, c, (0.5f * (x1 - x0) * u) * f.right, (0.5f * (bottom - y0) * u) * f.up,
            0.01f * f.forward, "shot_sights");
  };
  block(-3.0f, 3.0f, 0.0f, 0.6f);       // front post
  block(-16.0f, 16.0f, 90.0f, 0.6f);    // its base
  block(-100.0f, -11.0f, 16.0f, 0.3f);  // rear sight, left of the notch
  block(11.0f, 100.0f, 16.0f, 0.3f);    // and right
}

// atrium-leaves: beads before the focus, near the corners (behind it, the gallery's back wall
// is too near for a bead there to blur to a disc of 8 pixels).
void atrium_leaves_props(engine::Scene& scene, const engine::Camera& camera, float aspect) {
  static constexpr Bead kBeads[] = {{-0.8f, 0.65f, 1.3f},
                                    {0.8f, 0.62f, 1.9f},
                                    {0.78f, -0.6f, 1.5f},
                                    {0.1f, 0.72f, 1.8f},
                                    {-0.45f, -0.7f, 2.0f}};
  add_beads(scene, camera, aspect, kBeads);
}

// fence-wires: beads on the brick wall behind the in-focus chain link, near the corners.
void fence_wires_props(engine::Scene& scene, const engine::Camera& camera, float aspect) {
  static constexpr Bead kBeads[] = {{-0.7f, 0.55f, 10.5f},
                                    {0.7f, 0.5f, 10.5f},
                                    {0.65f, -0.45f, 9.0f},
                                    {-0.6f, -0.5f, 6.0f},
                                    {0.0f, 0.6f, 11.0f}};
  add_beads(scene, camera, aspect, kBeads);
}

Pose look_at(const glm::vec3& eye, const glm::vec3& target) {
  return {eye, glm::normalize(target - eye)};
}
Pose game_pose(const glm::vec3& eye, float yaw_deg, float pitch_deg) {
  return {eye, direction_of_yaw_pitch(yaw_deg, pitch_deg)};
}

std::vector<Shot> make_shots() {
  std::vector<Shot> s;
  const auto lens_of = [](const char* scene) { return find_scene_lens(scene)->lens; };
  const auto default_view = [&](const char* scene, const char* what) {
    Shot shot;
    shot.name = shot.scene = scene;
    shot.what = what;
    shot.lens = lens_of(scene);
    shot.motion = Motion::Pan;
    s.push_back(shot);
  };
  using Props = void (*)(engine::Scene&, const engine::Camera&, float);
  const auto posed = [&](const char* name, const char* scene, const char* what, base::ThinLens lens,
                         Pose pose, Props props) {
    Shot shot;
    shot.name = name;
    shot.scene = scene;
    shot.what = what;
    shot.lens = lens;
    shot.scene_camera = false;
    shot.pose = pose;
    shot.props = props;
    s.push_back(shot);
  };
  default_view("teapots", "the scene's view: teapots near, in focus and far on a checker floor");
  posed("teapots-low", "teapots",
        "low over the floor: the near teapot crosses the sharp one, the checker floor recedes "
        "through the focus; beads of light before and behind the focus, near the corners",
        {50.0f, 1.4f, 3.6f, kSensorMm}, look_at({-0.35f, 0.2f, -0.3f}, {0.35f, 0.15f, -3.985f}),
        teapots_low_props);
  default_view("bokeh", "the scene's view: a sharp teapot before far HDR lights");
  {
    // The same view through a lens with six blades, turned 15 degrees: the far lights' discs
    // are hexagons (methods that draw round discs only are run with the round aperture).
    Shot shot = s.back();
    shot.name = "bokeh-blades";
    shot.what = "the scene's view through six aperture blades turned 15 degrees: hexagonal discs";
    shot.lens.aperture = {6, 15.0f, 1.0f};
    s.push_back(shot);
    // Five blades: a polygon that a half turn does not map onto itself.
    shot.name = "bokeh-pentagon";
    shot.what = "the scene's view through five aperture blades: pentagonal discs";
    shot.lens.aperture = {5, 0.0f, 1.0f};
    s.push_back(shot);
  }
  posed("bokeh-grille", "bokeh",
        "through a window grille 1 m away: the far lights' discs cut by blurred bars; beads of "
        "light before the focus",
        {80.0f, 1.8f, 4.2f, kSensorMm}, look_at({0.0f, 1.12f, 1.7f}, {0.0f, 1.06f, -2.5f}),
        bokeh_grille_props);
  default_view("atrium", "the scene's view down the courtyard");
  // From assets/game/ads_atrium.txt at 1.45 s (aimed, the focus pulled to the wall): the pose
  // the script sets, the game's zoomed focal length, its aim f-number and its focus
  // (tests/test_shots.cpp runs the game's own simulation and checks these).
  posed("atrium-ads", "atrium",
        "the game's aim-down-sights script: aimed at the west wall 3.5 m away, the iron sights "
        "as geometry in front",
        {35.074f, 1.4f, 3.5f, kSensorMm}, game_pose({-12.0f, 1.7f, 0.6f}, -90.0f, 0.0f),
        atrium_ads_props);
  posed("atrium-gallery", "atrium",
        "crouched in the upper gallery: the balusters 0.9 m away over the far colonnade in "
        "focus, its roofline sharp against the bright sky",
        {35.0f, 1.4f, 12.9f, kSensorMm}, look_at({-7.5f, 7.05f, -6.9f}, {-7.5f, 9.3f, 6.0f}),
        nullptr);
  posed("atrium-leaves", "atrium",
        "low beside the near potted plant: cut-out leaves 0.5 m away over a sharp pot and "
        "column; beads of light before the focus, near the corners",
        {50.0f, 1.4f, 3.6f, kSensorMm}, look_at({-10.6f, 0.95f, -0.85f}, {-12.0f, 0.75f, -4.3f}),
        atrium_leaves_props);
  {
    // From assets/game/walk_atrium.txt: frames 15-19 of the walk forward from the scene's
    // camera (the game at its 30 fps, 4 m/s), with the atrium's lens: the game walks at f/8, whose
    // blur is under a pixel, so nothing would flicker.
    Shot shot;
    shot.name = "atrium-walk";
    shot.scene = "atrium";
    shot.what =
        "the game's walk script: five frames walking down the courtyard (flicker under a real "
        "motion)";
    shot.lens = lens_of("atrium");
    shot.scene_camera = false;
    shot.motion = Motion::Path;
    shot.path = {
        game_pose({-12.05038f, 1.65f, 0.556619f}, 88.834824f, 4.457191f),
        game_pose({-11.917076f, 1.65f, 0.553908f}, 88.834824f, 4.457191f),
        game_pose({-11.783772f, 1.65f, 0.551197f}, 88.834824f, 4.457191f),
        game_pose({-11.650467f, 1.65f, 0.548485f}, 88.834824f, 4.457191f),
        game_pose({-11.517162f, 1.65f, 0.545774f}, 88.834824f, 4.457191f),
    };
    shot.pose = shot.path.front();
    s.push_back(shot);
  }
  default_view("fence", "the scene's view: a blurred chain-link fence over a sharp teapot");
  posed("fence-wires", "fence",
        "the chain link in focus 0.7 m away before the blurred teapot and brick wall; beads of "
        "light behind the wires",
        {35.0f, 1.4f, 0.75f, kSensorMm}, look_at({0.55f, 1.05f, -0.25f}, {0.3f, 0.95f, -5.0f}),
        fence_wires_props);
  return s;
}

}  // namespace

glm::vec3 direction_of_yaw_pitch(float yaw_deg, float pitch_deg) {
  constexpr float kDeg = 3.14159265358979f / 180.0f;
  const float y = yaw_deg * kDeg, p = pitch_deg * kDeg;
  return {std::sin(y) * std::cos(p), std::sin(p), -std::cos(y) * std::cos(p)};
}

std::span<const Shot> shots() {
  static const std::vector<Shot> kShots = make_shots();
  return kShots;
}

const Shot* find_shot(std::string_view name) {
  for (const Shot& s : shots())
    if (s.name == name) return &s;
  return nullptr;
}

std::string shot_names(std::string_view separator) {
  std::string out;
  for (const Shot& s : shots()) {
    if (!out.empty()) out += separator;
    out += s.name;
  }
  return out;
}

engine::Camera posed_camera(const engine::Camera& like, const Pose& pose) {
  engine::Camera c = like;
  c.position = pose.eye;
  c.forward = glm::normalize(pose.forward);
  const glm::vec3 right = glm::normalize(glm::cross(c.forward, glm::vec3(0.0f, 1.0f, 0.0f)));
  c.up = glm::cross(right, c.forward);
  return c;
}

engine::Camera shot_camera(const Shot& shot, const engine::Camera& scene_camera, float aspect) {
  engine::Camera c = shot.scene_camera ? scene_camera : posed_camera(scene_camera, shot.pose);
  c.yfov =
      2.0f * std::atan(shot.lens.sensor_width_mm / aspect / (2.0f * shot.lens.focal_length_mm));
  return c;
}

engine::Scene shot_scene(const engine::Scene& scene, const Shot& shot, const engine::Camera& camera,
                         float aspect, std::uint64_t* props_hash) {
  engine::Scene out = scene;
  *props_hash = 0;
  if (!shot.props) return out;
  const std::size_t meshes = out.meshes.size(), materials = out.materials.size();
  shot.props(out, camera, aspect);
  // FNV-1a over the props' geometry and materials: a changed prop is a new cache key.
  std::uint64_t h = 1469598103934665603ull;
  const auto feed = [&](const void* p, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 1099511628211ull;
  };
  for (std::size_t i = meshes; i < out.meshes.size(); ++i) {
    const engine::Mesh& m = out.meshes[i];
    feed(m.positions.data(), m.positions.size() * sizeof(glm::vec3));
    feed(m.indices.data(), m.indices.size() * sizeof(std::uint32_t));
    feed(&m.material, sizeof m.material);
  }
  for (std::size_t i = materials; i < out.materials.size(); ++i) {
    const engine::Material& m = out.materials[i];
    feed(&m.base_color, sizeof m.base_color);
    feed(&m.emissive, sizeof m.emissive);
  }
  *props_hash = h;
  return out;
}

}  // namespace eval
