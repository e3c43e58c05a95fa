// Small procedural textures for the scenes, and PNG encoding for embedding them in a GLB.
// Every texture tiles seamlessly (the scenes repeat them with REPEAT wrapping). Colours are
// authored, and stored, sRGB-encoded as glTF expects for base colour; alpha is linear coverage.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace scenes {

struct Rgba8Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> pixels;  // row-major RGBA, row 0 at the top (v = 0)
  std::string name;

  Rgba8Image(int w, int h, std::string image_name);
  // colour: sRGB-encoded RGB in [0, 1], alpha in [0, 1]; clamped and rounded.
  void set(int x, int y, const glm::vec4& colour);
};

// PNG bytes (8-bit RGBA). Deterministic: same image, same bytes.
std::vector<std::uint8_t> encode_png(const Rgba8Image& image);

// cells x cells squares alternating between a and b, with a faint grain so that filtering
// and blur are visible even inside a square.
Rgba8Image checker_texture(int size, int cells, const glm::vec3& a, const glm::vec3& b);

// Square floor tiles (tiles x tiles per texture) in slightly varied stone colours, separated
// by grout lines.
Rgba8Image floor_tile_texture(int size, int tiles, std::uint64_t seed);

// Ashlar masonry: courses of blocks with mortar joints, staggered course to course, over
// tinted noise. For walls, arches and columns.
Rgba8Image masonry_texture(int size, const glm::vec3& stone, std::uint64_t seed);

// Fine mottled noise around a colour (plaster, terracotta, painted surfaces).
Rgba8Image mottled_texture(int size, const glm::vec3& colour, float amount, std::uint64_t seed);

// A hanging banner: a border, vertical stripes and a diamond emblem; v runs down the cloth.
Rgba8Image banner_texture(int size, const glm::vec3& field, const glm::vec3& stripe,
                          const glm::vec3& trim);

// A leaf-shaped cut-out (alpha 1 inside, 0 outside) with a midrib and side veins. The stem
// is at v = 1 (bottom of the image), the tip at v = 0. Transparent texels keep the leaf's
// colour, so mipmaps do not darken the edge.
Rgba8Image leaf_texture(int size);

// Chain-link fence wire: a diamond lattice (diamonds x diamonds per texture), wires
// wire_fraction of a diamond's diagonal thick; alpha 0 in the holes.
Rgba8Image chain_link_texture(int size, int diamonds, float wire_fraction);

// Wood grain along v (planks, posts, table tops).
Rgba8Image wood_texture(int size, const glm::vec3& light, const glm::vec3& dark,
                        std::uint64_t seed);

// Running-bond brick wall (bricks per texture: 4 across, 8 courses).
Rgba8Image brick_texture(int size, std::uint64_t seed);

}  // namespace scenes
