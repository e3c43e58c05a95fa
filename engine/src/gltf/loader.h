// The glTF loader's internal interface: what its five parts (file.cpp, accessors.cpp,
// materials.cpp, meshes.cpp, nodes.cpp) share. load_gltf (engine/scene.h) is in nodes.cpp.
//
// tinygltf parses the JSON and loads buffers and images, but it checks few indices and ranges,
// so everything the loader reads is validated first: every index, every accessor range
// (with overflow-checked arithmetic), every count. The GLB container and the JSON nesting are
// checked before tinygltf sees them, because tinygltf trusts them in ways that can read out of
// bounds or recurse without limit.
//
// Choices where the spec leaves room or the input is broken:
//  - Sparse accessors are supported (on a zero-filled or buffer-backed base).
//  - Triangles that touch a NaN or infinite world-space position are dropped (one warning);
//    such vertices are removed, so every emitted position is finite.
//  - extensionsRequired naming an extension that only changes shading (KHR_materials_*,
//    KHR_texture_transform) gives a warning: the scene still draws, just plainer. Any other
//    unsupported required extension (compression, quantization, texture formats) is an
//    error: without it the geometry or images cannot be read at all.
//  - 16-bit images are converted down to 8 bits per channel (rounded).
//  - Missing normals are generated smooth and area-weighted over shared vertices (the spec
//    suggests flat normals; smooth ones look better on the curved meshes games export
//    without normals). A degenerate vertex gets +Y.
//  - Invalid sampler enums and alpha modes fall back to the defaults with a warning.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include <tiny_gltf.h>
#include <glm/glm.hpp>

#include "engine/scene.h"

namespace engine::gltf {

// Limits that no real game asset reaches; they keep a hostile file from making us allocate
// without bound (a count of 2^31 zero-filled elements, a tree of instances, ...).
inline constexpr std::size_t kMaxAccessorCount = std::size_t{1} << 26;
inline constexpr std::size_t kMaxSceneVertices = std::size_t{1} << 26;
inline constexpr std::size_t kMaxSceneIndices = std::size_t{3} << 26;
inline constexpr int kMaxJsonDepth = 256;

[[noreturn]] inline void Fail(const std::string& message) {
  throw SceneError(message);
}

inline std::string Named(const std::string& kind, std::size_t index, const std::string& name) {
  std::string label = kind + " " + std::to_string(index);
  if (!name.empty()) label += " ('" + name + "')";
  return label;
}

inline bool CheckedMul(std::size_t a, std::size_t b, std::size_t* out) {
  return !__builtin_mul_overflow(a, b, out);
}
inline bool CheckedAdd(std::size_t a, std::size_t b, std::size_t* out) {
  return !__builtin_add_overflow(a, b, out);
}

// Collects Scene::warnings, one line per distinct message (the messages name features, not
// objects, so a file with a thousand skinned meshes gives one skin warning).
class Warnings {
 public:
  explicit Warnings(std::vector<std::string>* out) : out_(out) {}
  void Add(const std::string& message) {
    if (seen_.insert(message).second) out_->push_back(message);
  }

 private:
  std::vector<std::string>* out_;
  std::set<std::string> seen_;
};

// file.cpp: reading the file and checking what tinygltf would trust.
tinygltf::Model ParseWithTinyGltf(const std::filesystem::path& path, const LoadOptions& options);
// tinygltf's error text on one line.
std::string Trimmed(std::string text);

// accessors.cpp: validation and decoding.
struct ByteSpan {
  const unsigned char* data = nullptr;
  std::size_t size = 0;
};

// All buffer views, checked against their buffers once.
std::vector<ByteSpan> ValidateBufferViews(const tinygltf::Model& model);

// What an attribute or index accessor may contain.
struct AccessorRule {
  int type;                          // TINYGLTF_TYPE_*
  std::vector<int> component_types;  // allowed TINYGLTF_COMPONENT_TYPE_*
  bool integers_must_be_normalized;  // e.g. TEXCOORD_0 bytes without normalized are invalid
};

class AccessorDecoder {
 public:
  AccessorDecoder(const tinygltf::Model& model, const std::vector<ByteSpan>& views)
      : model_(model), views_(views) {}

  // Decodes a float attribute of N components (N = 2 or 3) into glm vectors.
  template <int N>
  std::vector<glm::vec<N, float>> ReadFloats(int index, const AccessorRule& rule,
                                             const std::string& role) const;
  std::vector<std::uint32_t> ReadIndices(int index, const std::string& role) const;
  std::string Label(int index, const std::string& role) const {
    return "accessor " + std::to_string(index) + " (" + role + ")";
  }

 private:
  const tinygltf::Accessor& Validate(int index, const AccessorRule& rule,
                                     const std::string& role) const;
  // Overwrites the elements listed by a sparse accessor; `store(at, bytes)` decodes one.
  template <typename Store>
  void ApplySparse(const tinygltf::Accessor& accessor, const std::string& label,
                   std::size_t element_size, Store store) const;

  const tinygltf::Model& model_;
  const std::vector<ByteSpan>& views_;
};

// materials.cpp: images, textures, materials.
void CheckExtensions(const tinygltf::Model& model, Warnings& warnings);
std::vector<Image> DecodeImages(const tinygltf::Model& model, const std::vector<ByteSpan>& views);
// glTF texture index -> Scene texture index, or -1 where a texture was dropped.
std::vector<int> ConvertTextures(const tinygltf::Model& model, Scene& scene, Warnings& warnings);
float FiniteOrFail(double value, const std::string& what);
Material ConvertMaterial(const tinygltf::Model& model, std::size_t index,
                         const std::vector<int>& texture_map, Warnings& warnings);

// meshes.cpp: decoding, instancing.

// A primitive decoded once in its mesh's space, as a triangle list; instanced per node.
struct LocalPrimitive {
  bool decoded = false;
  bool drawable = false;
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;  // empty: generate
  std::vector<glm::vec2> uvs;
  std::vector<std::uint32_t> indices;
  int material = -1;
  std::string name;
};

LocalPrimitive DecodePrimitive(const tinygltf::Model& model, const AccessorDecoder& accessors,
                               std::size_t mesh_index, std::size_t primitive_index,
                               Warnings& warnings);
glm::vec3 ToFloat(const glm::dvec3& v);
bool IsFinite(const glm::vec3& v);
// Returns false when nothing is left to draw.
bool Instance(const LocalPrimitive& local, const glm::dmat4& world, Mesh& out, Warnings& warnings);

}  // namespace engine::gltf
