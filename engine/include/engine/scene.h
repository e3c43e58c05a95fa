// What the renderer draws: a glTF scene flattened into world space. The loader resolves the
// node hierarchy once, so every mesh here is already placed; the renderer never walks nodes.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "base/export.h"

namespace engine {

// A bad or unreadable scene file. The message names the problem (and the glTF object).
class BOKEH_API SceneError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Pixels as stored in the file: 8-bit RGBA, sRGB-encoded colour (glTF base colour and
// emissive textures are sRGB), alpha linear. The renderer decodes and builds mipmaps.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgba;  // width * height * 4, row 0 at the top (v = 0)
  std::string name;
};

enum class Wrap { Repeat, ClampToEdge, MirroredRepeat };

struct Sampler {
  Wrap wrap_s = Wrap::Repeat;
  Wrap wrap_t = Wrap::Repeat;
  bool mag_linear = true;  // magnification: bilinear, else nearest
  bool min_linear = true;  // minification within a level: bilinear, else nearest
  bool mipmaps = true;     // minification uses the mip chain (trilinear when min_linear)
};

struct Texture {
  int image = -1;  // index into Scene::images
  Sampler sampler;
};

// A texture slot of a material; texture < 0 means none. Only TEXCOORD_0 is modelled.
struct TextureRef {
  int texture = -1;
};

enum class AlphaMode { Opaque, Mask, Blend };

struct Material {
  glm::vec4 base_color{1.0f};  // linear RGBA factor
  TextureRef base_color_texture;
  glm::vec3 emissive{0.0f};  // linear, already multiplied by KHR_materials_emissive_strength
  TextureRef emissive_texture;
  AlphaMode alpha_mode = AlphaMode::Opaque;  // Blend is drawn as Opaque (one warning)
  float alpha_cutoff = 0.5f;
  bool double_sided = false;
  std::string name;
};

// One glTF primitive in world space, always as an indexed triangle list (strips and fans
// are converted; points and lines are dropped with a warning).
struct Mesh {
  std::vector<glm::vec3> positions;    // world space, metres
  std::vector<glm::vec3> normals;      // world space, unit length; generated when missing
  std::vector<glm::vec2> uvs;          // TEXCOORD_0, empty when absent
  std::vector<std::uint32_t> indices;  // 3 per triangle, each < positions.size()
  int material = -1;                   // index into Scene::materials; -1: the default material
  std::string name;
};

enum class LightType { Directional, Point, Spot };

// KHR_lights_punctual, in world space. Intensity units follow the extension: lux for
// directional lights, candela for point and spot lights.
struct Light {
  LightType type = LightType::Point;
  glm::vec3 color{1.0f};
  float intensity = 1.0f;
  glm::vec3 position{0.0f};
  glm::vec3 direction{0.0f, 0.0f, -1.0f};  // where the light travels (node's -Z)
  float range = 0.0f;                      // 0: unlimited
  float inner_cone = 0.0f;                 // radians, spot only
  float outer_cone = 0.7853982f;           // radians, spot only
  std::string name;
};

// A perspective camera in world space.
struct Camera {
  glm::vec3 position{0.0f};
  glm::vec3 forward{0.0f, 0.0f, -1.0f};  // unit
  glm::vec3 up{0.0f, 1.0f, 0.0f};        // unit, orthogonal to forward
  float yfov = 0.8f;                     // vertical field of view, radians
  float aspect = 0.0f;                   // width / height; 0: take the image's
  float znear = 0.05f;                   // metres
  float zfar = std::numeric_limits<float>::infinity();
  std::string name;
};

struct Scene {
  std::vector<Image> images;
  std::vector<Texture> textures;
  std::vector<Material> materials;
  std::vector<Mesh> meshes;
  std::vector<Light> lights;
  std::optional<Camera> camera;       // the first camera found in the default scene's nodes
  std::vector<std::string> warnings;  // one line per feature the renderer ignores

  std::size_t triangle_count() const {
    std::size_t n = 0;
    for (const Mesh& m : meshes) n += m.indices.size() / 3;
    return n;
  }
};

// Limits on the images a scene names, checked from the encoded header before any pixel is
// decoded, so a small file cannot claim a frame-sized allocation.
inline constexpr int kMaxTextureSide = 16384;
inline constexpr long long kMaxTexturePixels = 1LL << 26;       // 64 Mpx, 256 MiB as RGBA8
inline constexpr long long kMaxSceneTexturePixels = 1LL << 28;  // all of a scene's images

struct LoadOptions {
  // Off: buffer and image URIs must stay inside the scene's folder (no '..' escape, absolute
  // path, file: URI or symlink leading out); a file from the internet reads nothing else.
  bool allow_outside_paths = false;
};

// Loads a .gltf (with external or data-URI buffers and images) or .glb file. Throws
// SceneError with a message naming the problem on any malformed or inconsistent input; every
// index and accessor range is checked before it is read.
BOKEH_API Scene load_gltf(const std::string& path, const LoadOptions& options = {});

}  // namespace engine
