// CoC pass, one full-res pixel: the signed CoC in pixels from the depth in metres.
// Expects: u_cocModel (0 thin lens, 1 the seed's focal range), u_scalePx, u_focusM,
// u_focalRangeM, u_maxCocPx.
float cocPixel(float depthM) {
  return u_cocModel == 0 ? cocThinLensPx(depthM, u_scalePx, u_focusM, u_maxCocPx)
                         : cocFocalRangePx(depthM, u_focusM, u_focalRangeM, u_maxCocPx);
}
