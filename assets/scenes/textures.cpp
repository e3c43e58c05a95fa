#include "textures.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

#include "prng.h"

// stb_image_write's implementation, private to this file (STB_IMAGE_WRITE_STATIC), so it
// cannot clash with the copy that tinygltf's shared library resolves at run time.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wsign-compare"
#define STB_IMAGE_WRITE_STATIC
#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb/stb_image_write.h>
#pragma GCC diagnostic pop

namespace scenes {

namespace {

constexpr float kPi = std::numbers::pi_v<float>;

int wrap(int i, int period) {
  return ((i % period) + period) % period;
}

float smooth(float t) {
  return t * t * (3.0f - 2.0f * t);
}

// Value noise on a lattice that repeats every `period` cells, so the texture tiles.
float value_noise(float x, float y, int period, std::uint64_t seed) {
  const float fx = std::floor(x), fy = std::floor(y);
  const int x0 = static_cast<int>(fx), y0 = static_cast<int>(fy);
  const float tx = smooth(x - fx), ty = smooth(y - fy);
  auto h = [&](int i, int j) { return lattice_hash(wrap(i, period), wrap(j, period), seed); };
  const float top = h(x0, y0) + (h(x0 + 1, y0) - h(x0, y0)) * tx;
  const float bottom = h(x0, y0 + 1) + (h(x0 + 1, y0 + 1) - h(x0, y0 + 1)) * tx;
  return top + (bottom - top) * ty;
}

// Fractal sum of value noise at (u, v) in texture units ([0, 1) per repeat), in [0, 1].
float fbm(float u, float v, int base_period, int octaves, std::uint64_t seed) {
  float sum = 0.0f, amplitude = 0.5f, total = 0.0f;
  int period = base_period;
  for (int o = 0; o < octaves; ++o) {
    sum += amplitude * value_noise(u * static_cast<float>(period), v * static_cast<float>(period),
                                   period, seed + static_cast<std::uint64_t>(o) * 7919u);
    total += amplitude;
    amplitude *= 0.5f;
    period *= 2;
  }
  return sum / total;
}

// Texel centre in texture units.
float centre(int i, int size) {
  return (static_cast<float>(i) + 0.5f) / static_cast<float>(size);
}

// Coverage of an edge at signed distance d (texels, positive inside): a one-texel ramp.
float coverage(float d) {
  return std::clamp(d + 0.5f, 0.0f, 1.0f);
}

}  // namespace

Rgba8Image::Rgba8Image(int w, int h, std::string image_name)
    : width(w),
      height(h),
      pixels(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 4u, 0),
      name(std::move(image_name)) {}

void Rgba8Image::set(int x, int y, const glm::vec4& colour) {
  const std::size_t at = (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                          static_cast<std::size_t>(x)) *
                         4u;
  for (int c = 0; c < 4; ++c) {
    const float v = std::clamp(colour[c], 0.0f, 1.0f);
    pixels[at + static_cast<std::size_t>(c)] = static_cast<std::uint8_t>(std::lround(v * 255.0f));
  }
}

std::vector<std::uint8_t> encode_png(const Rgba8Image& image) {
  std::vector<std::uint8_t> png;
  auto append = [](void* context, void* data, int size) {
    auto* out = static_cast<std::vector<std::uint8_t>*>(context);
    const auto* bytes = static_cast<const std::uint8_t*>(data);
    out->insert(out->end(), bytes, bytes + size);
  };
  stbi_write_png_to_func(append, &png, image.width, image.height, 4, image.pixels.data(),
                         image.width * 4);
  return png;
}

Rgba8Image checker_texture(int size, int cells, const glm::vec3& a, const glm::vec3& b) {
  Rgba8Image image(size, size, "checker");
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      const int cx = x * cells / size, cy = y * cells / size;
      const glm::vec3 base = ((cx + cy) % 2 == 0) ? a : b;
      const float grain = 1.0f + 0.08f * (fbm(centre(x, size), centre(y, size), 16, 4, 11) - 0.5f);
      image.set(x, y, glm::vec4(base * grain, 1.0f));
    }
  }
  return image;
}

