// The layered method's module: its registry entry, tables, reference rows and CPU chain.
#include "layered.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include "method.h"

namespace postfx {
namespace {

void downsample_rows(const ConstRgbView& color, ConstImageView coc, const RgbView& half,
                     ImageView half_coc, ImageView share, int y0, int y1) {
  for (int y = y0; y < y1; ++y)
    for (int x = 0; x < half_coc.width; ++x)
      ref::layered_downsample(color, coc, half, half_coc, share, x, y);
}

void tiles_rows(ConstImageView coc, ImageView tile_min, ImageView tile_max, int y0, int y1) {
  glsl::LayeredTilesShader s{coc};
  for (int y = y0; y < y1; ++y)
    for (int x = 0; x < tile_min.width; ++x) {
      const glm::vec2 mm = s.layeredTilePixel(glm::ivec2(x, y));
      tile_min.at(x, y) = mm.x;
      tile_max.at(x, y) = mm.y;
    }
}

void dilate_rows(ConstImageView tile_min, ConstImageView tile_max, int tile_radius, ImageView reach,
                 int y0, int y1) {
  glsl::LayeredDilateShader s{tile_min, tile_max, tile_radius};
  for (int y = y0; y < y1; ++y)
    for (int x = 0; x < reach.width; ++x) reach.at(x, y) = s.layeredDilatePixel(glm::ivec2(x, y));
}

void gather_rows(const LayeredTables& t, const CocParams& lens, const ConstRgbView& half,
                 ConstImageView half_coc, ConstImageView share, ConstImageView reach,
                 const LayeredHalf& out, int y0, int y1) {
  for (int y = y0; y < y1; ++y)
    for (int x = 0; x < half_coc.width; ++x)
      ref::layered_gather(t, lens, half, half_coc, share, reach, out, x, y);
}

void highlight_rows(const LayeredTables& t, const CocParams& lens, const ConstRgbView& full,
                    const ConstRgbView& half, ConstImageView half_coc, ConstImageView share,
                    LayeredHighlights& h, int y0, int y1) {
  glsl::LayeredHighlightShader s = ref::layered_highlight_shader(t, lens, full, half, half_coc);
  for (int y = y0; y < y1; ++y) {
    std::vector<LayeredHighlight>& row = h.rows[static_cast<std::size_t>(y)];
    row.clear();
    for (int x = 0; x < half_coc.width; ++x) ref::layered_highlight(s, half_coc, share, row, x, y);
  }
}

void splat_rows(const LayeredTables& t, const CocParams& lens, ConstImageView half_coc,
                ConstImageView share, ConstImageView reach, const LayeredHighlights& h,
                const LayeredHalf& out, int y0, int y1) {
  glsl::LayeredHighlightShader s = ref::layered_splat_shader(t, lens, half_coc, share);
  for (int y = y0; y < y1; ++y)
    for (int x = 0; x < half_coc.width; ++x) ref::layered_splat(s, half_coc, reach, h, out, x, y);
}

void composite_rows(const LayeredTables& t, const ConstRgbView& color, ConstImageView coc,
                    ConstImageView reach, const ConstLayeredHalf& layers, const RgbView& out,
                    int y0, int y1) {
  for (int y = y0; y < y1; ++y)
    for (int x = 0; x < coc.width; ++x)
      ref::layered_composite(t, color, coc, reach, layers, out, x, y);
}

// The unit disc's sample points: the centre, then `rings` rings, ring k at radius k / rings
// with 8k points, odd rings turned half a step so no two rings line up.
void disc_points(int rings, std::vector<float>& xs, std::vector<float>& ys) {
  xs = {0.0f};
  ys = {0.0f};
  for (int k = 1; k <= rings; ++k) {
    const int n = 8 * k;
    const double r = static_cast<double>(k) / rings;
    for (int j = 0; j < n; ++j) {
      const double a = 2.0 * 3.14159265358979323846 * (j + 0.5 * (k & 1)) / n;
      xs.push_back(static_cast<float>(r * std::cos(a)));
      ys.push_back(static_cast<float>(r * std::sin(a)));
    }
  }
}

// Far more highlights than a frame of lamps has: past this, the rest stay in the gather.
constexpr std::size_t kMaxHighlights = 1 << 14;

MethodInfo info() {
  MethodInfo m;
  m.name = "layered";
  m.summary =
      "occlusion-aware layers: CoC tiles, a near layer with coverage and a far layer without "
      "halos at quarter res, slight blur at full res, in-focus tiles copied";
  m.params = {
      {"rings", ParamKind::Integer, 2, 8, 4,
       "rings of the quarter-res gather, 1 + 4N(N+1) samples (49 at 3, 81 at 4)"},
      {"lens-inversion", ParamKind::Switch, 0, 1, 0,
       "discs before the focus plane turned 180 degrees against those behind it, as a thin "
       "lens images them (shows with an odd blade count); off: every disc upright, as a far one"},
  };
  m.params.push_back({"cat-eye", ParamKind::Integer, 0, 90, 0,
                      "optical vignetting, percent: discs towards the corners cut by the barrel's "
                      "circle, offset by this much of the aperture at the corners (0: off; dof "
                      "truth models no barrel)"});
  m.shapes_aperture = true;
  const char* tiers[] = {"low", "medium", "high"};
  int i = 0;
  for (int n : {3, 4, 5})
    m.presets.push_back({"layered" + std::to_string(n), tiers[i++], {{"rings", n}}});
  return m;
}

std::string validate(const MethodParams&) {
  return {};  // the ranges are all there is (checked by validate())
}

class LayeredChain final : public MethodChain {
 public:
  LayeredChain(const MethodParams& params, std::int64_t target)
      : tables_(make_layered_tables(params)),
        kernels_(target == 0 ? &layered_reference_kernels() : layered_simd_kernels(target)) {}

