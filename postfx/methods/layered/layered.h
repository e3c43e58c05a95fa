// Layered depth of field: CoC tiles (min and max per 16 full-res pixels, dilated by the blur
// that reaches them), a near layer with coverage and a far layer without halos gathered at
// quarter resolution, and a composite that lays the near layer over the sharp frame, a
// full-resolution gather where the blur is slight, or the far layer. In-focus tiles are
// copied. The per-pixel math is layered_*.glsl.
#pragma once

#include <cstdint>
#include <vector>

#include "passes.h"

namespace postfx {

inline constexpr int kLayeredTileHalf = 8;  // quarter-res pixels per tile side

// The sample patterns as plain arrays (unit disc, the centre first, then rings of 8k points
// at radius k / rings), which the GL path uploads as they are.
struct LayeredTables {
  int rings = 0;
  std::vector<float> ring_x, ring_y;  // the quarter-res gather's larger discs
  int lens_inversion = 0;  // 1: discs before the focus plane turned, as a thin lens images them
  float cat_eye = 0.0f;    // the barrel's clip at the frame's corners (layered_cateye.glsl)
};
LayeredTables make_layered_tables(const MethodParams& params);
// Tiles searched either side when dilating, enough for the largest CoC the clamp allows.
int layered_tile_radius(float max_coc_px);

// A highlight (layered_highlights.glsl): its texel, the excess light it gives up, its CoC, the
// share of its block it stands for, its disc's total cover and its place within its texel.
struct LayeredHighlight {
  int x, y;
  float r, g, b;
  float coc, share, total;
  float offset_x, offset_y;
};
// The frame's highlights: per quarter-res row as the highlights pass finds them, then all of
// them in row order, and each tile's list of those whose disc reaches it (tile_first[t] ..
// tile_first[t + 1] in items).
struct LayeredHighlights {
  std::vector<std::vector<LayeredHighlight>> rows;
  std::vector<LayeredHighlight> all;
  std::vector<int> tile_first, items;
  // build_splat_totals's scratch, kept from frame to frame.
  std::vector<float> sorted_distance;
  std::vector<double> distance_prefix;
};
// Without the cat-eye, the total of each highlight of h.all whose total keeps its texel's
// lattice (layeredHighlightTotal's sum, from the aperture distances of every offset the
// frame's discs reach, sorted). With the cat-eye every total is summed where it is found.
void build_splat_totals(LayeredHighlights& h, const LayeredTables& t, const CocParams& lens);
// Gathers the rows' highlights into `all`, takes their excess out of the quarter-res colour and
// bins them by tile (tiles_x x tiles_y tiles of kLayeredTileHalf texels). Serial and cheap:
// highlights are few.
void bin_layered_highlights(LayeredHighlights& h, const RgbView& half, int tiles_x, int tiles_y);

// The quarter-res layers: near rgb (premultiplied), coverage and CoC, far rgb.
struct LayeredHalf {
  RgbView near_rgb;
  ImageView near_alpha;
  ImageView near_coc;  // LayeredLayers::nearCoc, for the splat's occlusion
  RgbView far_rgb;
};
struct ConstLayeredHalf {
  ConstRgbView near_rgb;
  ConstImageView near_alpha;
  ConstRgbView far_rgb;
  ConstImageView half_coc;  // the downsample's, for the far layer's upsampling
};

struct LayeredKernels {
  // Per quarter-res row: the blocks' foreground colour and CoC, and the share it covers.
  void (*downsample)(const ConstRgbView& color, ConstImageView coc, const RgbView& half,
                     ImageView half_coc, ImageView share, int y0, int y1);
  // Per tile row: min and max signed CoC of each tile.
  void (*tiles)(ConstImageView coc, ImageView tile_min, ImageView tile_max, int y0, int y1);
  void (*dilate)(ConstImageView tile_min, ConstImageView tile_max, int tile_radius, ImageView reach,
                 int y0, int y1);
  void (*gather)(const LayeredTables& t, const CocParams& lens, const ConstRgbView& half,
                 ConstImageView half_coc, ConstImageView share, ConstImageView reach,
                 const LayeredHalf& out, int y0, int y1);
  // Per quarter-res row: the row's highlights into h.rows[y].
  // (full: the full-res colour, for each highlight's place within its texel.)
  void (*highlights)(const LayeredTables& t, const CocParams& lens, const ConstRgbView& full,
                     const ConstRgbView& half, ConstImageView half_coc, ConstImageView share,
                     LayeredHighlights& h, int y0, int y1);
  // Per quarter-res row: each pixel's highlights added to the near or the far layer (a far one
  // where the near layer covers the pixel to the near layer, as much as it sees past it).
  // Pixels of in-focus tiles (reach under a quarter pixel) take none, as the gather gives them
  // their own colour.
  void (*splat)(const LayeredTables& t, const CocParams& lens, ConstImageView half_coc,
                ConstImageView share, ConstImageView reach, const LayeredHighlights& h,
                const LayeredHalf& out, int y0, int y1);
  void (*composite)(const LayeredTables& t, const ConstRgbView& color, ConstImageView coc,
                    ConstImageView reach, const ConstLayeredHalf& layers, const RgbView& out,
                    int y0, int y1);
};
const LayeredKernels& layered_reference_kernels();
const LayeredKernels* layered_simd_kernels(std::int64_t hwy_target);

namespace glsl {
namespace {
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#include "layered_common.glsl"

struct LayeredDownsampleShader {
  ConstRgbView color;
  ConstImageView coc;
  ivec2 fullSize() const { return ivec2(coc.width, coc.height); }
  vec4 fullColorCoc(ivec2 p) const { return rgb_coc_at(color, coc, p); }
#include "layered_downsample.glsl"
};

struct LayeredTilesShader {
  ConstImageView coc;
  ivec2 fullSize() const { return ivec2(coc.width, coc.height); }
  float fullCoc(ivec2 p) const { return coc.at(p.x, p.y); }
#include "layered_tiles.glsl"
};

struct LayeredDilateShader {
  ConstImageView tile_min, tile_max;
  int u_tileRadius;
  ivec2 tileCount() const { return ivec2(tile_min.width, tile_min.height); }
  vec2 tileMinMax(ivec2 t) const { return vec2(tile_min.at(t.x, t.y), tile_max.at(t.x, t.y)); }
#include "layered_dilate.glsl"
};

struct LayeredGatherShader : CocParams {  // the aperture's members, for aperture.glsl
  const LayeredTables& tables;
  ConstRgbView in;
  ConstImageView coc;
  ConstImageView share;
  ConstImageView reach;
  int u_rings, u_ringCount, u_lensInversion;
  float u_catEye;
  ivec2 halfSize() const { return ivec2(coc.width, coc.height); }
  vec4 halfTexel(ivec2 p) const { return rgb_coc_at(in, coc, p); }
  float halfShare(ivec2 p) const { return share.at(p.x, p.y); }
  float pixelReach(ivec2 p) const {
    return reach.at(p.x / kLayeredTileHalf, p.y / kLayeredTileHalf);
  }
  vec2 ringPoint(int i) const {
    return vec2(tables.ring_x[static_cast<std::size_t>(i)],
                tables.ring_y[static_cast<std::size_t>(i)]);
  }
// (member functions: the order of these three does not matter)
#include "layered_cateye.glsl"
#include "layered_gather.glsl"
#include "shaders/aperture.glsl"
};

// The highlights' functions: the excess (from the quarter-res texels), the splat's weights and
// the near layer's occlusion of them.
struct LayeredHighlightShader : CocParams {
  ConstRgbView in;
  ConstImageView coc;
  ConstImageView share;
  ConstRgbView full;
  int u_lensInversion;
  float u_catEye;
  ivec2 fullSize() const { return ivec2(full.width(), full.height()); }
  vec3 fullColor(ivec2 p) const { return rgb_at(full, p); }
  ivec2 halfSize() const { return ivec2(coc.width, coc.height); }
  vec4 halfTexel(ivec2 p) const { return rgb_coc_at(in, coc, p); }
  float halfCocAt(ivec2 p) const { return coc.at(p.x, p.y); }
  float halfShare(ivec2 p) const { return share.at(p.x, p.y); }
#include "layered_cateye.glsl"
#include "layered_highlight_offset.glsl"
#include "layered_highlights.glsl"
#include "layered_occlusion.glsl"
#include "shaders/aperture.glsl"
};

struct LayeredCompositeShader {
  const LayeredTables& tables;
  ConstRgbView color;
  ConstImageView coc;
  ConstImageView reach;
  ConstLayeredHalf layers;
  ivec2 fullSize() const { return ivec2(coc.width, coc.height); }
  float fullCoc(ivec2 p) const { return coc.at(p.x, p.y); }
  vec3 sharpColor(ivec2 p) const { return rgb_at(color, p); }
  float pixelReach(ivec2 p) const {
    return reach.at(p.x / (2 * kLayeredTileHalf), p.y / (2 * kLayeredTileHalf));
  }
  ivec2 halfSize() const { return ivec2(layers.near_alpha.width, layers.near_alpha.height); }
  vec4 nearTexel(ivec2 p) const {
    return vec4(rgb_at(layers.near_rgb, p), layers.near_alpha.at(p.x, p.y));
  }
  vec3 farTexel(ivec2 p) const { return rgb_at(layers.far_rgb, p); }
  float halfCoc(ivec2 p) const { return layers.half_coc.at(p.x, p.y); }
#include "layered_composite.glsl"
};
#pragma GCC diagnostic pop
}  // namespace
}  // namespace glsl

namespace ref {
inline void layered_downsample(const ConstRgbView& color, ConstImageView coc, const RgbView& half,
                               ImageView half_coc, ImageView share, int x, int y) {
  glsl::LayeredDownsampleShader s{color, coc};
  const glsl::LayeredTexel t = s.layeredDownsamplePixel(glm::ivec2(x, y));
  glsl::store_rgb(half, {x, y}, glm::vec3(t.colorCoc));
  half_coc.at(x, y) = t.colorCoc.w;
  share.at(x, y) = t.share;
}

inline glsl::LayeredGatherShader layered_gather_shader(const LayeredTables& t,
                                                       const CocParams& lens,
                                                       const ConstRgbView& half,
                                                       ConstImageView half_coc,
                                                       ConstImageView share, ConstImageView reach) {
  return {lens,
          t,
          half,
          half_coc,
          share,
          reach,
          t.rings,
          static_cast<int>(t.ring_x.size()),
          t.lens_inversion,
          t.cat_eye};
}

inline void layered_gather(const LayeredTables& t, const CocParams& lens, const ConstRgbView& half,
                           ConstImageView half_coc, ConstImageView share, ConstImageView reach,
                           const LayeredHalf& out, int x, int y) {
  glsl::LayeredGatherShader s = layered_gather_shader(t, lens, half, half_coc, share, reach);
  const glsl::LayeredLayers l = s.layeredGatherPixel(glm::ivec2(x, y));
  glsl::store_rgb(out.near_rgb, {x, y}, glm::vec3(l.nearLayer));
  out.near_alpha.at(x, y) = l.nearLayer.w;
  out.near_coc.at(x, y) = l.nearCoc;
  glsl::store_rgb(out.far_rgb, {x, y}, glm::vec3(l.farLayer));
}

inline glsl::LayeredHighlightShader layered_highlight_shader(const LayeredTables& t,
                                                             const CocParams& lens,
                                                             const ConstRgbView& full,
                                                             const ConstRgbView& half,
                                                             ConstImageView half_coc) {
  return {lens, half, half_coc, {}, full, t.lens_inversion, t.cat_eye};
}

// Texel (x, y) onto `row` when it is a highlight (layered_highlights.glsl).
inline void layered_highlight(glsl::LayeredHighlightShader& s, ConstImageView half_coc,
                              ConstImageView share, std::vector<LayeredHighlight>& row, int x,
                              int y) {
  const glm::vec3 e = s.layeredHighlightExcess(glm::ivec2(x, y));
  if (e == glm::vec3(0.0f)) return;
  const float coc = half_coc.at(x, y);
  const glm::vec2 offset = s.layeredHighlightOffset(glm::ivec2(x, y));
  // Without the cat-eye a large disc's total depends on its radius alone: build_splat_totals
  // then finds it in its sorted distances, far cheaper than this sum over the disc's square.
  const bool lattice = std::abs(coc) * 0.25f >= s.kLayeredOffsetTotalRadius;
  const float total = s.u_catEye != 0.0f || !lattice
                          ? s.layeredHighlightTotal(glm::ivec2(x, y), coc, offset)
                          : 0.0f;
  row.push_back({x, y, e.x, e.y, e.z, coc, share.at(x, y), total, offset.x, offset.y});
}

inline glsl::LayeredHighlightShader layered_splat_shader(const LayeredTables& t,
                                                         const CocParams& lens,
                                                         ConstImageView half_coc,
                                                         ConstImageView share) {
  return {lens, {}, half_coc, share, {}, t.lens_inversion, t.cat_eye};
}

// One quarter-res pixel's highlights, added to the near or the far layer. A far highlight at a
// pixel the near layer covers goes to the near layer, times what it sees past it: the near
// layer's opacity, which dims the far layer under it, would dim it where its ray is open too.
// Pixels of in-focus tiles (reach under a quarter pixel) take none, as the gather gives them
// their own colour.
inline void layered_splat(glsl::LayeredHighlightShader& s, ConstImageView half_coc,
                          ConstImageView reach, const LayeredHighlights& h, const LayeredHalf& out,
                          int x, int y) {
  const int tiles_x = (half_coc.width + kLayeredTileHalf - 1) / kLayeredTileHalf;
  const int tile = (y / kLayeredTileHalf) * tiles_x + x / kLayeredTileHalf;
  const int first = h.tile_first[static_cast<std::size_t>(tile)];
  const int last = h.tile_first[static_cast<std::size_t>(tile) + 1];
  if (first == last || 0.5f * reach.at(x / kLayeredTileHalf, y / kLayeredTileHalf) < 0.25f) return;
  const float centre = half_coc.at(x, y);
  const bool covered = out.near_alpha.at(x, y) > 0.0f;
  glm::vec3 near_add(0.0f), far_add(0.0f);
  for (int k = first; k < last; ++k) {
    const LayeredHighlight& l =
        h.all[static_cast<std::size_t>(h.items[static_cast<std::size_t>(k)])];
    const float w =
        s.layeredSplatWeight(glm::ivec2(x, y), centre, glm::ivec2(l.x, l.y),
                             glm::vec2(l.offset_x, l.offset_y), l.coc, l.share, l.total);
    if (l.coc <= -glsl::kLayeredNearMinCoc) {
      near_add += w * glm::vec3(l.r, l.g, l.b);
    } else if (covered) {
      if (w == 0.0f) continue;  // out of its disc: no need to trace its ray
      const float seen = w * s.layeredHighlightVisibility(glm::ivec2(x, y), glm::ivec2(l.x, l.y),
                                                          l.coc, out.near_coc.at(x, y));
      near_add += seen * glm::vec3(l.r, l.g, l.b);
    } else {
      far_add += w * glm::vec3(l.r, l.g, l.b);
    }
  }
  for (int ch = 0; ch < 3; ++ch) {
    out.near_rgb.c[ch].at(x, y) += near_add[ch];
    out.far_rgb.c[ch].at(x, y) += far_add[ch];
  }
}

inline void layered_composite(const LayeredTables& t, const ConstRgbView& color, ConstImageView coc,
                              ConstImageView reach, const ConstLayeredHalf& layers,
                              const RgbView& out, int x, int y) {
  glsl::LayeredCompositeShader s{t, color, coc, reach, layers};
  glsl::store_rgb(out, {x, y}, s.layeredCompositePixel(glm::ivec2(x, y)));
}
}  // namespace ref

}  // namespace postfx
