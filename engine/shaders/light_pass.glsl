// The light pass, one pixel, on light_common.glsl; shared like it (GL and the C++ reference).

// One lit pixel. ray: the view ray through the pixel centre with unit forward component, so
// the surface is at eye + depthM * ray. sky != 0 where nothing was drawn. Expects:
// lightCount(), lightAt(int).
vec3 litPixel(vec3 eye, vec3 ray, float depthM, int sky, vec3 albedo, vec3 normal, vec3 emissive,
              LightEnvironment env) {
  float invRay = inversesqrt(dot(ray, ray));
  if (sky != 0) return skyRadiance(ray.y * invRay, env);
  // Hemispheric ambient: ground below, zenith above, blended by the normal's height.
  float upT = normal.y * 0.5f + 0.5f;
  vec3 colour = albedo * (env.ambient * env.exposure * (upT * (env.skyZenith - env.ground) +
                                                        env.ground)) +
                emissive;
  vec3 position = eye + depthM * ray;
  vec3 toViewer = -ray * invRay;
  for (int i = 0; i < lightCount(); ++i)
    colour += punctualRadiance(lightAt(i), position, normal, toViewer, albedo);
  return colour;
}
