// The frame, phase by phase: transform vertices; clip, cull, snap and bin triangles in fixed
// chunks (so bin order is submission order whatever the thread count); then per tile, while
// its buffers are in cache: coverage and depth into a visibility buffer, the G-buffer from
// it, and the light pass.
#include "engine/renderer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <span>
#include <tuple>
#include <type_traits>
#include <utility>

#include "base/timing.h"
#include "glsl.h"
#include "raster.h"
#include "tile_pool.h"

namespace engine {

Frame::Frame(int width, int height) : width_(width), height_(height) {
  stride_ = (static_cast<std::ptrdiff_t>(width) + base::kRowAlignFloats - 1) /
            base::kRowAlignFloats * base::kRowAlignFloats;
  for (auto& p : planes_) p.assign(static_cast<std::size_t>(stride_) * height, 0.0f);
}

Camera look_at(const glm::vec3& position, const glm::vec3& target, const glm::vec3& up,
               float yfov) {
  Camera c;
  c.position = position;
  c.forward = glm::normalize(target - position);
  const glm::vec3 right = glm::normalize(glm::cross(c.forward, up));
  c.up = glm::cross(right, c.forward);
  c.yfov = yfov;
  return c;
}

using namespace detail;

namespace {

using Clock = std::chrono::steady_clock;
using base::ms_since;

constexpr std::uint32_t kTrianglesPerChunk = 4096;
constexpr int kChunkShift = 20;  // visibility id = chunk << 20 | index within the chunk
// Triangles are culled against the frustum a cluster at a time (consecutive triangles of a
// chunk, their vertices' bounding box) before any is looked at one by one.
constexpr std::uint32_t kTrianglesPerCluster = 128;
constexpr std::uint32_t kNoVertex = ~0u;

std::int64_t floor_div(std::int64_t a, std::int64_t b) {
  std::int64_t q = a / b;
  if ((a % b != 0) && ((a < 0) != (b < 0))) --q;
  return q;
}

// std::llround for |x| < 2^24, inlined and branch-free (the library call was a tenth of the
// set-up, and halves are not predictable): truncation and x - trunc(x) are exact there.
inline std::int64_t round_half_away(float x) {
  const std::int64_t i = static_cast<std::int64_t>(x);
  const float frac = x - static_cast<float>(i);
  return i + static_cast<std::int64_t>(frac >= 0.5f) - static_cast<std::int64_t>(frac <= -0.5f);
}

// A clip-space vertex (X, Y scaled so the viewport is |X|, |Y| <= W; W = view depth) and
// where it lies on the source triangle.
struct ClipVertex {
  float x, y, w;
  glm::vec3 bary;
};

// A vertex snapped to the sub-pixel grid (relative to the viewport centre, y up) and its
// q = 1/w: what the set-up reads of each corner.
struct ScreenVertex {
  std::int64_t x, y;
  double q;
};

inline ScreenVertex snap(float x, float y, float w, const FrameGeometry& g) {
  const float half_w = 0.5f * static_cast<float>(g.width);
  const float half_h = 0.5f * static_cast<float>(g.height);
  constexpr float kLimit = kGuardBandPixels * kSubpixel;
  const float inv_w = 1.0f / w;
  const float sx = std::clamp(x * inv_w * half_w * kSubpixel, -kLimit, kLimit);
  const float sy = std::clamp(y * inv_w * half_h * kSubpixel, -kLimit, kLimit);
  return {round_half_away(sx), round_half_away(sy), 1.0 / static_cast<double>(w)};
}

// A world-space box around some triangles' vertices; finite is false when a position is not
// (such a box is never culled).
struct Bounds {
  glm::vec3 lo{std::numeric_limits<float>::infinity()};
  glm::vec3 hi{-std::numeric_limits<float>::infinity()};
  bool finite = true;
  void add(const glm::vec3& p) {
    finite = finite && std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
};

// True when every point of the box is outside one plane of the view volume as the
// per-triangle trivial rejection tests it (x > w, x < -w, y > w, y < -w, w < near, w > far),
// so every triangle inside would be rejected there too. The clip coordinates are linear in
// the position: each test's extreme over the box is at the centre plus or minus the extent,
// evaluated in double with a margin far above the float rounding of the per-vertex transform.
bool box_outside(const Bounds& b, const FrameGeometry& g) {
  if (!b.finite || b.lo.x > b.hi.x) return false;
  const glm::dvec3 c = 0.5 * (glm::dvec3(b.lo) + glm::dvec3(b.hi));
  const glm::dvec3 e = 0.5 * (glm::dvec3(b.hi) - glm::dvec3(b.lo));
  const glm::dvec3 abs_c = glm::abs(c) + e;
  // The least of f(p) = n.p + k over the box, less the margin: > 0 means f > 0 everywhere.
  const auto least = [&](const glm::dvec3& n, double k) {
    const double scale = glm::dot(glm::abs(n), abs_c) + std::fabs(k);
    return glm::dot(n, c) + k - glm::dot(glm::abs(n), e) - 1e-5 * scale;
  };
  const glm::dvec3 rx(g.row_x), ry(g.row_y), rw(g.row_w);
  const double ox = g.off_x, oy = g.off_y, ow = g.off_w;
  return least(rx - rw, ox - ow) > 0 ||                          // x > w
         least(-rx - rw, -ox - ow) > 0 ||                        // x < -w
         least(ry - rw, oy - ow) > 0 ||                          // y > w
         least(-ry - rw, -oy - ow) > 0 ||                        // y < -w
         least(-rw, g.znear - ow) > 0 ||                         // w < near
         (std::isfinite(g.zfar) && least(rw, ow - g.zfar) > 0);  // w > far
}

// An allocator whose construct() with no arguments default-initialises: a triangle set up
// in place is written field by field, and value-initialising it first (zeroing its 144
// bytes, a rep stos) was a tenth of the set-up loop.
template <typename T>
struct DefaultInitAllocator : std::allocator<T> {
  template <typename U>
  struct rebind {
    using other = DefaultInitAllocator<U>;
  };
  DefaultInitAllocator() = default;
  template <typename U>
  DefaultInitAllocator(const DefaultInitAllocator<U>&) noexcept {}
  template <typename U>
  void construct(U* p) noexcept(std::is_nothrow_default_constructible_v<U>) {
    ::new (static_cast<void*>(p)) U;
  }
  template <typename U, typename... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};
using TriangleList = std::vector<SetupTriangle, DefaultInitAllocator<SetupTriangle>>;

// Two workers set up chunks at once, and the tile phase then reads every chunk's output on
// either core; each store into a line the other core read waits for the line to come back.
// So a chunk keeps what it writes few and contiguous: bins in two flat arrays (a small heap
// vector per tile and chunk took the atrium's set-up at 1280x720 on two threads from 3.7 to
// 4.5 ms), vertices transformed into its own arrays on its own worker (3.5 against 3.7 ms),
// and triangles stored after a prefetch for writing (push_prefetched).
struct alignas(64) Chunk {  // its own cache lines: two workers fill neighbouring chunks
  std::uint32_t mesh = 0, first_triangle = 0, triangle_count = 0;
  std::vector<Bounds> clusters;  // triangles [first + k * kTrianglesPerCluster, ...) each
  std::uint32_t box_culled = 0;  // this frame: triangles rejected with their box
  TriangleList triangles;
  // Tile t's triangles (indices into triangles, in order) are
  // bin_items[bin_start[t] .. bin_start[t + 1]).
  std::vector<std::uint32_t> bin_start;
  std::vector<std::uint32_t> bin_items;
  std::vector<std::uint32_t> pair_tile, pair_triangle;  // what the sort reads
  // The positions of the vertices its triangles use, in order of first use, copied when the
  // renderer is made (as the clusters' boxes are: a renderer draws the scene it was made
  // for) so the transform reads them in order; transformed by the chunk itself (a vertex
  // shared with a neighbouring chunk is transformed by both, to the same numbers).
  std::vector<glm::vec3> positions;
  std::vector<std::uint32_t> local_indices;  // per triangle corner: an index into positions
  // Per frame, per vertex (transform_vertices): clip space (X, Y, W); snapped, where it is
  // finite and in front of the near plane (what an unclipped triangle's corner needs:
  // snapped once, not once per triangle using it); and its outcode (kOut*, kClip*), so that
  // a triangle's tests are three loads and two bitwise operations.
  std::vector<float> clip_x, clip_y, clip_w;
  std::vector<std::int32_t> screen_x, screen_y;
  std::vector<double> screen_q;
  std::vector<std::uint16_t> outcode;

