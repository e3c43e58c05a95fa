// The renderer's internal data: set-up triangles, tiles and the per-tile kernels that the
// SIMD translation unit (raster_simd.cpp) compiles once per Highway target.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "engine/renderer.h"
#include "texture.h"

namespace engine::detail {

// Sub-pixel precision of snapped vertex positions: 8 bits.
inline constexpr int kSubpixelBits = 8;
inline constexpr int kSubpixel = 1 << kSubpixelBits;
inline constexpr int kTileSize = 64;  // pixels; tiles are square
// Vertices are snapped relative to the viewport centre and clipped to this guard band, so
// snapped coordinates fit 22 bits and an edge function's variation across one tile stays
// below 2^29: tile-relative edge values fit int32 (see TileEdge).
inline constexpr float kGuardBandPixels = 8192.0f;
inline constexpr int kMaxFrameSize = 8192;
inline constexpr std::uint32_t kNoTriangle = 0xFFFFFFFFu;

// The frustum of one frame: what the set-up needs from the camera.
struct FrameGeometry {
  glm::vec3 row_x, row_y, row_w;  // world -> clip rows
  float off_x, off_y, off_w;
  float znear, zfar;
  float guard_x, guard_y;  // guard band as multiples of W
  int width, height;
};

// A vertex's outcode: not finite; outside one side of the view volume as the trivial
// rejection tests it (all three corners outside one side: nothing drawn); behind one of the
// planes the triangle is clipped against (the near and far planes, the guard band).
enum : std::uint16_t {
  kNotFinite = 1u << 0,
  kOutRight = 1u << 1,   // x > w
  kOutLeft = 1u << 2,    // x < -w
  kOutTop = 1u << 3,     // y > w
  kOutBottom = 1u << 4,  // y < -w
  kOutNear = 1u << 5,    // w < near
  kOutFar = 1u << 6,     // w > far
  kClipNear = 1u << 7,
  kClipFar = 1u << 8,
  kClipLeft = 1u << 9,
  kClipRight = 1u << 10,
  kClipBottom = 1u << 11,
  kClipTop = 1u << 12,
};
constexpr std::uint16_t kOutAny = kOutRight | kOutLeft | kOutTop | kOutBottom | kOutNear | kOutFar;
constexpr std::uint16_t kClipAny =
    kClipNear | kClipFar | kClipLeft | kClipRight | kClipBottom | kClipTop;

// The set-up's per-vertex work for a chunk, vectorised: each vertex to clip space (X, Y, W),
// its outcode, and where W is at least the near plane and all is finite its snapped
// position (sub-pixels from the viewport centre, y up) and q = 1 / W; elsewhere 0, 0, 0.
// The same operations in the same order as the scalar snap of a clipped polygon's vertices.
struct VertexTransformJob {
  const glm::vec3* positions;  // count of them, in order
  std::size_t count;
  FrameGeometry geometry;
  float* clip_x;
  float* clip_y;
  float* clip_w;
  std::int32_t* screen_x;
  std::int32_t* screen_y;
  double* screen_q;
  std::uint16_t* outcode;
};
void transform_vertices(const VertexTransformJob& job);

// One screen-space triangle after clipping, culling and snapping, ready to rasterise.
// Edge i is inside where a[i] * px + b[i] * row + c[i] >= 0 for integer pixel column px and
// row (row 0 at the top); the top-left rule is folded into c.
struct SetupTriangle {
  std::int32_t a[3], b[3];
  std::int64_t c[3];
  std::int32_t x0, x1, y0, y1;  // pixel bounds, inclusive
  // Screen-linear planes over (px, row), each (a, b, c) for a px + b row + c: q = 1/w, and
  // each attribute times q, so that attribute = plane / q is perspective-correct.
  glm::vec3 q_plane;
  glm::vec3 u_plane, v_plane;              // TEXCOORD_0 (zero when the mesh has none)
  glm::vec3 nx_plane, ny_plane, nz_plane;  // normal (flipped for back faces)
  std::int32_t material;  // index into the frame's MaterialData table (default resolved)
  bool back_face;         // seen from behind (double-sided material): flip the normal
  bool alpha_mask;        // coverage depends on the base colour's alpha
};

struct MaterialData {
  glm::vec4 base_color{1.0f};
  glm::vec3 emissive{0.0f};
  const MipTexture* base_texture = nullptr;
  const MipTexture* emissive_texture = nullptr;
  bool alpha_mask = false;
  float alpha_cutoff = 0.5f;
  bool double_sided = false;
};

// A tile's buffers, reused from frame to frame by the worker that renders it.
struct alignas(64) TileBuffers {
  float depth_q[kTileSize * kTileSize];  // 1/w, 0 = nothing drawn (sky)
  std::uint32_t triangle[kTileSize * kTileSize];
  // The G-buffer, planar for the SIMD light pass.
  float albedo[3][kTileSize * kTileSize];
  float normal[3][kTileSize * kTileSize];
  float emissive[3][kTileSize * kTileSize];
  float depth[kTileSize * kTileSize];  // metres; +inf for sky
  // What the material pass reads: the material (index into the frame's MaterialData table,
  // -1 for sky), uv and its derivatives per pixel.
  std::int32_t material[kTileSize * kTileSize];
  float uv[2][kTileSize * kTileSize];
  float duv_dx[2][kTileSize * kTileSize];
  float duv_dy[2][kTileSize * kTileSize];
};

// The G-buffer's geometry from the visibility buffer: depth, normal, material, uv and its
// derivatives. Vectors whose drawn pixels come from up to four triangles are evaluated at
// once from their planes; vectors of more, triangle by triangle with per-pixel rounding.
struct ResolveJob {
  int tile_x0, tile_y0, tile_w, tile_h;
  const SetupTriangle* const* chunk_triangles;  // visibility id = chunk << 20 | index
  bool want_normal;
};
void resolve_tile(const ResolveJob& job, TileBuffers& tile);

// The material pass over one tile: albedo and emissive from the material and its textures.
// Runs of pixels sharing a material whose textures allow it are sampled with gathers; the
// rest go through shade_pixel, one at a time.
struct ShadeJob {
  const MaterialData* materials;
  int tile_w, tile_h;
  void (*shade_pixel)(const MaterialData& material, TileBuffers& tile, int index);
};
void shade_tile(const ShadeJob& job, TileBuffers& tile);

// The nearest and farthest finite depth of a tile's G-buffer (near > far: nothing drawn).
void depth_range(const TileBuffers& tile, int tile_w, int tile_h, float& near, float& far);

// Decides a masked triangle's alpha test at one pixel: true when the fragment is kept.
using AlphaTest = bool (*)(const void* context, const SetupTriangle& tri, int px, int row);

// The light and the camera as the light pass needs them, in world space.
struct LightPassInput {
  glm::vec3 camera_position, forward, right, up;  // right/up scaled by tan(fov/2) (and aspect)
  int width, height;
  Shading shading;
  Environment environment;
  const std::vector<Light>* lights;
};

// Coverage and depth for every triangle of one tile's bin, in bin order.
struct RasterTileJob {
  int tile_x0, tile_y0, tile_w, tile_h;
  const SetupTriangle* const* triangles;  // in submission order
  const std::uint32_t* ids;               // visibility-buffer id of each
  std::size_t count;
  AlphaTest alpha_test;
  const void* alpha_context;
  const MaterialData* materials;  // the frame's table, indexed by SetupTriangle::material
};

void raster_tile(const RasterTileJob& job, TileBuffers& tile);
// The light pass over one tile's G-buffer into the frame's colour planes.
void light_tile(const LightPassInput& in, const TileBuffers& tile, int tile_x0, int tile_y0,
                int tile_w, int tile_h, Frame& frame);

}  // namespace engine::detail
