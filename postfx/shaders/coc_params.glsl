// The CoC pass's parameters, declared once for both sides: inside the GL path's std140 uniform
// block in coc.comp, and inside the C++ struct (postfx::CocParams, src/passes.h) that the CPU
// passes read and the GL path uploads into that block byte for byte. Scalars only, so std140
// and C++ lay them out alike (4 bytes each, in order).
int u_cocModel;       // 0 thin lens, 1 the seed's focal range
float u_scalePx;      // thin lens: the CoC of a point at infinity, full-res px (common.glsl)
float u_focusM;       // focus distance, m
float u_focalRangeM;  // focal range: distance from the focus plane to full blur, m
float u_maxCocPx;     // CoC diameter clamp, full-res px
// The aperture's shape (base::Aperture; aperture.glsl draws it)
int u_apertureBlades;      // 0 a circle, else a regular polygon of this many corners
float u_apertureRotation;  // radians, counter-clockwise
float u_apertureRatio;     // the horizontal squeeze, >= 1