  void prepare(const HalfRes& half) override {
    const int hw = half.color.width(), hh = half.color.height();
    const int tw = (hw + kLayeredTileHalf - 1) / kLayeredTileHalf;
    const int th = (hh + kLayeredTileHalf - 1) / kLayeredTileHalf;
    highlights_.rows.resize(static_cast<std::size_t>(hh));
    if (near_.width() != hw || near_.height() != hh) {
      tile_min_ = Plane(tw, th);
      tile_max_ = Plane(tw, th);
      reach_ = Plane(tw, th);
      near_ = RgbImage(hw, hh);
      near_alpha_ = Plane(hw, hh);
      near_coc_ = Plane(hw, hh);
      far_ = RgbImage(hw, hh);
      share_ = Plane(hw, hh);
    }
    const LayeredHalf layers{near_.view(), near_alpha_.view(), near_coc_.view(), far_.view()};
    const ConstLayeredHalf read{near_.view(), near_alpha_.view(), far_.view(), half.coc};
    const int full_rows = half.full_coc.height;
    passes_ = {
        {"downsample",
         [this, half](int y0, int y1) {
           kernels_->downsample(half.frame->color, half.full_coc, half.color, half.coc,
                                share_.view(), y0, y1);
         },
         hh},
        {"highlights",
         [this, half](int y0, int y1) {
           kernels_->highlights(tables_, *half.coc_params, half.frame->color, half.color, half.coc,
                                share_.view(), highlights_, y0, y1);
         },
         hh},
        {"tiles",
         [this, half](int y0, int y1) {
           kernels_->tiles(half.full_coc, tile_min_.view(), tile_max_.view(), y0, y1);
         },
         th},
        {"dilate",
         [this, half](int y0, int y1) {
           kernels_->dilate(tile_min_.view(), tile_max_.view(),
                            layered_tile_radius(half.coc_params->u_maxCocPx), reach_.view(), y0,
                            y1);
         },
         th},
        {"bin",
         [this, half, tw, th](int, int) {
           bin_layered_highlights(highlights_, half.color, tw, th);
           build_splat_totals(highlights_, tables_, *half.coc_params);
         },
         1},
        {"gather",
         [this, half, layers](int y0, int y1) {
           kernels_->gather(tables_, *half.coc_params, half.color, half.coc, share_.view(),
                            reach_.view(), layers, y0, y1);
         },
         hh},
        {"splat",
         [this, half, layers](int y0, int y1) {
           kernels_->splat(tables_, *half.coc_params, half.coc, share_.view(), reach_.view(),
                           highlights_, layers, y0, y1);
         },
         hh},
        {"composite",
         [this, half, read](int y0, int y1) {
           kernels_->composite(tables_, half.frame->color, half.full_coc, reach_.view(), read,
                               half.frame->out, y0, y1);
         },
         full_rows},
    };
  }
  const std::vector<MethodPass>& passes() const override { return passes_; }
  ConstRgbView blurred() const override { return far_.view(); }
  std::size_t working_bytes() const override {
    return tile_min_.bytes() + tile_max_.bytes() + reach_.bytes() + near_.bytes() +
           near_alpha_.bytes() + near_coc_.bytes() + far_.bytes() + share_.bytes();
  }

