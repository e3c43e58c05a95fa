// The per-tile kernels, vectorised across pixels with Highway and compiled once per target:
// coverage and depth tests (8 pixels a step on AVX2) and the deferred light pass.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "raster_simd.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/highway.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "raster.h"

HWY_BEFORE_NAMESPACE();
namespace engine::detail {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

using DF = hn::ScalableTag<float>;
using DI = hn::RebindToSigned<DF>;
using DU = hn::RebindToUnsigned<DF>;
using VF = hn::Vec<DF>;
using VI = hn::Vec<DI>;

// 1/sqrt(x): the hardware estimate and one Newton step (relative error ~1e-7), several
// times cheaper than a square root and a division.
HWY_INLINE VF InvSqrt(VF x) {
  const DF df;
  const VF r = hn::ApproximateReciprocalSqrt(x);
  const VF half_x = hn::Mul(x, hn::Set(df, 0.5f));
  return hn::Mul(r, hn::NegMulAdd(half_x, hn::Mul(r, r), hn::Set(df, 1.5f)));
}

HWY_INLINE VF Dot3(VF ax, VF ay, VF az, VF bx, VF by, VF bz) {
  return hn::MulAdd(ax, bx, hn::MulAdd(ay, by, hn::Mul(az, bz)));
}

// The edge value at a tile-local start point, clamped: beyond +-2^29 the sign cannot change
// within one tile (the variation there stays below 2^29), so the clamp keeps every test's
// outcome and lets the steps run in int32.
HWY_INLINE std::int32_t TileEdge(std::int64_t value) {
  constexpr std::int64_t kLimit = std::int64_t{1} << 29;
  return static_cast<std::int32_t>(std::clamp(value, -kLimit, kLimit));
}

// log2 as texture.h's fast_log2: the exponent plus a quadratic on the mantissa.
HWY_INLINE VF FastLog2(VF v) {
  const DF df;
  const DI di;
  const VI bits = hn::BitCast(di, v);
  const VF exponent = hn::ConvertTo(
      df, hn::Sub(hn::And(hn::ShiftRight<23>(bits), hn::Set(di, 255)), hn::Set(di, 127)));
  const VF m =
      hn::BitCast(df, hn::Or(hn::And(bits, hn::Set(di, 0x007FFFFF)), hn::Set(di, 0x3F800000)));
  const VF poly = hn::MulAdd(hn::MulAdd(hn::Set(df, -0.34267148f), m, hn::Set(df, 2.02801444f)), m,
                             hn::Set(df, -1.68534296f));
  return hn::Add(exponent, poly);
}

// A texture lookup: colour, or (for the cut-out test) alpha only, the rest zero.
struct Rgba {
  VF r, g, b, a;
};

// A per-level value for each lane: a broadcast where every lane reads the same level (the
// usual case), else a permute of the table's entries a vector at a time (a gather would cost
// as much from this tiny table as from anywhere). Tables hold kLevelTableSize entries.
HWY_INLINE VI LevelValue(const std::int32_t* table, int levels, VI level, bool uniform, int first) {
  const DI di;
  if (uniform) return hn::Set(di, table[first]);
  const int lanes = static_cast<int>(hn::Lanes(di));
  if (lanes > MipTexture::kLevelTableSize) return hn::GatherIndex(di, table, level);
  const auto within = hn::IndicesFromVec(di, hn::And(level, hn::Set(di, lanes - 1)));
  VI out = hn::TableLookupLanes(hn::LoadU(di, table), within);
  for (int c = lanes; c < levels; c += lanes)
    out = hn::IfThenElse(hn::Gt(level, hn::Set(di, c - 1)),
                         hn::TableLookupLanes(hn::LoadU(di, table + c), within), out);
  return out;
}

// texture.h's decode_colour for vectors: one colour word a lane to linear red, green, blue.
HWY_INLINE void ColourWord(VI word, VF& r, VF& g, VF& b) {
  const DF df;
  const DI di;
  const DU du;
  const VI mask11 = hn::Set(di, 2047);
  const VF to11 = hn::Set(df, 1.0f / texture_detail::kColour11);
  const VF to10 = hn::Set(df, 1.0f / texture_detail::kColour10);
  r = hn::Mul(hn::ConvertTo(df, hn::And(word, mask11)), to11);
  g = hn::Mul(hn::ConvertTo(df, hn::And(hn::ShiftRight<11>(word), mask11)), to11);
  b = hn::Mul(hn::ConvertTo(df, hn::BitCast(di, hn::ShiftRight<22>(hn::BitCast(du, word)))), to10);
  r = hn::Mul(r, r);
  g = hn::Mul(g, g);
  b = hn::Mul(b, b);
}

// One level's bilinear lookup, per lane its own level; repeat wrap on power-of-two sizes,
// so masking keeps every index inside its level whatever the coordinates.
HWY_INLINE Rgba BilinearGather(const MipTexture::GatherView& tv, VI level, VF u, VF v,
                               bool alpha_only) {
  const DF df;
  const DI di;
  const int first = hn::GetLane(level);
  const bool uniform = hn::AllTrue(di, hn::Eq(level, hn::Set(di, first)));
  const VI w = LevelValue(tv.level_width, tv.levels, level, uniform, first);
  const VI h = LevelValue(tv.level_height, tv.levels, level, uniform, first);
  const VI offset = LevelValue(tv.level_offset, tv.levels, level, uniform, first);
  const VF fx = hn::Sub(hn::Mul(u, hn::ConvertTo(df, w)), hn::Set(df, 0.5f));
  const VF fy = hn::Sub(hn::Mul(v, hn::ConvertTo(df, h)), hn::Set(df, 0.5f));
  const VF flx = hn::Floor(fx), fly = hn::Floor(fy);
  const VF tx = hn::Sub(fx, flx), ty = hn::Sub(fy, fly);
  const VI ix = hn::ConvertTo(di, flx), iy = hn::ConvertTo(di, fly);
  const VI block_row = LevelValue(tv.level_block_row, tv.levels, level, uniform, first);
  const VI one = hn::Set(di, 1), three = hn::Set(di, 3);
  const VI mx = hn::Sub(w, one), my = hn::Sub(h, one);
  // texture.h's blocked_index, split into its row and column parts.
  const auto column = [&](VI x) {
    return hn::Or(hn::ShiftLeft<4>(hn::ShiftRight<2>(x)), hn::And(x, three));
  };
  const auto row = [&](VI y) {
    return hn::Add(offset, hn::Add(hn::Mul(hn::ShiftRight<2>(y), block_row),
                                   hn::ShiftLeft<2>(hn::And(y, three))));
  };
  const VI x0 = column(hn::And(ix, mx)), x1 = column(hn::And(hn::Add(ix, one), mx));
  const VI row0 = row(hn::And(iy, my)), row1 = row(hn::And(hn::Add(iy, one), my));
  const VI t00 = hn::Add(row0, x0), t01 = hn::Add(row0, x1);
  const VI t10 = hn::Add(row1, x0), t11 = hn::Add(row1, x1);
  const auto lerp2 = [&](VF a00, VF a01, VF a10, VF a11) {
    const VF top = hn::MulAdd(tx, hn::Sub(a01, a00), a00);
    const VF bottom = hn::MulAdd(tx, hn::Sub(a11, a10), a10);
    return hn::MulAdd(ty, hn::Sub(bottom, top), top);
  };
  const VI taps[4] = {t00, t01, t10, t11};
  if (alpha_only) {
    // The cut-out test needs alpha only, from its own array.
    const VF scale = hn::Set(df, texture_detail::kUnorm16);
    VF a[4];
    for (int j = 0; j < 4; ++j)
      a[j] = hn::Mul(hn::ConvertTo(df, hn::GatherIndex(di, tv.alpha, taps[j])), scale);
    return {hn::Zero(df), hn::Zero(df), hn::Zero(df), lerp2(a[0], a[1], a[2], a[3])};
  }
  VF r[4], g[4], b[4];
  for (int j = 0; j < 4; ++j) ColourWord(hn::GatherIndex(di, tv.colour, taps[j]), r[j], g[j], b[j]);
  return {lerp2(r[0], r[1], r[2], r[3]), lerp2(g[0], g[1], g[2], g[3]),
          lerp2(b[0], b[1], b[2], b[3]), hn::Zero(df)};
}

// Trilinear, as MipTexture::sample for a gather-ready texture.
HWY_INLINE Rgba SampleGather(const MipTexture& texture, VF u, VF v, VF dudx, VF dvdx, VF dudy,
                             VF dvdy, bool alpha_only = false) {
  const DF df;
  const DI di;
  const MipTexture::GatherView tv = texture.gather_view();
  const VF zero = hn::Zero(df), one = hn::Set(df, 1.0f);
  const auto sane =
      hn::And(hn::Lt(hn::Abs(u), hn::Set(df, 1.0e6f)), hn::Lt(hn::Abs(v), hn::Set(df, 1.0e6f)));
  u = hn::IfThenElseZero(sane, u);
  v = hn::IfThenElseZero(sane, v);
  const VF w0 = hn::Set(df, static_cast<float>(texture.width()));
  const VF h0 = hn::Set(df, static_cast<float>(texture.height()));
  const VF ax = hn::Mul(dudx, w0), bx = hn::Mul(dvdx, h0);
  const VF ay = hn::Mul(dudy, w0), by = hn::Mul(dvdy, h0);
  VF footprint = hn::Max(hn::Sqrt(hn::MulAdd(ax, ax, hn::Mul(bx, bx))),
                         hn::Sqrt(hn::MulAdd(ay, ay, hn::Mul(by, by))));
  footprint = hn::IfThenElse(hn::IsFinite(footprint), footprint, one);
  const VF lod = hn::IfThenElse(hn::Gt(footprint, one), FastLog2(footprint), zero);
  const VF l = hn::Max(zero, hn::Min(lod, hn::Set(df, static_cast<float>(tv.levels - 1))));
  const VF l0f = hn::Floor(l);
  const VF t = hn::Sub(l, l0f);
  const VI l0 = hn::ConvertTo(di, l0f);
  const VI l1 = hn::Min(hn::Add(l0, hn::Set(di, 1)), hn::Set(di, tv.levels - 1));
  const Rgba a = BilinearGather(tv, l0, u, v, alpha_only);
  // Magnified (or beyond the last level) everywhere: the second level would add nothing.
  if (hn::AllTrue(df, hn::Eq(t, zero))) return a;
  const Rgba b = BilinearGather(tv, l1, u, v, alpha_only);
  return {hn::MulAdd(t, hn::Sub(b.r, a.r), a.r), hn::MulAdd(t, hn::Sub(b.g, a.g), a.g),
          hn::MulAdd(t, hn::Sub(b.b, a.b), a.b), hn::MulAdd(t, hn::Sub(b.a, a.a), a.a)};
}

// A triangle's perspective-correct uv and its per-pixel derivatives at lanes (xf, rowf):
// uv = F / q from the attribute planes, d(F/q) = (dF - (F/q) dq) / q.
struct UvSample {
  VF u, v, dudx, dvdx, dudy, dvdy;
};
HWY_INLINE UvSample UvAt(const SetupTriangle& t, VF xf, VF rowf, VF inv_q) {
  const DF df;
  const auto eval = [&](const glm::vec3& p) {
    return hn::MulAdd(hn::Set(df, p.x), xf, hn::MulAdd(hn::Set(df, p.y), rowf, hn::Set(df, p.z)));
  };
  const auto derivative = [&](float attribute_step, float q_step, VF value) {
    return hn::Mul(hn::NegMulAdd(value, hn::Set(df, q_step), hn::Set(df, attribute_step)), inv_q);
  };
  UvSample s;
  s.u = hn::Mul(eval(t.u_plane), inv_q);
  s.v = hn::Mul(eval(t.v_plane), inv_q);
  s.dudx = derivative(t.u_plane.x, t.q_plane.x, s.u);
  s.dvdx = derivative(t.v_plane.x, t.q_plane.x, s.v);
  s.dudy = derivative(t.u_plane.y, t.q_plane.y, s.u);
  s.dvdy = derivative(t.v_plane.y, t.q_plane.y, s.v);
  return s;
}

void RasterTile(const RasterTileJob& job, TileBuffers& tile) {
  const DF df;
  const DI di;
  const DU du;
  const int lanes = static_cast<int>(hn::Lanes(df));
  const VI iota_i = hn::Iota(di, 0);
  const VF iota_f = hn::Iota(df, 0.0f);
  const int tile_x1 = job.tile_x0 + job.tile_w - 1;
  const int tile_y1 = job.tile_y0 + job.tile_h - 1;

  for (std::size_t k = 0; k < job.count; ++k) {
    const SetupTriangle& t = *job.triangles[k];
    const int x0 = std::max(t.x0, job.tile_x0), x1 = std::min(t.x1, tile_x1);
    const int y0 = std::max(t.y0, job.tile_y0), y1 = std::min(t.y1, tile_y1);
    if (x0 > x1 || y0 > y1) continue;
    // Each row from a lane-aligned column of the tile, or, where the triangle's columns fit
    // in one vector, from its first column (or as far right as a vector stays inside the
    // tile's row): one vector a row instead of two where a narrow triangle straddles an
    // aligned column. Which pixels a vector holds changes no pixel's tests.
    const int aligned = job.tile_x0 + ((x0 - job.tile_x0) & ~(lanes - 1));
    const int xs = x1 - x0 < lanes && x1 >= aligned + lanes
                       ? std::min(x0, job.tile_x0 + kTileSize - lanes)
                       : aligned;
    const auto tri_id = hn::BitCast(df, hn::Set(du, job.ids[k]));
    const VI past_last_column = hn::Set(di, x1 - xs + 1);

    VI row_edge[3], step_x[3];
    std::int32_t step_y[3];
    for (int e = 0; e < 3; ++e) {
      const std::int32_t start =
          TileEdge(std::int64_t{t.a[e]} * xs + std::int64_t{t.b[e]} * y0 + t.c[e]);
      row_edge[e] = hn::Add(hn::Set(di, start), hn::Mul(iota_i, hn::Set(di, t.a[e])));
      step_x[e] = hn::Set(di, t.a[e] * lanes);
      step_y[e] = t.b[e];
    }
    const VF qa = hn::Set(df, t.q_plane.x);
    // Cut-outs whose texture the gather path reads are tested here, vector-wide; others
    // through the per-pixel callback.
    const MipTexture* alpha_texture = nullptr;
    float alpha_base = 1.0f, alpha_cutoff = 0.5f;
    if (t.alpha_mask) {
      const MaterialData& mat = job.materials[t.material];
      alpha_base = mat.base_color.a;
      alpha_cutoff = mat.alpha_cutoff;
      if (mat.base_texture != nullptr && mat.base_texture->gather_ready())
        alpha_texture = mat.base_texture;
    }

    for (int row = y0; row <= y1; ++row) {
      VI e0 = row_edge[0], e1 = row_edge[1], e2 = row_edge[2];
      const VF q_row = hn::Set(df, t.q_plane.y * static_cast<float>(row) + t.q_plane.z);
      float* depth_row = tile.depth_q + (row - job.tile_y0) * kTileSize;
      float* id_row = reinterpret_cast<float*>(tile.triangle + (row - job.tile_y0) * kTileSize);
      for (int x = xs; x <= x1; x += lanes) {
        // Inside all three edges: the sign bit of e0 | e1 | e2 is clear.
        const VI all = hn::Or(hn::Or(e0, e1), e2);
        // (Highway 1.0 has no integer >=: "not negative" is AndNot of Lt.)
        auto inside = hn::AndNot(hn::Lt(all, hn::Zero(di)),
                                 hn::Lt(hn::Add(hn::Set(di, x - xs), iota_i), past_last_column));
        if (!hn::AllFalse(di, inside)) {
          const int local = x - job.tile_x0;
          const VF q = hn::MulAdd(qa, hn::Add(hn::Set(df, static_cast<float>(x)), iota_f), q_row);
          const VF zbuf = hn::LoadU(df, depth_row + local);
          auto pass = hn::And(hn::RebindMask(df, inside), hn::Gt(q, zbuf));
          if (t.alpha_mask && !hn::AllFalse(df, pass) && alpha_texture != nullptr) {
            // The cut-out test on all lanes at once: uv and its derivatives from the planes.
            const VF xf = hn::Add(hn::Set(df, static_cast<float>(x)), iota_f);
            const VF inv_q = hn::Div(hn::Set(df, 1.0f), q);
            const UvSample uv = UvAt(t, xf, hn::Set(df, static_cast<float>(row)), inv_q);
            const Rgba texel =
                SampleGather(*alpha_texture, uv.u, uv.v, uv.dudx, uv.dvdx, uv.dudy, uv.dvdy, true);
            const VF alpha = hn::Mul(hn::Set(df, alpha_base), texel.a);
            pass = hn::And(pass, hn::Ge(alpha, hn::Set(df, alpha_cutoff)));
          } else if (t.alpha_mask && !hn::AllFalse(df, pass)) {
            alignas(64) std::int32_t keep[hn::MaxLanes(di)];
            hn::Store(hn::VecFromMask(di, hn::RebindMask(di, pass)), di, keep);
            for (int l = 0; l < lanes; ++l)
              if (keep[l] != 0 && !job.alpha_test(job.alpha_context, t, x + l, row)) keep[l] = 0;
            pass = hn::RebindMask(df, hn::Ne(hn::Load(di, keep), hn::Zero(di)));
          }
          hn::BlendedStore(q, pass, df, depth_row + local);
          hn::BlendedStore(tri_id, pass, df, id_row + local);
        }
        e0 = hn::Add(e0, step_x[0]);
        e1 = hn::Add(e1, step_x[1]);
        e2 = hn::Add(e2, step_x[2]);
      }
      for (int e = 0; e < 3; ++e) row_edge[e] = hn::Add(row_edge[e], hn::Set(di, step_y[e]));
    }
  }
}

// Up to this many triangles in one vector are evaluated vector-wide, each under its mask;
// more (tiny triangles) by ResolveAsPerPixel.
constexpr int kMaxTrianglesPerVector = 4;

// The G-buffer's geometry for a vector of many triangles, each triangle's lanes at once but
// rounded as the per-pixel path that this replaced (its frames to the bit): products and
// sums one by one, no fused multiply-add, true division and square root.
HWY_INLINE void ResolveAsPerPixel(const ResolveJob& job, TileBuffers& tile, int i, int valid, VF xf,
                                  VF rowf) {
  const DF df;
  const DI di;
  const DU du;
  const VF zero = hn::Zero(df), one = hn::Set(df, 1.0f);
  const auto lane_ids = hn::Load(du, tile.triangle + i);
  auto remaining = hn::AndNot(hn::Eq(lane_ids, hn::Set(du, kNoTriangle)),
                              hn::FirstN(du, static_cast<std::size_t>(valid)));
  VF depth = hn::Set(df, std::numeric_limits<float>::infinity());
  VF normal[3] = {zero, zero, zero}, uv[2] = {zero, zero}, dx[2] = {zero, zero},
     dy[2] = {zero, zero};
  VI material = hn::Set(di, -1);
  while (!hn::AllFalse(du, remaining)) {
    const std::uint32_t id = tile.triangle[i + hn::FindFirstTrue(du, remaining)];
    const auto mine_u = hn::And(remaining, hn::Eq(lane_ids, hn::Set(du, id)));
    remaining = hn::AndNot(mine_u, remaining);
    const auto mine = hn::RebindMask(df, mine_u);
    const SetupTriangle& t = job.chunk_triangles[id >> 20][id & ((1u << 20) - 1)];
    const auto eval = [&](const glm::vec3& p) {
      return hn::Add(hn::Add(hn::Mul(hn::Set(df, p.x), xf), hn::Mul(hn::Set(df, p.y), rowf)),
                     hn::Set(df, p.z));
    };
    const VF q = eval(t.q_plane);
    const VF inv_q = hn::Div(one, q);
    depth = hn::IfThenElse(mine, inv_q, depth);
    if (job.want_normal) {
      const VF n[3] = {eval(t.nx_plane), eval(t.ny_plane), eval(t.nz_plane)};
      const VF len2 =
          hn::Add(hn::Add(hn::Mul(n[0], n[0]), hn::Mul(n[1], n[1])), hn::Mul(n[2], n[2]));
      const auto lit = hn::Gt(len2, zero);
      const VF len = hn::Sqrt(hn::IfThenElse(lit, len2, one));
      for (int c = 0; c < 3; ++c)
        normal[c] = hn::IfThenElse(
            mine, hn::IfThenElse(lit, hn::Div(n[c], len), c == 1 ? one : zero), normal[c]);
    }
    material = hn::IfThenElse(hn::RebindMask(di, mine), hn::Set(di, t.material), material);
    const glm::vec3* planes[2] = {&t.u_plane, &t.v_plane};
    for (int c = 0; c < 2; ++c) {
      const glm::vec3& p = *planes[c];
      const VF value = hn::Mul(eval(p), inv_q);
      uv[c] = hn::IfThenElse(mine, value, uv[c]);
      dx[c] = hn::IfThenElse(
          mine, hn::Mul(hn::Sub(hn::Set(df, p.x), hn::Mul(value, hn::Set(df, t.q_plane.x))), inv_q),
          dx[c]);
      dy[c] = hn::IfThenElse(
          mine, hn::Mul(hn::Sub(hn::Set(df, p.y), hn::Mul(value, hn::Set(df, t.q_plane.y))), inv_q),
          dy[c]);
    }
  }
  hn::Store(depth, df, tile.depth + i);
  for (int c = 0; c < 3; ++c) hn::Store(normal[c], df, tile.normal[c] + i);
  hn::Store(material, di, tile.material + i);
  for (int c = 0; c < 2; ++c) {
    hn::Store(uv[c], df, tile.uv[c] + i);
    hn::Store(dx[c], df, tile.duv_dx[c] + i);
    hn::Store(dy[c], df, tile.duv_dy[c] + i);
  }
}

void ResolveTile(const ResolveJob& job, TileBuffers& tile) {
  const DF df;
  const DI di;
  const DU du;
  const int lanes = static_cast<int>(hn::Lanes(df));
  const VF iota_f = hn::Iota(df, 0.0f);
  const VF inf = hn::Set(df, std::numeric_limits<float>::infinity());
  const VF zero = hn::Zero(df), one = hn::Set(df, 1.0f);
  for (int ly = 0; ly < job.tile_h; ++ly) {
    const int row = job.tile_y0 + ly;
    const VF rowf = hn::Set(df, static_cast<float>(row));
    for (int lx = 0; lx < job.tile_w; lx += lanes) {
      const int i = ly * kTileSize + lx;
      const int valid = std::min(lanes, job.tile_w - lx);
      // The vector's distinct triangles in the order the lanes first name them (five means
      // more than four).
      std::uint32_t ids[kMaxTrianglesPerVector];
      int distinct = 0;
      {
        const auto lane_ids = hn::Load(du, tile.triangle + i);
        auto todo = hn::AndNot(hn::Eq(lane_ids, hn::Set(du, kNoTriangle)),
                               hn::FirstN(du, static_cast<std::size_t>(valid)));
        while (!hn::AllFalse(du, todo) && distinct <= kMaxTrianglesPerVector) {
          const std::uint32_t id = tile.triangle[i + hn::FindFirstTrue(du, todo)];
          todo = hn::AndNot(hn::Eq(lane_ids, hn::Set(du, id)), todo);
          if (distinct < kMaxTrianglesPerVector) ids[distinct] = id;
          ++distinct;
        }
      }
      const VF xf = hn::Add(hn::Set(df, static_cast<float>(job.tile_x0 + lx)), iota_f);
      if (distinct > kMaxTrianglesPerVector) {
        ResolveAsPerPixel(job, tile, i, valid, xf, rowf);
        continue;
      }
      const auto lane_ids = hn::Load(du, tile.triangle + i);
      VF depth = inf, nx_out = zero, ny_out = zero, nz_out = zero;
      VF u_out = zero, v_out = zero, dudx_out = zero, dvdx_out = zero, dudy_out = zero,
         dvdy_out = zero;
      VI material_out = hn::Set(di, -1);
      for (int k = 0; k < distinct; ++k) {
        const SetupTriangle& t = job.chunk_triangles[ids[k] >> 20][ids[k] & ((1u << 20) - 1)];
        const auto mine = hn::RebindMask(df, hn::Eq(lane_ids, hn::Set(du, ids[k])));
        const auto eval = [&](const glm::vec3& p) {
          return hn::MulAdd(hn::Set(df, p.x), xf,
                            hn::MulAdd(hn::Set(df, p.y), rowf, hn::Set(df, p.z)));
        };
        const VF q = eval(t.q_plane);
        const VF inv_q = hn::Div(one, q);
        depth = hn::IfThenElse(mine, inv_q, depth);
        if (job.want_normal) {
          const VF nx = eval(t.nx_plane), ny = eval(t.ny_plane), nz = eval(t.nz_plane);
          const VF len2 = Dot3(nx, ny, nz, nx, ny, nz);
          const auto degenerate = hn::Not(hn::Gt(len2, zero));
          const VF inv_len = InvSqrt(hn::IfThenElse(degenerate, one, len2));
          nx_out =
              hn::IfThenElse(mine, hn::IfThenZeroElse(degenerate, hn::Mul(nx, inv_len)), nx_out);
          ny_out =
              hn::IfThenElse(mine, hn::IfThenElse(degenerate, one, hn::Mul(ny, inv_len)), ny_out);
          nz_out =
              hn::IfThenElse(mine, hn::IfThenZeroElse(degenerate, hn::Mul(nz, inv_len)), nz_out);
        }
        material_out =
            hn::IfThenElse(hn::RebindMask(di, mine), hn::Set(di, t.material), material_out);
        const UvSample uv = UvAt(t, xf, rowf, inv_q);
        u_out = hn::IfThenElse(mine, uv.u, u_out);
        v_out = hn::IfThenElse(mine, uv.v, v_out);
        dudx_out = hn::IfThenElse(mine, uv.dudx, dudx_out);
        dvdx_out = hn::IfThenElse(mine, uv.dvdx, dvdx_out);
        dudy_out = hn::IfThenElse(mine, uv.dudy, dudy_out);
        dvdy_out = hn::IfThenElse(mine, uv.dvdy, dvdy_out);
      }
      hn::Store(depth, df, tile.depth + i);
      hn::Store(nx_out, df, tile.normal[0] + i);
      hn::Store(ny_out, df, tile.normal[1] + i);
      hn::Store(nz_out, df, tile.normal[2] + i);
      hn::Store(material_out, di, tile.material + i);
      hn::Store(u_out, df, tile.uv[0] + i);
      hn::Store(v_out, df, tile.uv[1] + i);
      hn::Store(dudx_out, df, tile.duv_dx[0] + i);
      hn::Store(dvdx_out, df, tile.duv_dx[1] + i);
      hn::Store(dudy_out, df, tile.duv_dy[0] + i);
      hn::Store(dvdy_out, df, tile.duv_dy[1] + i);
    }
  }
}

// Albedo and emissive of one material for every lane; the caller keeps the lanes it wants.
HWY_INLINE void ShadeMaterial(const MaterialData& mat, const TileBuffers& tile, int i,
                              VF (&albedo)[3], VF (&emissive)[3]) {
  const DF df;
  const VF u = hn::Load(df, tile.uv[0] + i), v = hn::Load(df, tile.uv[1] + i);
  const VF dudx = hn::Load(df, tile.duv_dx[0] + i), dvdx = hn::Load(df, tile.duv_dx[1] + i);
  const VF dudy = hn::Load(df, tile.duv_dy[0] + i), dvdy = hn::Load(df, tile.duv_dy[1] + i);
  albedo[0] = hn::Set(df, mat.base_color.r);
  albedo[1] = hn::Set(df, mat.base_color.g);
  albedo[2] = hn::Set(df, mat.base_color.b);
  if (mat.base_texture != nullptr) {
    const Rgba t = SampleGather(*mat.base_texture, u, v, dudx, dvdx, dudy, dvdy);
    albedo[0] = hn::Mul(albedo[0], t.r);
    albedo[1] = hn::Mul(albedo[1], t.g);
    albedo[2] = hn::Mul(albedo[2], t.b);
  }
  emissive[0] = hn::Set(df, mat.emissive.r);
  emissive[1] = hn::Set(df, mat.emissive.g);
  emissive[2] = hn::Set(df, mat.emissive.b);
  if (mat.emissive_texture != nullptr && mat.emissive != glm::vec3(0.0f)) {
    const Rgba t = SampleGather(*mat.emissive_texture, u, v, dudx, dvdx, dudy, dvdy);
    emissive[0] = hn::Mul(emissive[0], t.r);
    emissive[1] = hn::Mul(emissive[1], t.g);
    emissive[2] = hn::Mul(emissive[2], t.b);
  }
}

void ShadeTile(const ShadeJob& job, TileBuffers& tile) {
  const DF df;
  const DI di;
  const int lanes = static_cast<int>(hn::Lanes(df));
  const auto gatherable = [](const MaterialData& m) {
    return (m.base_texture == nullptr || m.base_texture->gather_ready()) &&
           (m.emissive_texture == nullptr || m.emissive_texture->gather_ready());
  };
  for (int ly = 0; ly < job.tile_h; ++ly)
    for (int lx = 0; lx < job.tile_w; lx += lanes) {
      const int i = ly * kTileSize + lx;
      const int valid = std::min(lanes, job.tile_w - lx);
      VF albedo[3] = {hn::Zero(df), hn::Zero(df), hn::Zero(df)};
      VF emissive[3] = {hn::Zero(df), hn::Zero(df), hn::Zero(df)};
      // Each distinct gather-ready material of the vector once, over all lanes, kept where
      // the lane has it (two at most, usually), in the order the lanes first name them; the
      // others one pixel at a time.
      bool scalar_lanes = false;
      const VI lane_material = hn::Load(di, tile.material + i);
      auto todo = hn::And(hn::FirstN(di, static_cast<std::size_t>(valid)),
                          hn::Gt(lane_material, hn::Set(di, -1)));  // not sky
      while (!hn::AllFalse(di, todo)) {
        const int m = tile.material[i + hn::FindFirstTrue(di, todo)];
        todo = hn::AndNot(hn::Eq(lane_material, hn::Set(di, m)), todo);
        const MaterialData& mat = job.materials[m];
        if (!gatherable(mat)) {
          scalar_lanes = true;
          continue;
        }
        VF a[3], e[3];
        ShadeMaterial(mat, tile, i, a, e);
        const auto keep = hn::RebindMask(df, hn::Eq(lane_material, hn::Set(di, m)));
        for (int c = 0; c < 3; ++c) {
          albedo[c] = hn::IfThenElse(keep, a[c], albedo[c]);
          emissive[c] = hn::IfThenElse(keep, e[c], emissive[c]);
        }
      }
      for (int c = 0; c < 3; ++c) {
        hn::Store(albedo[c], df, tile.albedo[c] + i);
        hn::Store(emissive[c], df, tile.emissive[c] + i);
      }
      if (scalar_lanes)
        for (int l = 0; l < valid; ++l) {
          const int m = tile.material[i + l];
          if (m >= 0 && !gatherable(job.materials[m]))
            job.shade_pixel(job.materials[m], tile, i + l);
        }
    }
}

void DepthRange(const TileBuffers& tile, int tile_w, int tile_h, float& near, float& far) {
  const DF df;
  const int lanes = static_cast<int>(hn::Lanes(df));
  const VF inf = hn::Set(df, std::numeric_limits<float>::infinity());
  VF lo = inf, hi = hn::Zero(df);
  for (int ly = 0; ly < tile_h; ++ly)
    for (int lx = 0; lx < tile_w; lx += lanes) {
      const VF d = hn::Load(df, tile.depth + ly * kTileSize + lx);
      const auto keep = hn::And(hn::FirstN(df, static_cast<std::size_t>(tile_w - lx)),
                                hn::Lt(hn::Abs(d), inf));  // finite
      lo = hn::IfThenElse(keep, hn::Min(lo, d), lo);
      hi = hn::IfThenElse(keep, hn::Max(hi, d), hi);
    }
  near = hn::GetLane(hn::MinOfLanes(df, lo));
  far = hn::GetLane(hn::MaxOfLanes(df, hi));
}

// A light's per-frame constants, computed once per tile rather than per vector.
struct LightConstants {
  LightType type;
  glm::vec3 to_light;  // directional: the unit vector towards the light
  glm::vec3 position, direction, color;
  float strength, inv_range2, cos_outer, spot_scale;
  bool ranged;
};

void LightTile(const LightPassInput& in, const TileBuffers& tile, int tile_x0, int tile_y0,
               int tile_w, int tile_h, Frame& frame) {
  const DF df;
  const int lanes = static_cast<int>(hn::Lanes(df));
  const VF iota_f = hn::Iota(df, 0.0f);
  const VF zero = hn::Zero(df), one = hn::Set(df, 1.0f), half = hn::Set(df, 0.5f);
  const VF inf = hn::Set(df, std::numeric_limits<float>::infinity());
  const Environment& env = in.environment;
  const float inv_pi = 0.318309886f;
  // Blinn-Phong with a dielectric's 4 % reflectance and a fixed exponent, energy-normalised.
  constexpr float kSpecularF0 = 0.04f;
  const float specular_scale = kSpecularF0 * (64.0f + 8.0f) / (8.0f * 3.14159265f);
  std::vector<LightConstants> lights;
  if (in.shading == Shading::Lit) {
    lights.reserve(in.lights->size());
    for (const Light& l : *in.lights) {
      LightConstants c;
      c.type = l.type;
      c.to_light = -l.direction;
      c.position = l.position;
      c.direction = l.direction;
      c.color = l.color;
      c.strength = l.intensity * env.exposure;
      c.ranged = l.range > 0.0f;
      c.inv_range2 = c.ranged ? 1.0f / (l.range * l.range) : 0.0f;
      c.cos_outer = std::cos(l.outer_cone);
      c.spot_scale = 1.0f / std::max(1e-4f, std::cos(l.inner_cone) - c.cos_outer);
      lights.push_back(c);
    }
  }

  for (int ly = 0; ly < tile_h; ++ly) {
    const int row = tile_y0 + ly;
    const float ndc_y =
        1.0f - 2.0f * (static_cast<float>(row) + 0.5f) / static_cast<float>(in.height);
    const std::ptrdiff_t out_offset = static_cast<std::ptrdiff_t>(row) * frame.stride();
    for (int lx = 0; lx < tile_w; lx += lanes) {
      const int i = ly * kTileSize + lx;
      const int px = tile_x0 + lx;
      const VF ndc_x =
          hn::Sub(hn::Mul(hn::Add(hn::Add(hn::Set(df, static_cast<float>(px)), iota_f), half),
                          hn::Set(df, 2.0f / static_cast<float>(in.width))),
                  one);
      const VF vy = hn::Set(df, ndc_y);
      // The view ray with unit forward component, so position = camera + depth * ray.
      const VF rx = hn::MulAdd(ndc_x, hn::Set(df, in.right.x),
                               hn::MulAdd(vy, hn::Set(df, in.up.x), hn::Set(df, in.forward.x)));
      const VF ry = hn::MulAdd(ndc_x, hn::Set(df, in.right.y),
                               hn::MulAdd(vy, hn::Set(df, in.up.y), hn::Set(df, in.forward.y)));
      const VF rz = hn::MulAdd(ndc_x, hn::Set(df, in.right.z),
                               hn::MulAdd(vy, hn::Set(df, in.up.z), hn::Set(df, in.forward.z)));
      const VF depth = hn::Load(df, tile.depth + i);
      const auto sky = hn::Eq(depth, inf);
      const VF ar = hn::Load(df, tile.albedo[0] + i), ag = hn::Load(df, tile.albedo[1] + i),
               ab = hn::Load(df, tile.albedo[2] + i);
      const VF nx = hn::Load(df, tile.normal[0] + i), ny = hn::Load(df, tile.normal[1] + i),
               nz = hn::Load(df, tile.normal[2] + i);
      const VF er = hn::Load(df, tile.emissive[0] + i), eg = hn::Load(df, tile.emissive[1] + i),
               eb = hn::Load(df, tile.emissive[2] + i);
      VF cr, cg, cb;
      switch (in.shading) {
        case Shading::Unlit:
          cr = hn::Add(ar, er);
          cg = hn::Add(ag, eg);
          cb = hn::Add(ab, eb);
          break;
        case Shading::Depth:
          cr = cg = cb = hn::IfThenZeroElse(sky, hn::Div(one, hn::Add(one, depth)));
          break;
        case Shading::Normal:
          cr = hn::MulAdd(nx, half, half);
          cg = hn::MulAdd(ny, half, half);
          cb = hn::MulAdd(nz, half, half);
          break;
        case Shading::Lit:
        default: {
          // Hemispheric ambient: ground below, zenith above, blended by the normal's height.
          const VF up_t = hn::MulAdd(ny, half, half);
          const VF amb = hn::Set(df, env.ambient * env.exposure);
          const auto hemi = [&](float g, float s) {
            return hn::Mul(amb, hn::MulAdd(up_t, hn::Set(df, s - g), hn::Set(df, g)));
          };
          cr = hn::MulAdd(ar, hemi(env.ground.r, env.sky_zenith.r), er);
          cg = hn::MulAdd(ag, hemi(env.ground.g, env.sky_zenith.g), eg);
          cb = hn::MulAdd(ab, hemi(env.ground.b, env.sky_zenith.b), eb);
          const VF safe_depth = hn::IfThenZeroElse(sky, depth);
          const VF posx = hn::MulAdd(safe_depth, rx, hn::Set(df, in.camera_position.x));
          const VF posy = hn::MulAdd(safe_depth, ry, hn::Set(df, in.camera_position.y));
          const VF posz = hn::MulAdd(safe_depth, rz, hn::Set(df, in.camera_position.z));
          const VF inv_ray = InvSqrt(Dot3(rx, ry, rz, rx, ry, rz));
          const VF vx = hn::Neg(hn::Mul(rx, inv_ray)), vy2 = hn::Neg(hn::Mul(ry, inv_ray)),
                   vz = hn::Neg(hn::Mul(rz, inv_ray));
          // Sky lanes take the sky's colour below: lights on a vector of sky alone would be
          // thrown away, and a vector without sky needs no sky.
          const bool all_sky = hn::AllTrue(df, sky), any_sky = !hn::AllFalse(df, sky);
          for (const LightConstants& light : lights) {
            if (all_sky) break;
            VF lx, lyv, lz, irradiance;
            if (light.type == LightType::Directional) {
              lx = hn::Set(df, light.to_light.x);
              lyv = hn::Set(df, light.to_light.y);
              lz = hn::Set(df, light.to_light.z);
              irradiance = hn::Set(df, light.strength);
            } else {
              const VF dx = hn::Sub(hn::Set(df, light.position.x), posx);
              const VF dy = hn::Sub(hn::Set(df, light.position.y), posy);
              const VF dz = hn::Sub(hn::Set(df, light.position.z), posz);
              const VF d2 = hn::Max(Dot3(dx, dy, dz, dx, dy, dz), hn::Set(df, 1e-8f));
              const VF inv_d = InvSqrt(d2);
              lx = hn::Mul(dx, inv_d);
              lyv = hn::Mul(dy, inv_d);
              lz = hn::Mul(dz, inv_d);
              // Inverse square, windowed to zero at the range (KHR_lights_punctual's advice).
              VF falloff = hn::Mul(hn::Set(df, light.strength), hn::Mul(inv_d, inv_d));
              if (light.ranged) {
                const VF r2 = hn::Mul(d2, hn::Set(df, light.inv_range2));
                const VF window = hn::Max(zero, hn::Sub(one, hn::Mul(r2, r2)));
                falloff = hn::Mul(falloff, window);
              }
              if (light.type == LightType::Spot) {
                const VF cd =
                    hn::Neg(Dot3(lx, lyv, lz, hn::Set(df, light.direction.x),
                                 hn::Set(df, light.direction.y), hn::Set(df, light.direction.z)));
                VF a = hn::Mul(hn::Sub(cd, hn::Set(df, light.cos_outer)),
                               hn::Set(df, light.spot_scale));
                a = hn::Min(one, hn::Max(zero, a));
                falloff = hn::Mul(falloff, hn::Mul(a, a));
              }
              irradiance = falloff;
              // Out of range (or outside the cone) for the whole vector: nothing to add.
              if (hn::AllTrue(df, hn::Eq(falloff, zero))) continue;
            }
            const VF n_dot_l = hn::Max(zero, Dot3(nx, ny, nz, lx, lyv, lz));
            if (hn::AllTrue(df, hn::Eq(n_dot_l, zero))) continue;  // behind every surface here
            const VF e = hn::Mul(irradiance, n_dot_l);
            // Blinn-Phong half vector; the 64th power by six squarings.
            const VF hx = hn::Add(lx, vx), hy = hn::Add(lyv, vy2), hz = hn::Add(lz, vz);
            const VF inv_h = InvSqrt(hn::Max(Dot3(hx, hy, hz, hx, hy, hz), hn::Set(df, 1e-12f)));
            VF s = hn::Max(zero, hn::Mul(Dot3(nx, ny, nz, hx, hy, hz), inv_h));
            for (int p = 0; p < 6; ++p) s = hn::Mul(s, s);
            const VF spec = hn::Mul(hn::Mul(s, hn::Set(df, specular_scale)), e);
            const VF diffuse = hn::Mul(e, hn::Set(df, inv_pi));
            cr = hn::MulAdd(hn::Set(df, light.color.r), hn::MulAdd(ar, diffuse, spec), cr);
            cg = hn::MulAdd(hn::Set(df, light.color.g), hn::MulAdd(ag, diffuse, spec), cg);
            cb = hn::MulAdd(hn::Set(df, light.color.b), hn::MulAdd(ab, diffuse, spec), cb);
          }
          if (!any_sky) break;
          // The sky gradient behind everything, by the ray's elevation.
          const VF elevation = hn::Mul(ry, inv_ray);
          const VF t_up = hn::Sqrt(hn::Max(zero, elevation));
          const VF t_down = hn::Sqrt(hn::Max(zero, hn::Neg(elevation)));
          const auto sky_channel = [&](float horizon, float zenith, float ground) {
            const VF above = hn::MulAdd(t_up, hn::Set(df, zenith - horizon), hn::Set(df, horizon));
            const VF below =
                hn::MulAdd(t_down, hn::Set(df, ground - horizon), hn::Set(df, horizon));
            return hn::Mul(hn::Set(df, env.exposure),
                           hn::IfThenElse(hn::Ge(elevation, zero), above, below));
          };
          cr = hn::IfThenElse(sky, sky_channel(env.sky_horizon.r, env.sky_zenith.r, env.ground.r),
                              cr);
          cg = hn::IfThenElse(sky, sky_channel(env.sky_horizon.g, env.sky_zenith.g, env.ground.g),
                              cg);
          cb = hn::IfThenElse(sky, sky_channel(env.sky_horizon.b, env.sky_zenith.b, env.ground.b),
                              cb);
          break;
        }
      }
      if (in.shading == Shading::Unlit || in.shading == Shading::Normal) {
        cr = hn::IfThenZeroElse(sky, cr);
        cg = hn::IfThenZeroElse(sky, cg);
        cb = hn::IfThenZeroElse(sky, cb);
      }
      const int remaining = tile_w - lx;
      float* out_r = frame.red() + out_offset + px;
      float* out_g = frame.green() + out_offset + px;
      float* out_b = frame.blue() + out_offset + px;
      float* out_d = frame.depth() + out_offset + px;
      if (remaining >= lanes) {
        hn::StoreU(cr, df, out_r);
        hn::StoreU(cg, df, out_g);
        hn::StoreU(cb, df, out_b);
        hn::StoreU(depth, df, out_d);
      } else {
        const auto m = hn::FirstN(df, static_cast<std::size_t>(remaining));
        hn::BlendedStore(cr, m, df, out_r);
        hn::BlendedStore(cg, m, df, out_g);
        hn::BlendedStore(cb, m, df, out_b);
        hn::BlendedStore(depth, m, df, out_d);
      }
    }
  }
}

}  // namespace HWY_NAMESPACE
}  // namespace engine::detail
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace engine::detail {
HWY_EXPORT(RasterTile);
HWY_EXPORT(LightTile);
HWY_EXPORT(ShadeTile);
HWY_EXPORT(ResolveTile);
HWY_EXPORT(DepthRange);

void depth_range(const TileBuffers& tile, int tile_w, int tile_h, float& near, float& far) {
  HWY_DYNAMIC_DISPATCH(DepthRange)(tile, tile_w, tile_h, near, far);
}

void resolve_tile(const ResolveJob& job, TileBuffers& tile) {
  HWY_DYNAMIC_DISPATCH(ResolveTile)(job, tile);
}

void shade_tile(const ShadeJob& job, TileBuffers& tile) {
  HWY_DYNAMIC_DISPATCH(ShadeTile)(job, tile);
}

void raster_tile(const RasterTileJob& job, TileBuffers& tile) {
  HWY_DYNAMIC_DISPATCH(RasterTile)(job, tile);
}
void light_tile(const LightPassInput& in, const TileBuffers& tile, int tile_x0, int tile_y0,
                int tile_w, int tile_h, Frame& frame) {
  HWY_DYNAMIC_DISPATCH(LightTile)(in, tile, tile_x0, tile_y0, tile_w, tile_h, frame);
}
}  // namespace engine::detail
#endif  // HWY_ONCE
