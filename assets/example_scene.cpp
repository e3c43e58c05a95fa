#include "example_scene.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <thread>
#include <vector>

#include <glm/glm.hpp>

namespace assets {
namespace {

using glm::vec3;

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kPi = 3.14159265358979f;
constexpr float kEyeHeight = 0.5f;  // metres above the ground

enum class Material { Ground, Red, CheckerBox, Striped, Green, Blue, Light };

struct Sphere {
  vec3 centre;
  float radius;
  Material material;
  vec3 emission{0.0f};  // Light only
};

// A box turned about the vertical axis through its centre.
struct Box {
  vec3 centre, half;
  float yaw_rad;
  Material material;
};

struct Hit {
  float t = kInf;
  vec3 normal{0.0f};
  vec3 local{0.0f};  // texture coordinates: box-local or world position
  Material material = Material::Ground;
  vec3 emission{0.0f};
};

struct Scene {
  std::vector<Sphere> spheres;
  std::vector<Box> boxes;
};

Scene make_scene() {
  Scene s;
  s.spheres = {
      {{-0.36f, 0.34f, 1.5f}, 0.09f, Material::Red},
      {{-0.80f, 0.34f, 5.2f}, 0.34f, Material::Striped},
      {{-3.4f, 1.4f, 20.0f}, 1.4f, Material::Green},
  };
  s.boxes = {
      {{0.20f, 0.40f, 5.0f}, {0.40f, 0.40f, 0.40f}, 35.0f * kPi / 180.0f, Material::CheckerBox},
      {{3.6f, 1.0f, 21.0f}, {1.0f, 1.0f, 1.0f}, 20.0f * kPi / 180.0f, Material::Blue},
  };
  // Small and very bright: each blurs into a disc the size of its circle of confusion. Placed
  // by where they appear in a 16:9 frame (u: -1 left .. 1 right edge, v: 0 horizon .. 1 top
  // edge) so that none hides behind the far objects.
  struct LightSpec {
    float u, v, z;
    vec3 colour;
  };
  const vec3 warm(1.0f, 0.72f, 0.42f), white(1.0f), cyan(0.45f, 0.85f, 1.0f),
      pink(1.0f, 0.45f, 0.7f), amber(1.0f, 0.55f, 0.15f);
  const LightSpec lights[] = {
      {-0.86f, 0.35f, 40.0f, warm},  {-0.72f, 0.76f, 42.0f, cyan}, {-0.46f, 0.68f, 38.0f, white},
      {-0.18f, 0.45f, 40.0f, amber}, {0.04f, 0.80f, 41.0f, pink},  {0.20f, 0.52f, 39.0f, warm},
      {0.46f, 0.64f, 40.0f, white},  {0.72f, 0.42f, 42.0f, cyan},  {0.88f, 0.74f, 40.0f, amber},
  };
  const float tan_h = 0.5f * kExampleSensorWidthMm / kExampleFocalLengthMm;
  for (const LightSpec& l : lights) {
    const vec3 centre(l.u * l.z * tan_h, kEyeHeight + l.v * l.z * tan_h * 9.0f / 16.0f, l.z);
    s.spheres.push_back({centre, 0.035f, Material::Light, 40.0f * l.colour});
  }
  return s;
}

void intersect_sphere(const Sphere& s, vec3 o, vec3 d, Hit& hit) {
  const vec3 oc = o - s.centre;
  const float b = glm::dot(oc, d), c = glm::dot(oc, oc) - s.radius * s.radius;
  const float disc = b * b - c;
  if (disc < 0.0f) return;
  const float root = std::sqrt(disc);
  float t = -b - root;
  if (t <= 1e-4f) t = -b + root;
  if (t <= 1e-4f || t >= hit.t) return;
  hit.t = t;
  hit.local = o + t * d;
  hit.normal = (hit.local - s.centre) / s.radius;
  hit.material = s.material;
  hit.emission = s.emission;
}

void intersect_box(const Box& b, vec3 o, vec3 d, Hit& hit) {
  const float c = std::cos(b.yaw_rad), s = std::sin(b.yaw_rad);
  // World to box-local: rotate by -yaw about y.
  auto to_local = [&](vec3 v) { return vec3(c * v.x - s * v.z, v.y, s * v.x + c * v.z); };
  auto to_world = [&](vec3 v) { return vec3(c * v.x + s * v.z, v.y, -s * v.x + c * v.z); };
  const vec3 lo = to_local(o - b.centre), ld = to_local(d);
  float t0 = -kInf, t1 = kInf;
  for (int a = 0; a < 3; ++a) {
    if (std::abs(ld[a]) < 1e-12f) {
      if (std::abs(lo[a]) > b.half[a]) return;
      continue;
    }
    float ta = (-b.half[a] - lo[a]) / ld[a], tb = (b.half[a] - lo[a]) / ld[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  if (t0 > t1) return;
  const float t = t0 > 1e-4f ? t0 : t1;
  if (t <= 1e-4f || t >= hit.t) return;
  const vec3 p = lo + t * ld;
  int axis = 0;
  float best = -1.0f;
  for (int a = 0; a < 3; ++a)
    if (float f = std::abs(p[a]) / b.half[a]; f > best) {
      best = f;
      axis = a;
    }
  vec3 n(0.0f);
  n[axis] = p[axis] > 0.0f ? 1.0f : -1.0f;
  hit.t = t;
  hit.local = p;
  hit.normal = to_world(n);
  hit.material = b.material;
  hit.emission = vec3(0.0f);
}

Hit trace(const Scene& scene, vec3 o, vec3 d) {
  Hit hit;
  if (d.y < 0.0f) {  // ground plane y = 0
    const float t = -o.y / d.y;
    if (t > 1e-4f) {
      hit.t = t;
      hit.local = o + t * d;
      hit.normal = vec3(0.0f, 1.0f, 0.0f);
      hit.material = Material::Ground;
    }
  }
  for (const Sphere& s : scene.spheres) intersect_sphere(s, o, d, hit);
  for (const Box& b : scene.boxes) intersect_box(b, o, d, hit);
  return hit;
}

bool parity(float a, float b, float c) {
  const long long n = static_cast<long long>(std::floor(a)) +
                      static_cast<long long>(std::floor(b)) + static_cast<long long>(std::floor(c));
  return (n & 1) == 0;
}

vec3 sky(vec3 d) {
  const vec3 horizon(0.85f, 0.55f, 0.36f), zenith(0.10f, 0.16f, 0.36f);
  const float t = std::sqrt(std::clamp(d.y * 3.0f, 0.0f, 1.0f));
  return glm::mix(horizon, zenith, t);
}

struct Shading {
  vec3 sun_dir = glm::normalize(vec3(-0.55f, 0.6f, -0.45f));  // towards the sun
  vec3 sun = vec3(1.0f, 0.86f, 0.68f) * 2.4f;
  vec3 ambient = vec3(0.20f, 0.25f, 0.38f);
};

// Colour of the ray o + t d; footprint_per_m is the pixel's width per metre of distance,
// used to fade the ground checker to its average where it would alias.
vec3 shade(const Scene& scene, const Shading& sh, vec3 o, vec3 d, float footprint_per_m) {
  const Hit hit = trace(scene, o, d);
  if (hit.t == kInf) return sky(d);
  if (hit.material == Material::Light) return hit.emission;
  vec3 albedo(0.5f);
  const vec3 p = hit.local;
  switch (hit.material) {
    case Material::Ground: {
      const vec3 a(0.52f, 0.50f, 0.46f), b(0.10f, 0.10f, 0.11f);
      const float footprint = hit.t * footprint_per_m / std::max(std::abs(d.y), 1e-4f);
      const float fade = std::clamp((footprint - 0.25f) / 0.5f, 0.0f, 1.0f);
      albedo = glm::mix(parity(p.x, 0.0f, p.z) ? a : b, 0.5f * (a + b), fade);
      break;
    }
    case Material::Red: albedo = vec3(0.75f, 0.10f, 0.05f); break;
    case Material::CheckerBox:  // 10 cm cells offset half a cell: no face lies on a cell border
      albedo = parity(p.x / 0.1f + 50.5f, p.y / 0.1f + 50.5f, p.z / 0.1f + 50.5f)
                   ? vec3(0.82f, 0.80f, 0.74f)
                   : vec3(0.08f, 0.08f, 0.10f);
      break;
    case Material::Striped:
      albedo = parity(p.y / 0.06f, 0.0f, 0.0f) ? vec3(0.85f) : vec3(0.15f, 0.22f, 0.55f);
      break;
    case Material::Green: albedo = vec3(0.12f, 0.45f, 0.12f); break;
    case Material::Blue: albedo = vec3(0.12f, 0.20f, 0.60f); break;
    case Material::Light: break;
  }
  const vec3 n = hit.normal;
  const vec3 x = o + hit.t * d + 1e-3f * n;
  float direct = std::max(glm::dot(n, sh.sun_dir), 0.0f);
  if (direct > 0.0f && trace(scene, x, sh.sun_dir).t < kInf) direct = 0.0f;
  const vec3 lit = albedo * (sh.sun * direct + sh.ambient * (0.6f + 0.4f * n.y));
  const float haze = 1.0f - std::exp(-hit.t / 180.0f);
  return glm::mix(lit, sky(vec3(d.x, 0.0f, d.z)), haze);
}

}  // namespace

ExampleFrame render_example_frame(const ExampleFrameOptions& opt) {
  if (opt.width < 1 || opt.width > 16384 || opt.height < 1 || opt.height > 16384)
    throw std::invalid_argument("example frame: width and height must be 1..16384");
  if (opt.samples < 1 || opt.samples > 16)
    throw std::invalid_argument("example frame: samples must be 1..16");
  const Scene scene = make_scene();
  const Shading sh;
  const int w = opt.width, h = opt.height, ns = opt.samples;
  const vec3 eye(0.0f, kEyeHeight, 0.0f);
  const float pitch = 1.0f * kPi / 180.0f;
  const vec3 forward(0.0f, -std::sin(pitch), std::cos(pitch)), right(1.0f, 0.0f, 0.0f),
      up(0.0f, std::cos(pitch), std::sin(pitch));
  const float tan_half = 0.5f * kExampleSensorWidthMm / kExampleFocalLengthMm;
  const float footprint = 2.0f * tan_half / w;
  auto ray = [&](float px, float py) {
    const float sx = (2.0f * px / w - 1.0f) * tan_half;
    const float sy = (1.0f - 2.0f * py / h) * tan_half * h / w;
    return glm::normalize(forward + sx * right + sy * up);
  };

  ExampleFrame f{postfx::RgbImage(w, h), postfx::Plane(w, h)};
  std::atomic<int> next_row{0};
  auto worker = [&] {
    for (int y; (y = next_row.fetch_add(1)) < h;) {
      for (int x = 0; x < w; ++x) {
        vec3 sum(0.0f);
        for (int j = 0; j < ns; ++j)
          for (int i = 0; i < ns; ++i)
            sum += shade(scene, sh, eye, ray(x + (i + 0.5f) / ns, y + (j + 0.5f) / ns), footprint);
        const vec3 c = sum / static_cast<float>(ns * ns);
        for (int ch = 0; ch < 3; ++ch) f.color.c[ch].at(x, y) = c[ch];
        const vec3 d = ray(x + 0.5f, y + 0.5f);
        const float t = trace(scene, eye, d).t;
        f.depth.at(x, y) = t == kInf ? kInf : t * glm::dot(d, forward);
      }
    }
  };
  int threads = opt.threads > 0
                    ? opt.threads
                    : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  threads = std::min(threads, h);
  std::vector<std::thread> pool;
  for (int i = 1; i < threads; ++i) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  return f;
}

}  // namespace assets