  std::span<const std::uint32_t> bin(std::size_t tile) const {
    return {bin_items.data() + bin_start[tile], bin_items.data() + bin_start[tile + 1]};
  }
};

// Planes f(px, row) = a px + b row + c through three (column, row, value) points. The
// triangle's part is computed once and reused for every attribute.
struct PlaneBasis {
  double x0, r0, e1x, e1r, e2x, e2r;  // (col, row) of vertex 0 and the two edge vectors / det
  PlaneBasis(const double X[3], const double R[3]) : x0(X[0]), r0(R[0]) {
    const double inv_d = 1.0 / ((X[1] - X[0]) * (R[2] - R[0]) - (X[2] - X[0]) * (R[1] - R[0]));
    e1x = (R[2] - R[0]) * inv_d;
    e1r = (X[2] - X[0]) * inv_d;
    e2x = (R[1] - R[0]) * inv_d;
    e2r = (X[1] - X[0]) * inv_d;
  }
  glm::vec3 plane(const double f[3]) const {
    const double d1 = f[1] - f[0], d2 = f[2] - f[0];
    const double a = d1 * e1x - d2 * e2x;
    const double b = d2 * e2r - d1 * e1r;
    return {static_cast<float>(a), static_cast<float>(b),
            static_cast<float>(f[0] - a * x0 - b * r0)};
  }
};

// Sutherland-Hodgman against one plane; dist(v) >= 0 is inside.
template <typename Dist>
int clip_polygon(const ClipVertex* in, int n, ClipVertex* out, Dist dist) {
  int m = 0;
  for (int i = 0; i < n; ++i) {
    const ClipVertex& a = in[i];
    const ClipVertex& b = in[(i + 1) % n];
    const float da = dist(a), db = dist(b);
    if (da >= 0.0f) out[m++] = a;
    if ((da >= 0.0f) != (db >= 0.0f)) {
      // Interpolate from the same end whichever way the edge is walked, so a neighbour that
      // shares the edge gets the very same new vertex (no cracks along clipped edges).
      const bool a_first = std::tie(a.x, a.y, a.w) < std::tie(b.x, b.y, b.w);
      const ClipVertex& p = a_first ? a : b;
      const ClipVertex& q = a_first ? b : a;
      const float dp = a_first ? da : db, dq = a_first ? db : da;
      const float t = dp / (dp - dq);
      ClipVertex v{p.x + t * (q.x - p.x), p.y + t * (q.y - p.y), p.w + t * (q.w - p.w),
                   p.bary + t * (q.bary - p.bary)};
      out[m++] = v;
    }
  }
  return m;
}

// Asks for ownership of the lines a few triangles past the end, before each store, so the
// wait for lines the other core read in the last frame's tile phase overlaps the set-up's
// work: the atrium at 1280x720 on two threads, 6.2 ms without it (6.5 on one thread), 4.5
// with it.
void prefetch_ahead(const TriangleList& triangles) {
  constexpr std::size_t kAhead = 8;
  if (triangles.size() + kAhead < triangles.capacity()) {
    const char* ahead = reinterpret_cast<const char*>(triangles.data() + triangles.size() + kAhead);
    for (std::size_t b = 0; b < sizeof(SetupTriangle); b += 64) __builtin_prefetch(ahead + b, 1);
  }
}
void push_prefetched(TriangleList& triangles, const SetupTriangle& t) {
  prefetch_ahead(triangles);
  triangles.push_back(t);
}

// The same for a triangle set up in place: the new last element, to be filled.
SetupTriangle& emplace_prefetched(TriangleList& triangles) {
  prefetch_ahead(triangles);
  return triangles.emplace_back();
}

}  // namespace

struct Renderer::Impl {
  const Scene& scene;
  TilePool pool;
  std::vector<MipTexture> textures;
  std::vector<MaterialData> materials;  // the scene's, then the default one last
  std::vector<Bounds> mesh_bounds;
  std::vector<char> mesh_visible;  // per frame: the mesh's box is not wholly outside
  std::vector<Chunk> chunks;
  std::vector<std::unique_ptr<TileBuffers>> tile_buffers;  // one per worker
  std::vector<std::vector<const SetupTriangle*>> tile_lists;
  std::vector<std::vector<std::uint32_t>> tile_ids;
  std::vector<std::vector<Light>> tile_light_lists;   // per worker
  std::vector<const SetupTriangle*> chunk_triangles;  // per frame: each chunk's first triangle
  int tiles_x = 0, tiles_y = 0;
  FrameGeometry geometry{};