Rgba8Image floor_tile_texture(int size, int tiles, std::uint64_t seed) {
  Rgba8Image image(size, size, "floor_tiles");
  const float tile_px = static_cast<float>(size) / static_cast<float>(tiles);
  const float grout_px = 0.035f * tile_px;
  const glm::vec3 light(0.80f, 0.74f, 0.63f), dark(0.62f, 0.55f, 0.47f);
  const glm::vec3 grout(0.33f, 0.31f, 0.28f);
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      const int tx = static_cast<int>(static_cast<float>(x) / tile_px);
      const int ty = static_cast<int>(static_cast<float>(y) / tile_px);
      const float lx = static_cast<float>(x) + 0.5f - static_cast<float>(tx) * tile_px;
      const float ly = static_cast<float>(y) + 0.5f - static_cast<float>(ty) * tile_px;
      const float edge = std::min({lx, ly, tile_px - lx, tile_px - ly});  // texels to the seam
      const float tint = 0.92f + 0.16f * lattice_hash(tx, ty, seed);
      const float u = centre(x, size), v = centre(y, size);
      // Marble-like veins: the noise folded around a level set.
      const float vein = std::abs(fbm(u, v, 4, 5, seed + 1) - 0.5f);
      const float veining = 0.85f + 0.15f * std::clamp(vein * 8.0f, 0.0f, 1.0f);
      const glm::vec3 stone = ((tx + ty) % 2 == 0 ? light : dark) * tint * veining;
      // A slight darkening towards the worn tile edge, then the grout line.
      const float bevel =
          0.9f + 0.1f * std::clamp((edge - grout_px) / (0.08f * tile_px), 0.0f, 1.0f);
      const float in_tile = coverage(edge - grout_px);
      image.set(x, y, glm::vec4(glm::mix(grout, stone * bevel, in_tile), 1.0f));
    }
  }
  return image;
}

Rgba8Image masonry_texture(int size, const glm::vec3& stone, std::uint64_t seed) {
  Rgba8Image image(size, size, "masonry");
  constexpr int kCourses = 4, kBlocks = 2;
  const float course_px = static_cast<float>(size) / kCourses;
  const float block_px = static_cast<float>(size) / kBlocks;
  const float joint_px = 0.04f * course_px;
  const glm::vec3 mortar = stone * 0.62f;
  for (int y = 0; y < size; ++y) {
    const int course = static_cast<int>(static_cast<float>(y) / course_px);
    const float ly = static_cast<float>(y) + 0.5f - static_cast<float>(course) * course_px;
    // Odd courses shift by half a block (the lattice still repeats: kBlocks is even-aligned).
    const float shift = (course % 2) ? 0.5f * block_px : 0.0f;
    for (int x = 0; x < size; ++x) {
      const float sx = std::fmod(static_cast<float>(x) + 0.5f + shift, static_cast<float>(size));
      const int block = static_cast<int>(sx / block_px);
      const float lx = sx - static_cast<float>(block) * block_px;
      const float edge = std::min({lx, ly, block_px - lx, course_px - ly});
      const float tint = 0.9f + 0.2f * lattice_hash(block, course, seed);
      const float noise = fbm(centre(x, size), centre(y, size), 8, 5, seed + 3);
      const glm::vec3 face = stone * tint * (0.82f + 0.36f * noise);
      image.set(x, y, glm::vec4(glm::mix(mortar, face, coverage(edge - joint_px)), 1.0f));
    }
  }
  return image;
}

Rgba8Image mottled_texture(int size, const glm::vec3& colour, float amount, std::uint64_t seed) {
  Rgba8Image image(size, size, "mottled");
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      const float n = fbm(centre(x, size), centre(y, size), 8, 5, seed);
      image.set(x, y, glm::vec4(colour * (1.0f + amount * 2.0f * (n - 0.5f)), 1.0f));
    }
  }
  return image;
}

Rgba8Image banner_texture(int size, const glm::vec3& field, const glm::vec3& stripe,
                          const glm::vec3& trim) {
  const int width = size, height = 2 * size;  // the cloth is twice as long as it is wide
  Rgba8Image image(width, height, "banner");
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const float u = centre(x, width), v = centre(y, height);
      const float px = static_cast<float>(width);  // texels per unit u
      glm::vec3 c = field;
      // Two vertical stripes.
      const float stripe_d = std::min(std::abs(u - 0.3f), std::abs(u - 0.7f));
      c = glm::mix(c, stripe, coverage((0.05f - stripe_d) * px));
      // The emblem: a trim-coloured diamond with a field-coloured heart.
      const float diamond = std::abs(u - 0.5f) / 0.32f + std::abs(v - 0.42f) / 0.16f;
      c = glm::mix(c, trim, coverage((1.0f - diamond) * 0.16f * px));
      c = glm::mix(c, field, coverage((0.55f - diamond) * 0.16f * px));
      // A trim border all round.
      const float border = std::min({u, 1.0f - u, 0.5f * v, 0.5f * (1.0f - v)});
      c = glm::mix(trim, c, coverage((border - 0.05f) * px));
      // Woven texture: a faint cross-hatch at the thread scale.
      const float weave = 0.96f + 0.04f * static_cast<float>((x + y) % 2);
      image.set(x, y, glm::vec4(c * weave, 1.0f));
    }
  }
  return image;
}

