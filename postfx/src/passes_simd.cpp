// The SIMD path: the same math as passes.h's reference, vectorised across pixels of a row
// with Highway and compiled once per target (dynamic dispatch; see simd_passes()). Variable
// per-pixel tap positions are fetched with gathers and linearly interpolated, exactly as the
// reference does; row tails shorter than a vector fall back to the reference per pixel.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "passes_simd.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/highway.h>

#include "passes.h"

HWY_BEFORE_NAMESPACE();
namespace postfx {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

using D = hn::ScalableTag<float>;
using DI = hn::RebindToSigned<D>;
using V = hn::Vec<D>;
using VI = hn::Vec<DI>;

// Clamped integer positions and fraction for linear interpolation over [0, n - 1].
struct Taps {
  VI i0, i1;
  V f;
};
HWY_INLINE Taps MakeTaps(V pos, int n) {
  const D d;
  const DI di;
  pos = hn::Min(hn::Max(pos, hn::Zero(d)), hn::Set(d, static_cast<float>(n - 1)));
  const V p0 = hn::Floor(pos);
  Taps t;
  t.f = pos - p0;
  t.i0 = hn::ConvertTo(di, p0);
  t.i1 = hn::Min(t.i0 + hn::Set(di, 1), hn::Set(di, n - 1));
  return t;
}

// Gathered linear interpolation between base[i0] and base[i1].
HWY_INLINE V Lerp(const float* base, VI i0, VI i1, V f) {
  const D d;
  const V a = hn::GatherIndex(d, base, i0);
  const V b = hn::GatherIndex(d, base, i1);
  return hn::MulAdd(f, b - a, a);
}

HWY_INLINE V RadiusQuarterRes(V coc) {
  const D d;
  return hn::Abs(coc) * hn::Set(d, 0.25f);
}

void CocRows(const CocParams& p, ConstImageView depth, ImageView coc, int y0, int y1) {
  const D d;
  const int n = static_cast<int>(hn::Lanes(d));
  const V one = hn::Set(d, 1.0f), focus = hn::Set(d, p.focus_m), maxc = hn::Set(d, p.max_coc_px);
  for (int y = y0; y < y1; ++y) {
    const float* in = depth.row(y);
    float* out = coc.row(y);
    int x = 0;
    for (; x + n <= coc.width; x += n) {
      const V z = hn::LoadU(d, in + x);
      V c;
      if (p.model == CocModelKind::ThinLens) {
        c = hn::Set(d, p.scale_px) * (one - focus / z);
        c = hn::Min(hn::Max(c, hn::Neg(maxc)), maxc);
      } else {
        const V blur = hn::Min(hn::Abs(z - focus) / hn::Set(d, p.focal_range_m), one);
        c = hn::IfThenElse(hn::Lt(z, focus), hn::Neg(blur), blur) * maxc;
      }
      hn::StoreU(c, d, out + x);
    }
    for (; x < coc.width; ++x) out[x] = ref::coc(p, in[x]);
  }
}

void DownsampleRows(const ConstRgbView& color, ConstImageView coc, const RgbView& half,
                    ImageView half_coc, int y0, int y1) {
  const D d;
  const int n = static_cast<int>(hn::Lanes(d));
  const V quarter = hn::Set(d, 0.25f);
  for (int y = y0; y < y1; ++y) {
    const int ya = 2 * y, yb = std::min(2 * y + 1, coc.height - 1);
    int x = 0;
#if HWY_TARGET != HWY_SCALAR  // one lane: nothing to deinterleave
    for (; 2 * (x + n) <= coc.width; x += n) {
      auto box = [&](ConstImageView v) {
        const float* ra = v.row(ya) + 2 * x;
        const float* rb = v.row(yb) + 2 * x;
        const V a0 = hn::LoadU(d, ra), a1 = hn::LoadU(d, ra + n);
        const V b0 = hn::LoadU(d, rb), b1 = hn::LoadU(d, rb + n);
        const V top = hn::ConcatEven(d, a1, a0) + hn::ConcatOdd(d, a1, a0);
        const V bottom = hn::ConcatEven(d, b1, b0) + hn::ConcatOdd(d, b1, b0);
        return (top + bottom) * quarter;
      };
      for (int ch = 0; ch < 3; ++ch) hn::StoreU(box(color.c[ch]), d, half.c[ch].row(y) + x);
      hn::StoreU(box(coc), d, half_coc.row(y) + x);
    }
#else
    (void)n;
    (void)quarter;
    (void)ya;
    (void)yb;
#endif
    for (; x < half_coc.width; ++x) ref::downsample(color, coc, half, half_coc, x, y);
  }
}

// Bilinear taps shared by every plane of one size: four flat indices and two fractions.
struct Bilinear {
  VI i00, i01, i10, i11;
  V fx, fy;
};
HWY_INLINE Bilinear MakeBilinear(V px, V py, int w, int h, std::ptrdiff_t stride) {
  const DI di;
  const Taps tx = MakeTaps(px, w), ty = MakeTaps(py, h);
  const VI s = hn::Set(di, static_cast<int>(stride));
  const VI r0 = ty.i0 * s, r1 = ty.i1 * s;
  return {r0 + tx.i0, r0 + tx.i1, r1 + tx.i0, r1 + tx.i1, tx.f, ty.f};
}
HWY_INLINE V SampleBilinear(const float* base, const Bilinear& b) {
  const D d;
  const V a0 = hn::GatherIndex(d, base, b.i00), b0 = hn::GatherIndex(d, base, b.i01);
  const V a1 = hn::GatherIndex(d, base, b.i10), b1 = hn::GatherIndex(d, base, b.i11);
  const V top = hn::MulAdd(b.fx, b0 - a0, a0), bottom = hn::MulAdd(b.fx, b1 - a1, a1);
  return hn::MulAdd(b.fy, bottom - top, top);
}

bool SameLayout(ConstImageView a, ConstImageView b) {
  return a.width == b.width && a.height == b.height && a.stride == b.stride;
}

void PoissonRows(const PoissonParams& p, const ConstRgbView& in, ConstImageView coc,
                 const RgbView& out, int y0, int y1) {
  const D d;
  const int n = static_cast<int>(hn::Lanes(d));
  const bool simd = SameLayout(in.c[0], coc) && SameLayout(in.c[1], coc) && SameLayout(in.c[2], coc);
  const V one = hn::Set(d, 1.0f);
  for (int y = y0; y < y1; ++y) {
    int x = 0;
    for (; simd && x + n <= coc.width; x += n) {
      const V centre = hn::LoadU(d, coc.row(y) + x);
      const V r = RadiusQuarterRes(centre);
      const V xv = hn::Iota(d, static_cast<float>(x)), yv = hn::Set(d, static_cast<float>(y));
      V sum0 = hn::Zero(d), sum1 = hn::Zero(d), sum2 = hn::Zero(d), wsum = hn::Zero(d);
      for (int i = 0; i < p.count; ++i) {
        const Bilinear b = MakeBilinear(hn::MulAdd(hn::Set(d, p.px[i]), r, xv),
                                        hn::MulAdd(hn::Set(d, p.py[i]), r, yv), coc.width,
                                        coc.height, coc.stride);
        V w = one;
        if (p.depth_aware) {
          const V s_coc = SampleBilinear(coc.data, b);
          w = hn::IfThenElse(hn::Lt(s_coc, centre), one, hn::Max(RadiusQuarterRes(s_coc), one));
        }
        sum0 = hn::MulAdd(w, SampleBilinear(in.c[0].data, b), sum0);
        sum1 = hn::MulAdd(w, SampleBilinear(in.c[1].data, b), sum1);
        sum2 = hn::MulAdd(w, SampleBilinear(in.c[2].data, b), sum2);
        wsum = wsum + w;
      }
      hn::StoreU(sum0 / wsum, d, out.c[0].row(y) + x);
      hn::StoreU(sum1 / wsum, d, out.c[1].row(y) + x);
      hn::StoreU(sum2 / wsum, d, out.c[2].row(y) + x);
    }
    for (; x < coc.width; ++x) ref::poisson(p, in, coc, out, x, y);
  }
}

void GaussXRows(const GaussParams& p, const ConstRgbView& in, ConstImageView coc,
                const RgbView& out, int y0, int y1) {
  const D d;
  const int n = static_cast<int>(hn::Lanes(d));
  for (int y = y0; y < y1; ++y) {
    int x = 0;
    for (; x + n <= coc.width; x += n) {
      const V r = RadiusQuarterRes(hn::LoadU(d, coc.row(y) + x));
      const V xv = hn::Iota(d, static_cast<float>(x));
      V acc[3] = {hn::Zero(d), hn::Zero(d), hn::Zero(d)};
      for (int i = 0; i < p.taps; ++i) {
        const Taps t = MakeTaps(hn::MulAdd(hn::Set(d, p.offsets[i]), r, xv), coc.width);
        const V w = hn::Set(d, p.weights[i]);
        for (int ch = 0; ch < 3; ++ch)
          acc[ch] = hn::MulAdd(w, Lerp(in.c[ch].row(y), t.i0, t.i1, t.f), acc[ch]);
      }
      for (int ch = 0; ch < 3; ++ch) hn::StoreU(acc[ch], d, out.c[ch].row(y) + x);
    }
    for (; x < coc.width; ++x) ref::gauss(p, in, coc, out, x, y, true);
  }
}

// Flat indices of rows t.i0 / t.i1 in the columns x .. x + n - 1.
HWY_INLINE void ColumnIndices(const Taps& t, std::ptrdiff_t stride, int x, VI& i0, VI& i1) {
  const DI di;
  const VI s = hn::Set(di, static_cast<int>(stride));
  const VI col = hn::Iota(di, x);
  i0 = t.i0 * s + col;
  i1 = t.i1 * s + col;
}

void GaussYRows(const GaussParams& p, const ConstRgbView& in, ConstImageView coc,
                const RgbView& out, int y0, int y1) {
  const D d;
  const int n = static_cast<int>(hn::Lanes(d));
  const bool simd = in.c[0].stride == in.c[1].stride && in.c[0].stride == in.c[2].stride;
  for (int y = y0; y < y1; ++y) {
    int x = 0;
    for (; simd && x + n <= coc.width; x += n) {
      const V r = RadiusQuarterRes(hn::LoadU(d, coc.row(y) + x));
      const V yv = hn::Set(d, static_cast<float>(y));
      V acc[3] = {hn::Zero(d), hn::Zero(d), hn::Zero(d)};
      for (int i = 0; i < p.taps; ++i) {
        const Taps t = MakeTaps(hn::MulAdd(hn::Set(d, p.offsets[i]), r, yv), coc.height);
        VI i0, i1;
        ColumnIndices(t, in.c[0].stride, x, i0, i1);
        const V w = hn::Set(d, p.weights[i]);
        for (int ch = 0; ch < 3; ++ch) acc[ch] = hn::MulAdd(w, Lerp(in.c[ch].data, i0, i1, t.f), acc[ch]);
      }
      for (int ch = 0; ch < 3; ++ch) hn::StoreU(acc[ch], d, out.c[ch].row(y) + x);
    }
    for (; x < coc.width; ++x) ref::gauss(p, in, coc, out, x, y, false);
  }
}

template <int C>
void CircXRowsT(const CircularParams& p, const ConstRgbView& in, ConstImageView coc,
                const ImageView* out, int y0, int y1) {
  const D d;
  const int n = static_cast<int>(hn::Lanes(d));
  for (int y = y0; y < y1; ++y) {
    int x = 0;
    for (; x + n <= coc.width; x += n) {
      const V r = RadiusQuarterRes(hn::LoadU(d, coc.row(y) + x));
      const V xv = hn::Iota(d, static_cast<float>(x));
      V re[C][3], im[C][3];
      for (int c = 0; c < C; ++c)
        for (int ch = 0; ch < 3; ++ch) re[c][ch] = im[c][ch] = hn::Zero(d);
      for (int i = 0; i < p.taps; ++i) {
        const Taps t = MakeTaps(hn::MulAdd(hn::Set(d, p.offsets[i]), r, xv), coc.width);
        V s[3];
        for (int ch = 0; ch < 3; ++ch) s[ch] = Lerp(in.c[ch].row(y), t.i0, t.i1, t.f);
        for (int c = 0; c < C; ++c) {
          const V wr = hn::Set(d, p.x_re[c][i]), wi = hn::Set(d, p.x_im[c][i]);
          for (int ch = 0; ch < 3; ++ch) {
            re[c][ch] = hn::MulAdd(wr, s[ch], re[c][ch]);
            im[c][ch] = hn::MulAdd(wi, s[ch], im[c][ch]);
          }
        }
      }
      for (int c = 0; c < C; ++c)
        for (int ch = 0; ch < 3; ++ch) {
          hn::StoreU(re[c][ch], d, out[circ_plane(c, ch, 0)].row(y) + x);
          hn::StoreU(im[c][ch], d, out[circ_plane(c, ch, 1)].row(y) + x);
        }
    }
    for (; x < coc.width; ++x) ref::circ_x(p, in, coc, out, x, y);
  }
}

template <int C>
void CircYRowsT(const CircularParams& p, const ConstImageView* in, ConstImageView coc,
                const RgbView& out, int y0, int y1) {
  const D d;
  const int n = static_cast<int>(hn::Lanes(d));
  bool simd = true;
  for (int k = 1; k < 6 * C; ++k) simd = simd && in[k].stride == in[0].stride;
  for (int y = y0; y < y1; ++y) {
    int x = 0;
    for (; simd && x + n <= coc.width; x += n) {
      const V r = RadiusQuarterRes(hn::LoadU(d, coc.row(y) + x));
      const V yv = hn::Set(d, static_cast<float>(y));
      V acc[3] = {hn::Zero(d), hn::Zero(d), hn::Zero(d)};
      for (int i = 0; i < p.taps; ++i) {
        const Taps t = MakeTaps(hn::MulAdd(hn::Set(d, p.offsets[i]), r, yv), coc.height);
        VI i0, i1;
        ColumnIndices(t, in[0].stride, x, i0, i1);
        for (int c = 0; c < C; ++c) {
          const V wr = hn::Set(d, p.y_re[c][i]), wi = hn::Set(d, p.y_im[c][i]);
          for (int ch = 0; ch < 3; ++ch) {
            acc[ch] = hn::MulAdd(wr, Lerp(in[circ_plane(c, ch, 0)].data, i0, i1, t.f), acc[ch]);
            acc[ch] = hn::MulAdd(wi, Lerp(in[circ_plane(c, ch, 1)].data, i0, i1, t.f), acc[ch]);
          }
        }
      }
      for (int ch = 0; ch < 3; ++ch)
        hn::StoreU(hn::Max(acc[ch], hn::Zero(d)), d, out.c[ch].row(y) + x);
    }
    for (; x < coc.width; ++x) ref::circ_y(p, in, coc, out, x, y);
  }
}

void CircXRows(const CircularParams& p, const ConstRgbView& in, ConstImageView coc,
               const ImageView* out, int y0, int y1) {
  switch (p.components) {
    case 1: return CircXRowsT<1>(p, in, coc, out, y0, y1);
    case 2: return CircXRowsT<2>(p, in, coc, out, y0, y1);
    case 3: return CircXRowsT<3>(p, in, coc, out, y0, y1);
    case 4: return CircXRowsT<4>(p, in, coc, out, y0, y1);
    case 5: return CircXRowsT<5>(p, in, coc, out, y0, y1);
    default: return CircXRowsT<6>(p, in, coc, out, y0, y1);
  }
}

void CircYRows(const CircularParams& p, const ConstImageView* in, ConstImageView coc,
               const RgbView& out, int y0, int y1) {
  switch (p.components) {
    case 1: return CircYRowsT<1>(p, in, coc, out, y0, y1);
    case 2: return CircYRowsT<2>(p, in, coc, out, y0, y1);
    case 3: return CircYRowsT<3>(p, in, coc, out, y0, y1);
    case 4: return CircYRowsT<4>(p, in, coc, out, y0, y1);
    case 5: return CircYRowsT<5>(p, in, coc, out, y0, y1);
    default: return CircYRowsT<6>(p, in, coc, out, y0, y1);
  }
}

void CompositeRows(const ConstRgbView& color, ConstImageView coc, const ConstRgbView& blurred,
                   const RgbView& out, int y0, int y1) {
  const D d;
  const int n = static_cast<int>(hn::Lanes(d));
  const ConstImageView b0 = blurred.c[0];
  const bool simd = SameLayout(b0, blurred.c[1]) && SameLayout(b0, blurred.c[2]);
  const V one = hn::Set(d, 1.0f), half = hn::Set(d, 0.5f);
  for (int y = y0; y < y1; ++y) {
    int x = 0;
    const V hy = hn::Set(d, y * 0.5f - 0.25f);
    for (; simd && x + n <= coc.width; x += n) {
      const V hx = hn::Iota(d, static_cast<float>(x)) * half - hn::Set(d, 0.25f);
      const Bilinear b = MakeBilinear(hx, hy, b0.width, b0.height, b0.stride);
      const V a = hn::Min(hn::Max((hn::Abs(hn::LoadU(d, coc.row(y) + x)) - one) * half, hn::Zero(d)), one);
      const V keep = one - a;
      for (int ch = 0; ch < 3; ++ch) {
        const V sharp = hn::LoadU(d, color.c[ch].row(y) + x);
        hn::StoreU(hn::MulAdd(SampleBilinear(blurred.c[ch].data, b), a, sharp * keep), d,
                   out.c[ch].row(y) + x);
      }
    }
    for (; x < coc.width; ++x) ref::composite(color, coc, blurred, out, x, y);
  }
}

const PassKernels kTable{CocRows,    DownsampleRows, PoissonRows, GaussXRows,
                         GaussYRows, CircXRows,      CircYRows,   CompositeRows};

}  // namespace HWY_NAMESPACE
}  // namespace postfx
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace postfx {

const PassKernels* simd_passes(std::int64_t target) {
#if HWY_TARGETS & HWY_SCALAR
  if (target == HWY_SCALAR) return &N_SCALAR::kTable;
#endif
#if HWY_TARGETS & HWY_SSE4
  if (target == HWY_SSE4) return &N_SSE4::kTable;
#endif
#if HWY_TARGETS & HWY_AVX2
  if (target == HWY_AVX2) return &N_AVX2::kTable;
#endif
#if HWY_TARGETS & HWY_AVX3
  if (target == HWY_AVX3) return &N_AVX3::kTable;
#endif
  (void)target;
  return nullptr;
}

std::int64_t simd_supported_targets() { return hwy::SupportedTargets(); }

}  // namespace postfx
#endif  // HWY_ONCE