  Impl(const Scene& s, int threads) : scene(s), pool(threads) {
    textures.reserve(scene.textures.size());
    for (const Texture& t : scene.textures) {
      const bool valid = t.image >= 0 && static_cast<std::size_t>(t.image) < scene.images.size();
      textures.emplace_back(
          valid ? MipTexture(scene.images[static_cast<std::size_t>(t.image)], t.sampler)
                : MipTexture());
    }
    const auto texture_of = [&](const TextureRef& ref) -> const MipTexture* {
      if (ref.texture < 0 || static_cast<std::size_t>(ref.texture) >= textures.size())
        return nullptr;
      const MipTexture& t = textures[static_cast<std::size_t>(ref.texture)];
      return t.empty() ? nullptr : &t;
    };
    for (const Material& m : scene.materials) {
      MaterialData d;
      d.base_color = m.base_color;
      d.emissive = m.emissive;
      d.base_texture = texture_of(m.base_color_texture);
      d.emissive_texture = texture_of(m.emissive_texture);
      d.alpha_mask = m.alpha_mode == AlphaMode::Mask;
      d.alpha_cutoff = m.alpha_cutoff;
      d.double_sided = m.double_sided;
      materials.push_back(d);
    }
    materials.push_back(MaterialData{});  // glTF's default material: white, single-sided

    mesh_bounds.resize(scene.meshes.size());
    mesh_visible.assign(scene.meshes.size(), 1);
    for (std::uint32_t mi = 0; mi < scene.meshes.size(); ++mi) {
      const Mesh& mesh = scene.meshes[mi];
      for (const glm::vec3& p : mesh.positions) mesh_bounds[mi].add(p);
      std::vector<std::uint32_t> local_of(mesh.positions.size(), kNoVertex);
      const std::uint32_t tris = static_cast<std::uint32_t>(mesh.indices.size() / 3);
      for (std::uint32_t t = 0; t < tris; t += kTrianglesPerChunk) {
        Chunk c;
        c.mesh = mi;
        c.first_triangle = t;
        c.triangle_count = std::min(kTrianglesPerChunk, tris - t);
        for (std::uint32_t k = 0; k < c.triangle_count; k += kTrianglesPerCluster) {
          Bounds b;
          const std::uint32_t end = std::min(c.triangle_count, k + kTrianglesPerCluster);
          for (std::uint32_t j = 3 * (t + k); j < 3 * (t + end); ++j)
            b.add(mesh.positions[mesh.indices[j]]);
          c.clusters.push_back(b);
        }
        c.local_indices.reserve(3 * static_cast<std::size_t>(c.triangle_count));
        std::vector<std::uint32_t> used;  // the mesh's vertex indices, in order of first use
        for (std::uint32_t j = 3 * t; j < 3 * (t + c.triangle_count); ++j) {
          std::uint32_t& local = local_of[mesh.indices[j]];
          if (local == kNoVertex) {
            local = static_cast<std::uint32_t>(used.size());
            used.push_back(mesh.indices[j]);
          }
          c.local_indices.push_back(local);
        }
        for (const std::uint32_t v : used) {
          local_of[v] = kNoVertex;
          c.positions.push_back(mesh.positions[v]);
        }
        for (auto* plane : {&c.clip_x, &c.clip_y, &c.clip_w}) plane->resize(used.size());
        c.screen_x.resize(used.size());
        c.screen_y.resize(used.size());
        c.screen_q.resize(used.size());
        c.outcode.resize(used.size());
        chunks.push_back(std::move(c));
      }
    }
    for (int w = 0; w < pool.size(); ++w) tile_buffers.push_back(std::make_unique<TileBuffers>());
    tile_lists.resize(static_cast<std::size_t>(pool.size()));
    tile_ids.resize(static_cast<std::size_t>(pool.size()));
    tile_light_lists.resize(static_cast<std::size_t>(pool.size()));
  }

  // A mesh's material index into `materials`: out of range or -1 is the default, last.
  std::int32_t material_slot(std::int32_t index) const {
    const auto last = static_cast<std::int32_t>(materials.size() - 1);
    return index >= 0 && index < last ? index : last;
  }

