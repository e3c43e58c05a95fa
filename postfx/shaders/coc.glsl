// CoC pass, one full-res pixel: the signed CoC in pixels from the depth in metres.
// Expects: u_cocModel (0 thin lens, 1 the seed's focal range), u_scalePx, u_focusM,
// u_focalRangeM, u_maxCocPx.
// NaN or negative depth (no surface in front of the lens) is taken as sky, what a cleared
// depth buffer holds: the CoC of +inf depth, chosen by a select so good depth keeps its bits.
float cocPixel(float depthM) {
  float c = u_cocModel == 0 ? cocThinLensPx(depthM, u_scalePx, u_focusM, u_maxCocPx)
                            : cocFocalRangePx(depthM, u_focusM, u_focalRangeM, u_maxCocPx);
  float sky = u_cocModel == 0 ? clamp(u_scalePx, -u_maxCocPx, u_maxCocPx) : u_maxCocPx;
  return depthM >= 0.0f ? c : sky;
}