 private:
  LayeredTables tables_;
  const LayeredKernels* kernels_;
  Plane tile_min_, tile_max_, reach_;
  RgbImage near_, far_;
  Plane near_alpha_, near_coc_, share_;
  LayeredHighlights highlights_;
  std::vector<MethodPass> passes_;
};

}  // namespace

LayeredTables make_layered_tables(const MethodParams& params) {
  const MethodInfo& m = *find_method("layered");
  LayeredTables t;
  t.rings = static_cast<int>(param_value(m, params, "rings"));
  disc_points(t.rings, t.ring_x, t.ring_y);
  t.lens_inversion = static_cast<int>(param_value(m, params, "lens-inversion"));
  t.cat_eye = static_cast<float>(param_value(m, params, "cat-eye") / 100.0);
  return t;
}

namespace {
// Texels a highlight's disc reaches either side of its texel: its splat's cover is 0 beyond
// ceil(radius + 1) (half a texel of ramp, half of offset), as layeredHighlightTotal's loop bound.
int splat_extent(const LayeredHighlight& l) {
  return static_cast<int>(std::ceil(std::abs(l.coc) * 0.25f + 1.0f));
}
}  // namespace

void bin_layered_highlights(LayeredHighlights& h, const RgbView& half, int tiles_x, int tiles_y) {
  h.all.clear();
  for (const std::vector<LayeredHighlight>& row : h.rows)
    for (const LayeredHighlight& l : row) {
      if (h.all.size() == kMaxHighlights) break;
      h.all.push_back(l);
    }
  // The excess leaves the texel: the gather draws what stays, the splat the rest.
  for (const LayeredHighlight& l : h.all) {
    half.c[0].at(l.x, l.y) -= l.r;
    half.c[1].at(l.x, l.y) -= l.g;
    half.c[2].at(l.x, l.y) -= l.b;
  }
  // Each highlight into every tile its disc's square reaches (the splat's cover is 0 beyond
  // ceil(radius + 0.5) texels), counted first, then placed, in highlight order.
  const std::size_t tiles = static_cast<std::size_t>(tiles_x) * tiles_y;
  h.tile_first.assign(tiles + 1, 0);
  auto for_tiles = [&](const LayeredHighlight& l, auto&& f) {
    const int extent = splat_extent(l);
    const int tx0 = std::max(l.x - extent, 0) / kLayeredTileHalf;
    const int tx1 = std::min((l.x + extent) / kLayeredTileHalf, tiles_x - 1);
    const int ty0 = std::max(l.y - extent, 0) / kLayeredTileHalf;
    const int ty1 = std::min((l.y + extent) / kLayeredTileHalf, tiles_y - 1);
    for (int ty = ty0; ty <= ty1; ++ty)
      for (int tx = tx0; tx <= tx1; ++tx) f(static_cast<std::size_t>(ty) * tiles_x + tx);
  };
  for (const LayeredHighlight& l : h.all)
    for_tiles(l, [&](std::size_t t) { ++h.tile_first[t + 1]; });
  for (std::size_t t = 0; t < tiles; ++t) h.tile_first[t + 1] += h.tile_first[t];
  h.items.assign(static_cast<std::size_t>(h.tile_first[tiles]), 0);
  std::vector<int> next(h.tile_first.begin(), h.tile_first.end() - 1);
  for (std::size_t i = 0; i < h.all.size(); ++i)
    for_tiles(h.all[i], [&](std::size_t t) {
      h.items[static_cast<std::size_t>(next[t]++)] = static_cast<int>(i);
    });
}

void build_splat_totals(LayeredHighlights& h, const LayeredTables& t, const CocParams& lens) {
  if (t.cat_eye != 0.0f) return;  // every total summed where it was found
  int e = 0;                      // the most texels a disc reaches either side of its texel
  for (const LayeredHighlight& l : h.all) e = std::max(e, splat_extent(l));
  glsl::LayeredHighlightShader s{lens, {}, {}, {}, {}, t.lens_inversion, t.cat_eye};
  // layeredHighlightTotal(radius) sums clamp(radius - d + 0.5, 0, 1) over the offsets of its
  // disc's square: 1 for every d <= radius - 0.5, radius + 0.5 - d up to radius + 0.5. Offsets
  // beyond the square have d > radius + 0.5 (the aperture lies inside its circle), so over the
  // distances of every offset the frame's discs reach, sorted with prefix sums, it is two
  // binary searches a highlight instead of a sum over (2 radius + 2)^2 offsets (the same
  // terms, added in another order).
  for (int turned = 0; turned < 2; ++turned) {
    if (turned == 1 && t.lens_inversion == 0) continue;  // no disc is turned
    std::vector<float>& sorted = h.sorted_distance;
    sorted.clear();
    for (int dy = -e; dy <= e; ++dy)
      for (int dx = -e; dx <= e; ++dx)
        sorted.push_back(
            s.apertureDistance(glm::vec2(static_cast<float>(dx), static_cast<float>(dy)),
                               turned == 1, glm::vec2(0.0f)));
    std::sort(sorted.begin(), sorted.end());
    std::vector<double>& prefix = h.distance_prefix;
    prefix.assign(sorted.size() + 1, 0.0);
    for (std::size_t i = 0; i < sorted.size(); ++i) prefix[i + 1] = prefix[i] + sorted[i];
    for (LayeredHighlight& l : h.all) {
      if ((t.lens_inversion != 0 && l.coc < 0.0f) != (turned == 1)) continue;
      const float radius = std::abs(l.coc) * 0.25f;
      if (radius < s.kLayeredOffsetTotalRadius) continue;  // summed at its offset already
      // Full cover where radius - d + 0.5 >= 1, none where it is <= 0, as the shader rounds.
      const auto full = std::partition_point(sorted.begin(), sorted.end(),
                                             [&](float d) { return radius - d + 0.5f >= 1.0f; });
      const auto none = std::partition_point(full, sorted.end(),
                                             [&](float d) { return radius - d + 0.5f > 0.0f; });
      const auto i0 = static_cast<std::size_t>(full - sorted.begin());
      const auto i1 = static_cast<std::size_t>(none - sorted.begin());
      const double partial = static_cast<double>(i1 - i0) * (static_cast<double>(radius) + 0.5) -
                             (prefix[i1] - prefix[i0]);
      l.total = static_cast<float>(static_cast<double>(i0) + partial);
    }
  }
}

int layered_tile_radius(float max_coc_px) {
  // A tile dx tiles away is dx - 1 tiles apart: a blur of radius r reaches r / tile + 1 tiles.
  return std::min(static_cast<int>(0.5f * max_coc_px / (2 * kLayeredTileHalf)) + 1, 16);
}

const LayeredKernels& layered_reference_kernels() {
  static const LayeredKernels table{downsample_rows, tiles_rows, dilate_rows,   gather_rows,
                                    highlight_rows,  splat_rows, composite_rows};
  return table;
}

const MethodModule& layered_module() {
  static const MethodModule m{
      info(),
      {"downsample", "highlights", "tiles", "dilate", "bin", "gather", "splat", "composite"},
      true,
      true,
      validate,
      make_chain_of<LayeredChain>};
  return m;
}

}  // namespace postfx