  void transform_vertices(Chunk& chunk) const {
    const VertexTransformJob job{
        chunk.positions.data(), chunk.positions.size(), geometry,
        chunk.clip_x.data(),    chunk.clip_y.data(),    chunk.clip_w.data(),
        chunk.screen_x.data(),  chunk.screen_y.data(),  chunk.screen_q.data(),
        chunk.outcode.data()};
    detail::transform_vertices(job);
  }

  // Pixel centres in the snapped frame: p = 256 * (px, -row) + origin.
  std::int64_t origin_x() const {
    return kSubpixel / 2 - static_cast<std::int64_t>(geometry.width) * kSubpixel / 2;
  }
  std::int64_t origin_y() const {
    return static_cast<std::int64_t>(geometry.height) * kSubpixel / 2 - kSubpixel / 2;
  }

  // The pixels whose centres lie in a snapped box, clamped to the frame (x0 > x1 or y0 > y1:
  // none). A floor division by kSubpixel is an arithmetic shift, so there are no branches.
  struct PixelBox {
    std::int64_t x0, x1, y0, y1;
  };
  PixelBox pixel_box(std::int64_t min_x, std::int64_t max_x, std::int64_t min_y,
                     std::int64_t max_y) const {
    const std::int64_t ox = origin_x(), oy = origin_y();
    return {std::max<std::int64_t>(-((ox - min_x) >> kSubpixelBits), 0),  // ceil
            std::min<std::int64_t>((max_x - ox) >> kSubpixelBits, geometry.width - 1),
            std::max<std::int64_t>(-((max_y - oy) >> kSubpixelBits), 0),
            std::min<std::int64_t>((oy - min_y) >> kSubpixelBits, geometry.height - 1)};
  }

  // Whether setup_triangle draws an unclipped triangle with these corners: not degenerate,
  // front-facing unless double-sided, a pixel centre inside its box on screen. The same
  // decisions without branches, so that the loop over a chunk's triangles mispredicts once
  // for a triangle at most: four in ten of the atrium's face away, at random.
  bool drawn(const ScreenVertex (&sv)[3], bool double_sided) const {
    const std::int64_t x0 = sv[0].x, x1 = sv[1].x, x2 = sv[2].x;
    const std::int64_t y0 = sv[0].y, y1 = sv[1].y, y2 = sv[2].y;
    const std::int64_t area = (x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0);
    const PixelBox box = pixel_box(std::min(std::min(x0, x1), x2), std::max(std::max(x0, x1), x2),
                                   std::min(std::min(y0, y1), y2), std::max(std::max(y0, y1), y2));
    return (area != 0) & ((area > 0) | double_sided) & (box.x0 <= box.x1) & (box.y0 <= box.y1);
  }

  // Culls and sets up one (possibly clipped) triangle from its snapped corners and where
  // they lie on the source triangle; false when nothing is drawn.
  bool setup_triangle(const ScreenVertex (&sv)[3], const glm::vec3 (&bary)[3], const Chunk& chunk,
                      std::uint32_t source, std::int32_t material_index, SetupTriangle& t) const {
    const MaterialData& mat = materials[static_cast<std::size_t>(material_index)];
    const std::int64_t xs[3] = {sv[0].x, sv[1].x, sv[2].x};
    const std::int64_t ys[3] = {sv[0].y, sv[1].y, sv[2].y};
    const std::int64_t area = (xs[1] - xs[0]) * (ys[2] - ys[0]) - (xs[2] - xs[0]) * (ys[1] - ys[0]);
    if (area == 0) return false;
    int order[3] = {0, 1, 2};
    t.back_face = area < 0;
    if (t.back_face) {
      if (!mat.double_sided) return false;
      std::swap(order[1], order[2]);  // make it counter-clockwise
    }
    std::int64_t X[3], Y[3];
    glm::vec3 t_bary[3];  // each vertex as a barycentric point of the source triangle
    for (int i = 0; i < 3; ++i) {
      X[i] = xs[order[i]];
      Y[i] = ys[order[i]];
      t_bary[i] = bary[order[i]];
    }
    const std::int64_t origin_x = this->origin_x(), origin_y = this->origin_y();
    for (int e = 0; e < 3; ++e) {
      const int a = e, b = (e + 1) % 3;
      const std::int64_t dx = X[b] - X[a], dy = Y[b] - Y[a];
      // Top-left rule (y up, counter-clockwise): left edges run downwards, top edges leftwards.
      const bool top_left = dy < 0 || (dy == 0 && dx < 0);
      const std::int64_t A = -dy, B = dx;
      const std::int64_t C = A * (origin_x - X[a]) + B * (origin_y - Y[a]) - (top_left ? 0 : 1);
      t.a[e] = static_cast<std::int32_t>(A);
      t.b[e] = static_cast<std::int32_t>(-B);
      t.c[e] = floor_div(C, kSubpixel);
    }
    const std::int64_t min_x = std::min({X[0], X[1], X[2]}), max_x = std::max({X[0], X[1], X[2]});
    const std::int64_t min_y = std::min({Y[0], Y[1], Y[2]}), max_y = std::max({Y[0], Y[1], Y[2]});
    const PixelBox box = pixel_box(min_x, max_x, min_y, max_y);
    t.x0 = static_cast<std::int32_t>(box.x0);
    t.x1 = static_cast<std::int32_t>(box.x1);
    t.y0 = static_cast<std::int32_t>(box.y0);
    t.y1 = static_cast<std::int32_t>(box.y1);
    if (t.x0 > t.x1 || t.y0 > t.y1) return false;

    // Attribute planes over (column, row) from the snapped positions: each vertex's value
    // (mapped from the source triangle where clipping made the vertex) times its q.
    double col[3], row[3], q[3];
    for (int i = 0; i < 3; ++i) {
      col[i] = static_cast<double>(X[i] - origin_x) / kSubpixel;
      row[i] = static_cast<double>(origin_y - Y[i]) / kSubpixel;
      q[i] = sv[order[i]].q;
    }
    const PlaneBasis basis(col, row);
    t.q_plane = basis.plane(q);
    const Mesh& mesh = scene.meshes[chunk.mesh];
    const std::uint32_t* idx = &mesh.indices[3 * static_cast<std::size_t>(source)];
    const auto attribute_plane = [&](auto value_at_source) {
      double f[3];
      for (int i = 0; i < 3; ++i) {
        const glm::vec3& b = t_bary[i];
        f[i] = (b.x * value_at_source(idx[0]) + b.y * value_at_source(idx[1]) +
                b.z * value_at_source(idx[2])) *
               q[i];
      }
      return basis.plane(f);
    };
    const float flip = t.back_face ? -1.0f : 1.0f;
    t.nx_plane = attribute_plane([&](std::uint32_t k) { return flip * mesh.normals[k].x; });
    t.ny_plane = attribute_plane([&](std::uint32_t k) { return flip * mesh.normals[k].y; });
    t.nz_plane = attribute_plane([&](std::uint32_t k) { return flip * mesh.normals[k].z; });
    if (mesh.uvs.empty()) {
      t.u_plane = t.v_plane = glm::vec3(0.0f);
    } else {
      t.u_plane = attribute_plane([&](std::uint32_t k) { return mesh.uvs[k].x; });
      t.v_plane = attribute_plane([&](std::uint32_t k) { return mesh.uvs[k].y; });
    }
    t.material = material_index;
    t.alpha_mask = mat.alpha_mask;
    return true;
  }