Rgba8Image leaf_texture(int size) {
  Rgba8Image image(size, size, "leaf");
  const glm::vec3 blade(0.20f, 0.42f, 0.13f), rib(0.50f, 0.62f, 0.30f);
  const float px = static_cast<float>(size);
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      const float u = centre(x, size), v = centre(y, size);
      const float t = 1.0f - v;  // 0 at the stem, 1 at the tip
      const float across = std::abs(u - 0.5f);
      // Half-width of the blade: zero at both ends, widest a little below the middle.
      const float half_width =
          (t > 0.06f && t < 0.98f)
              ? 0.46f * std::pow(std::sin(kPi * std::pow((t - 0.06f) / 0.92f, 0.8f)), 0.9f)
              : 0.0f;
      float alpha = coverage((half_width - across) * px);
      // The stalk below the blade.
      if (t <= 0.1f) alpha = std::max(alpha, coverage((0.015f - across) * px));
      glm::vec3 c = blade * (0.85f + 0.3f * t) * (1.0f - 0.25f * across / 0.46f);
      // Side veins slant towards the tip from the midrib.
      const float vein_phase = std::fmod(t * 9.0f - across * 7.0f + 10.0f, 1.0f);
      const float vein = coverage((0.05f - std::abs(vein_phase - 0.5f)) * px / 9.0f);
      c = glm::mix(c, rib, 0.35f * vein);
      c = glm::mix(c, rib, coverage((0.012f - across) * px));
      image.set(x, y, glm::vec4(c, alpha));
    }
  }
  return image;
}

Rgba8Image chain_link_texture(int size, int diamonds, float wire_fraction) {
  Rgba8Image image(size, size, "chain_link");
  const glm::vec3 metal(0.66f, 0.68f, 0.70f);
  const float px_per_diamond = static_cast<float>(size) / static_cast<float>(diamonds);
  const float half_wire = 0.5f * wire_fraction;  // in diamond diagonals
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      const float gx = centre(x, size) * static_cast<float>(diamonds);
      const float gy = centre(y, size) * static_cast<float>(diamonds);
      // Two families of diagonal wires, x + y = k and x - y = k; distance perpendicular to
      // a wire is the offset along the diagonal over sqrt 2.
      auto distance = [](float a) {
        return std::abs(a - std::round(a)) / std::numbers::sqrt2_v<float>;
      };
      const float d = std::min(distance(gx + gy), distance(gx - gy));
      const float alpha = coverage((half_wire - d) * px_per_diamond);
      // Round wire: brighter along its middle.
      const float across = std::clamp(d / half_wire, 0.0f, 1.0f);
      const float shade = 0.55f + 0.45f * std::sqrt(1.0f - across * across);
      image.set(x, y, glm::vec4(metal * shade, alpha));
    }
  }
  return image;
}

Rgba8Image wood_texture(int size, const glm::vec3& light, const glm::vec3& dark,
                        std::uint64_t seed) {
  Rgba8Image image(size, size, "wood");
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      const float u = centre(x, size), v = centre(y, size);
      // Grain lines of constant u, wobbled by low-frequency noise along v.
      const float warp = fbm(u, v, 2, 3, seed) * 3.0f;
      const float rings = 0.5f + 0.5f * std::sin(2.0f * kPi * (u * 12.0f + warp));
      const float streak = fbm(u, v, 32, 3, seed + 5);
      const glm::vec3 c = glm::mix(light, dark, 0.7f * rings * rings + 0.3f * streak);
      image.set(x, y, glm::vec4(c, 1.0f));
    }
  }
  return image;
}

Rgba8Image brick_texture(int size, std::uint64_t seed) {
  Rgba8Image image(size, size, "brick");
  constexpr int kAcross = 4, kCourses = 8;
  const float brick_w = static_cast<float>(size) / kAcross;
  const float brick_h = static_cast<float>(size) / kCourses;
  const float joint = 0.12f * brick_h;
  const glm::vec3 mortar(0.55f, 0.53f, 0.50f);
  for (int y = 0; y < size; ++y) {
    const int course = static_cast<int>(static_cast<float>(y) / brick_h);
    const float ly = static_cast<float>(y) + 0.5f - static_cast<float>(course) * brick_h;
    const float shift = (course % 2) ? 0.5f * brick_w : 0.0f;
    for (int x = 0; x < size; ++x) {
      const float sx = std::fmod(static_cast<float>(x) + 0.5f + shift, static_cast<float>(size));
      const int brick = static_cast<int>(sx / brick_w);
      const float lx = sx - static_cast<float>(brick) * brick_w;
      const float edge = std::min({lx, ly, brick_w - lx, brick_h - ly});
      const float h = lattice_hash(brick, course, seed);
      const glm::vec3 clay =
          glm::mix(glm::vec3(0.55f, 0.22f, 0.14f), glm::vec3(0.70f, 0.36f, 0.22f), h);
      const float noise = fbm(centre(x, size), centre(y, size), 16, 4, seed + 9);
      const glm::vec3 face = clay * (0.8f + 0.4f * noise);
      image.set(x, y, glm::vec4(glm::mix(mortar, face, coverage(edge - joint)), 1.0f));
    }
  }
  return image;
}

}  // namespace scenes