  void setup_chunk(Chunk& chunk) {
    const Mesh& mesh = scene.meshes[chunk.mesh];
    const FrameGeometry& g = geometry;
    chunk.triangles.clear();
    const std::size_t tile_count = static_cast<std::size_t>(tiles_x) * tiles_y;
    chunk.bin_start.assign(tile_count + 1, 0);
    chunk.bin_items.clear();
    chunk.box_culled = 0;
    if (!mesh_visible[chunk.mesh]) {
      chunk.box_culled = chunk.triangle_count;
      return;
    }
    const bool far_finite = std::isfinite(g.zfar);
    const std::int32_t material_index = material_slot(mesh.material);
    const bool double_sided = materials[static_cast<std::size_t>(material_index)].double_sided;
    transform_vertices(chunk);
    const std::uint16_t* outcodes = chunk.outcode.data();
    const auto snapped = [&](std::uint32_t v) {
      return ScreenVertex{chunk.screen_x[v], chunk.screen_y[v], chunk.screen_q[v]};
    };
    static constexpr glm::vec3 kCorners[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    for (std::uint32_t k = 0; k < chunk.triangle_count; ++k) {
      if (k % kTrianglesPerCluster == 0 &&
          box_outside(chunk.clusters[k / kTrianglesPerCluster], g)) {
        chunk.box_culled += std::min(kTrianglesPerCluster, chunk.triangle_count - k);
        k += kTrianglesPerCluster - 1;  // each would be rejected one by one below
        continue;
      }
      const std::uint32_t tri = chunk.first_triangle + k;
      const std::uint32_t* corner = &chunk.local_indices[3 * static_cast<std::size_t>(k)];
      const std::uint16_t o0 = outcodes[corner[0]], o1 = outcodes[corner[1]],
                          o2 = outcodes[corner[2]];
      const std::uint16_t any = o0 | o1 | o2;
      if ((any & kNotFinite) != 0) continue;
      // Trivial rejection: all three vertices outside one side of the view volume.
      if ((o0 & o1 & o2 & kOutAny) != 0) continue;
      const bool clip_needed = (any & kClipAny) != 0;
      if (!clip_needed) {
        const ScreenVertex corners[3] = {snapped(corner[0]), snapped(corner[1]),
                                         snapped(corner[2])};
        if (!drawn(corners, double_sided)) continue;
        // drawn() has made every decision of setup_triangle's: it fills the slot.
        SetupTriangle& slot = emplace_prefetched(chunk.triangles);
        if (!setup_triangle(corners, kCorners, chunk, tri, material_index, slot))
          chunk.triangles.pop_back();
        continue;
      }
      SetupTriangle st;
      ClipVertex v[3];
      for (int i = 0; i < 3; ++i) {
        const std::uint32_t c = corner[i];
        v[i] = {chunk.clip_x[c], chunk.clip_y[c], chunk.clip_w[c],
                glm::vec3(i == 0, i == 1, i == 2)};
      }
      const auto needs = [&](auto dist) {
        return dist(v[0]) < 0 || dist(v[1]) < 0 || dist(v[2]) < 0;
      };
      const auto d_near = [&](const ClipVertex& p) { return p.w - g.znear; };
      const auto d_far = [&](const ClipVertex& p) { return g.zfar - p.w; };
      const auto d_left = [&](const ClipVertex& p) { return p.x + g.guard_x * p.w; };
      const auto d_right = [&](const ClipVertex& p) { return g.guard_x * p.w - p.x; };
      const auto d_bottom = [&](const ClipVertex& p) { return p.y + g.guard_y * p.w; };
      const auto d_top = [&](const ClipVertex& p) { return g.guard_y * p.w - p.y; };
      // Homogeneous clipping: the near plane for real, the guard band for the rest.
      ClipVertex buf_a[12], buf_b[12];
      int n = 3;
      std::copy(v, v + 3, buf_a);
      ClipVertex* cur = buf_a;
      ClipVertex* nxt = buf_b;
      const auto apply = [&](auto dist) {
        if (n == 0 || !needs(dist)) {
          // needs() looked at the original three only; recheck the polygon's own vertices.
          bool any = false;
          for (int i = 0; i < n; ++i) any = any || dist(cur[i]) < 0;
          if (!any) return;
        }
        n = clip_polygon(cur, n, nxt, dist);
        std::swap(cur, nxt);
      };
      apply(d_near);
      if (far_finite) apply(d_far);
      apply(d_left);
      apply(d_right);
      apply(d_bottom);
      apply(d_top);
      for (int i = 1; i + 1 < n; ++i) {
        const ClipVertex* piece[3] = {&cur[0], &cur[i], &cur[i + 1]};
        ScreenVertex corners[3];
        glm::vec3 bary[3];
        for (int c = 0; c < 3; ++c) {
          corners[c] = snap(piece[c]->x, piece[c]->y, piece[c]->w, g);
          bary[c] = piece[c]->bary;
        }
        if (setup_triangle(corners, bary, chunk, tri, material_index, st))
          push_prefetched(chunk.triangles, st);
      }
    }
    // Bin: every tile the bounding box touches, less those wholly outside one edge. The
    // (tile, triangle) pairs are counted per tile, then placed by a stable counting sort.
    chunk.pair_tile.clear();
    chunk.pair_triangle.clear();
    std::vector<std::uint32_t>& start = chunk.bin_start;
    for (std::uint32_t idx = 0; idx < chunk.triangles.size(); ++idx) {
      const SetupTriangle& t = chunk.triangles[idx];
      const int tx0 = t.x0 / kTileSize, tx1 = t.x1 / kTileSize;
      const int ty0 = t.y0 / kTileSize, ty1 = t.y1 / kTileSize;
      const bool single = tx0 == tx1 && ty0 == ty1;
      for (int ty = ty0; ty <= ty1; ++ty)
        for (int tx = tx0; tx <= tx1; ++tx) {
          if (!single && tile_outside(t, tx, ty)) continue;
          const auto tile = static_cast<std::uint32_t>(ty * tiles_x + tx);
          chunk.pair_tile.push_back(tile);
          chunk.pair_triangle.push_back(idx);
          ++start[tile + 1];
        }
    }
    for (std::size_t t = 1; t < start.size(); ++t) start[t] += start[t - 1];
    // start[t] walks from tile t's first slot to its end (tile t + 1's first), in pair order,
    // so each bin keeps submission order; then every entry moves up one place.
    chunk.bin_items.resize(chunk.pair_triangle.size());
    for (std::size_t k = 0; k < chunk.pair_tile.size(); ++k)
      chunk.bin_items[start[chunk.pair_tile[k]]++] = chunk.pair_triangle[k];
    for (std::size_t t = start.size() - 1; t > 0; --t) start[t] = start[t - 1];
    start[0] = 0;
  }

  // True when some edge is negative at every pixel centre of the tile (its corners suffice).
  bool tile_outside(const SetupTriangle& t, int tx, int ty) const {
    const std::int64_t x0 = static_cast<std::int64_t>(tx) * kTileSize;
    const std::int64_t y0 = static_cast<std::int64_t>(ty) * kTileSize;
    const std::int64_t x1 = std::min<std::int64_t>(x0 + kTileSize, geometry.width) - 1;
    const std::int64_t y1 = std::min<std::int64_t>(y0 + kTileSize, geometry.height) - 1;
    for (int e = 0; e < 3; ++e) {
      const std::int64_t bx = t.a[e] >= 0 ? x1 : x0;  // the corner where the edge is largest
      const std::int64_t by = t.b[e] >= 0 ? y1 : y0;
      if (t.a[e] * bx + t.b[e] * by + t.c[e] < 0) return true;
    }
    return false;
  }

  // The surface at a pixel: perspective-correct normal and uv from the attribute planes,
  // and the uv's derivatives per pixel, analytic (d(F/q) = (dF - (F/q) dq) / q).
  struct Surface {
    glm::vec3 normal;
    glm::vec2 uv, duv_dx, duv_dy;
    float depth;
  };
  static Surface surface_at(const SetupTriangle& t, int px, int row, bool want_normal) {
    const float x = static_cast<float>(px), y = static_cast<float>(row);
    const auto eval = [&](const glm::vec3& p) { return p.x * x + p.y * y + p.z; };
    Surface s;
    const float q = eval(t.q_plane);
    const float inv_q = 1.0f / q;
    s.depth = inv_q;
    if (want_normal) {
      const glm::vec3 n(eval(t.nx_plane), eval(t.ny_plane), eval(t.nz_plane));
      const float len2 = glm::dot(n, n);
      s.normal = len2 > 0.0f ? n / std::sqrt(len2) : glm::vec3(0.0f, 1.0f, 0.0f);
    } else {
      s.normal = glm::vec3(0.0f);
    }
    s.uv = glm::vec2(eval(t.u_plane), eval(t.v_plane)) * inv_q;
    s.duv_dx = (glm::vec2(t.u_plane.x, t.v_plane.x) - s.uv * t.q_plane.x) * inv_q;
    s.duv_dy = (glm::vec2(t.u_plane.y, t.v_plane.y) - s.uv * t.q_plane.y) * inv_q;
    return s;
  }

  static float footprint(const Surface& s, const MipTexture& tex) {
    const glm::vec2 size(static_cast<float>(tex.width()), static_cast<float>(tex.height()));
    const float fx = glm::length(s.duv_dx * size), fy = glm::length(s.duv_dy * size);
    const float f = std::max(fx, fy);
    return std::isfinite(f) ? f : 1.0f;
  }

  // One pixel's albedo and emissive, for the material pass's pixels that are not gathered.
  static void shade_pixel(const MaterialData& mat, TileBuffers& tile, int i) {
    Surface s;
    s.uv = {tile.uv[0][i], tile.uv[1][i]};
    s.duv_dx = {tile.duv_dx[0][i], tile.duv_dx[1][i]};
    s.duv_dy = {tile.duv_dy[0][i], tile.duv_dy[1][i]};
    const bool base_texture = mat.base_texture != nullptr;
    const glm::vec4 base = glsl::materialBaseColor(
        mat.base_color, base_texture ? 1 : 0,
        base_texture ? mat.base_texture->sample(s.uv, footprint(s, *mat.base_texture))
                     : glm::vec4(1.0f));
    // An emissive texture under a zero factor changes nothing: skip its sample.
    const bool emissive_texture =
        mat.emissive_texture != nullptr && mat.emissive != glm::vec3(0.0f);
    const glm::vec3 emissive = glsl::materialEmissive(
        mat.emissive, emissive_texture ? 1 : 0,
        emissive_texture
            ? glm::vec3(mat.emissive_texture->sample(s.uv, footprint(s, *mat.emissive_texture)))
            : glm::vec3(1.0f));
    for (int c = 0; c < 3; ++c) {
      tile.albedo[c][i] = base[c];
      tile.emissive[c][i] = emissive[c];
    }
  }

  static bool alpha_test(const void* context, const SetupTriangle& t, int px, int row) {
    const Impl& self = *static_cast<const Impl*>(context);
    const MaterialData& mat = self.materials[static_cast<std::size_t>(t.material)];
    glm::vec4 texel(1.0f);
    if (mat.base_texture != nullptr) {
      const Surface s = surface_at(t, px, row, false);
      texel = mat.base_texture->sample(s.uv, footprint(s, *mat.base_texture));
    }
    const float alpha =
        glsl::materialBaseColor(mat.base_color, mat.base_texture != nullptr ? 1 : 0, texel).a;
    return glsl::materialKeepsFragment(alpha, mat.alpha_cutoff);
  }

  // Tiled light culling: the lights whose range reaches the box around what this tile sees
  // (its view-ray frustum between the nearest and farthest depth drawn). The range window
  // is exactly zero beyond it, so culling changes no pixel.
  const std::vector<Light>& lights_reaching(const TileBuffers& tile, int x0, int y0, int w, int h,
                                            const LightPassInput& in, int worker) {
    std::vector<Light>& out = tile_light_lists[static_cast<std::size_t>(worker)];
    out.clear();
    float near, far;
    depth_range(tile, w, h, near, far);
    if (!(near <= far)) return out;  // only sky: no light is needed
    glm::vec3 lo(std::numeric_limits<float>::infinity()),
        hi(-std::numeric_limits<float>::infinity());
    for (const int cx : {x0, x0 + w})
      for (const int cy : {y0, y0 + h}) {
        const float ndc_x = 2.0f * static_cast<float>(cx) / static_cast<float>(in.width) - 1.0f;
        const float ndc_y = 1.0f - 2.0f * static_cast<float>(cy) / static_cast<float>(in.height);
        const glm::vec3 ray = in.forward + ndc_x * in.right + ndc_y * in.up;
        for (const float d : {near, far}) {
          const glm::vec3 p = in.camera_position + d * ray;
          lo = glm::min(lo, p);
          hi = glm::max(hi, p);
        }
      }
    // A little slack for rounding in the reconstructed positions.
    const glm::vec3 slack = 1e-3f * (hi - lo) + glm::vec3(1e-3f);
    lo -= slack;
    hi += slack;
    for (const Light& light : scene.lights) {
      if (light.type != LightType::Directional && light.range > 0.0f) {
        const glm::vec3 nearest = glm::clamp(light.position, lo, hi);
        const glm::vec3 d = nearest - light.position;
        if (glm::dot(d, d) > light.range * light.range) continue;
      }
      out.push_back(light);
    }
    return out;
  }

  void render_tile(int tile_index, int worker, const LightPassInput& light_in, Frame& frame,
                   double& raster_ms, double& light_ms) {
    const auto start = Clock::now();
    const int tx = tile_index % tiles_x, ty = tile_index / tiles_x;
    const int x0 = tx * kTileSize, y0 = ty * kTileSize;
    const int w = std::min(kTileSize, geometry.width - x0);
    const int h = std::min(kTileSize, geometry.height - y0);
    TileBuffers& tile = *tile_buffers[static_cast<std::size_t>(worker)];
    std::fill(std::begin(tile.depth_q), std::end(tile.depth_q), 0.0f);
    std::fill(std::begin(tile.triangle), std::end(tile.triangle), kNoTriangle);

    // This tile's triangles in submission order: chunk by chunk, each bin in order.
    auto& list = tile_lists[static_cast<std::size_t>(worker)];
    auto& ids = tile_ids[static_cast<std::size_t>(worker)];
    list.clear();
    ids.clear();
    for (std::uint32_t c = 0; c < chunks.size(); ++c)
      for (std::uint32_t i : chunks[c].bin(static_cast<std::size_t>(tile_index))) {
        list.push_back(&chunks[c].triangles[i]);
        ids.push_back(c << kChunkShift | i);
      }
    RasterTileJob job{x0,          y0,
                      w,           h,
                      list.data(), ids.data(),
                      list.size(), &Impl::alpha_test,
                      this,        materials.data()};
    raster_tile(job, tile);

    // The G-buffer from the visibility buffer: geometry per pixel here, then the material
    // pass (textures, vectorised where a run of pixels shares a material).
    const Shading shading = light_in.shading;
    const bool want_normal = shading == Shading::Lit || shading == Shading::Normal;
    const bool want_material = shading == Shading::Lit || shading == Shading::Unlit;
    const ResolveJob resolve{x0, y0, w, h, chunk_triangles.data(), want_normal};
    resolve_tile(resolve, tile);
    if (want_material) {
      shade_tile(ShadeJob{materials.data(), w, h, &Impl::shade_pixel}, tile);
    } else {
      for (int ly = 0; ly < h; ++ly)
        for (int c = 0; c < 3; ++c) {
          std::fill_n(tile.albedo[c] + ly * kTileSize, w, 0.0f);
          std::fill_n(tile.emissive[c] + ly * kTileSize, w, 0.0f);
        }
    }
    const auto lit = Clock::now();
    raster_ms += std::chrono::duration<double, std::milli>(lit - start).count();
    LightPassInput tile_in = light_in;
    if (shading == Shading::Lit)
      tile_in.lights = &lights_reaching(tile, x0, y0, w, h, light_in, worker);
    light_tile(tile_in, tile, x0, y0, w, h, frame);
    light_ms += ms_since(lit);
  }
};

Renderer::Renderer(const Scene& scene, int threads)
    : impl_(std::make_unique<Impl>(scene, threads)) {}
Renderer::~Renderer() = default;
int Renderer::threads() const {
  return impl_->pool.size();
}
const Scene& Renderer::scene() const {
  return impl_->scene;
}

void Renderer::render(const Camera& camera, const RenderSettings& settings, Frame& frame) {
  Impl& im = *impl_;
  const int width = std::clamp(settings.width, 1, kMaxFrameSize);
  const int height = std::clamp(settings.height, 1, kMaxFrameSize);
  if (frame.width() != width || frame.height() != height) frame = Frame(width, height);
  stats_ = RenderStats{};
  stats_.triangles_in = im.scene.triangle_count();

  const auto t0 = Clock::now();
  // The camera frame; the aspect always follows the image so pixels stay square.
  const glm::vec3 forward = glm::normalize(camera.forward);
  const glm::vec3 right = glm::normalize(glm::cross(forward, camera.up));
  const glm::vec3 up = glm::cross(right, forward);
  const float tan_half = std::tan(0.5f * camera.yfov);
  const float aspect = static_cast<float>(width) / static_cast<float>(height);
  FrameGeometry& g = im.geometry;
  // X = sx (x - ox) + (sx ox / F + jx) w in view coordinates (x right, w forward): the eye
  // moved by ox, the plane w = F unmoved on screen, the image moved by jx (NDC); Y alike.
  const float sx = 1.0f / (tan_half * aspect), sy = 1.0f / tan_half;
  const glm::vec2 lens = settings.lens_offset;
  const float inv_focus = settings.focus_distance > 0.0f ? 1.0f / settings.focus_distance : 0.0f;
  const float jitter_x = 2.0f * settings.jitter.x / static_cast<float>(width);
  const float jitter_y = -2.0f * settings.jitter.y / static_cast<float>(height);
  const float shear_x = sx * lens.x * inv_focus + jitter_x;
  const float shear_y = sy * lens.y * inv_focus + jitter_y;
  g.row_x = right * sx + forward * shear_x;
  g.row_y = up * sy + forward * shear_y;
  g.row_w = forward;
  g.off_x = -glm::dot(g.row_x, camera.position) - sx * lens.x;
  g.off_y = -glm::dot(g.row_y, camera.position) - sy * lens.y;
  g.off_w = -glm::dot(g.row_w, camera.position);
  g.znear = camera.znear > 0.0f ? camera.znear : 0.01f;
  g.zfar = camera.zfar > g.znear ? camera.zfar : std::numeric_limits<float>::infinity();
  g.width = width;
  g.height = height;
  // Keep a little margin inside the snapping limit so rounding never leaves the band.
  g.guard_x = (kGuardBandPixels - 16.0f) / (0.5f * static_cast<float>(width));
  g.guard_y = (kGuardBandPixels - 16.0f) / (0.5f * static_cast<float>(height));
  im.tiles_x = (width + kTileSize - 1) / kTileSize;
  im.tiles_y = (height + kTileSize - 1) / kTileSize;

  for (std::size_t m = 0; m < im.mesh_bounds.size(); ++m)
    im.mesh_visible[m] = !box_outside(im.mesh_bounds[m], g);
  im.pool.run(static_cast<int>(im.chunks.size()),
              [&](int i, int) { im.setup_chunk(im.chunks[static_cast<std::size_t>(i)]); });
  im.chunk_triangles.clear();
  for (const Chunk& c : im.chunks) {
    stats_.triangles_setup += c.triangles.size();
    stats_.triangles_box_culled += c.box_culled;
    im.chunk_triangles.push_back(c.triangles.data());
  }
  stats_.setup_ms = ms_since(t0);

  const auto t1 = Clock::now();
  LightPassInput light_in;
  // The eye, and view rays through pixel centres with unit forward component (so that
  // position = eye + depth * ray), undoing the shear and jitter above.
  light_in.camera_position = camera.position + lens.x * right + lens.y * up;
  light_in.forward = forward - right * (shear_x / sx) - up * (shear_y / sy);
  light_in.right = right * (tan_half * aspect);
  light_in.up = up * tan_half;
  light_in.width = width;
  light_in.height = height;
  light_in.shading = settings.shading;
  light_in.environment = settings.environment;
  light_in.lights = &im.scene.lights;
  const int tiles = im.tiles_x * im.tiles_y;
  std::vector<double> raster(static_cast<std::size_t>(im.pool.size()), 0.0);
  std::vector<double> light(static_cast<std::size_t>(im.pool.size()), 0.0);
  im.pool.run(tiles, [&](int i, int worker) {
    im.render_tile(i, worker, light_in, frame, raster[static_cast<std::size_t>(worker)],
                   light[static_cast<std::size_t>(worker)]);
  });
  const double tile_wall = ms_since(t1);
  // Split the tile phase's wall time in proportion to the work each stage did.
  double r = 0, l = 0;
  for (std::size_t i = 0; i < raster.size(); ++i) {
    r += raster[i];
    l += light[i];
  }
  stats_.raster_ms = r + l > 0 ? tile_wall * r / (r + l) : 0.0;
  stats_.light_ms = tile_wall - stats_.raster_ms;
  stats_.tiles = static_cast<std::size_t>(tiles);
}

}  // namespace engine
