// Builds a tinygltf::Model piece by piece (geometry, materials, textures, nodes, a camera,
// KHR_lights_punctual lights) and writes it as one self-contained .glb: all vertex data and
// the PNG images live in the binary chunk.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <tiny_gltf.h>
#include <glm/glm.hpp>

#include "mesh.h"
#include "textures.h"

namespace scenes {

struct MaterialDesc {
  std::string name;
  glm::vec4 base_color{1.0f};   // linear RGBA factor
  int base_color_texture = -1;  // from add_texture
  float metallic = 0.0f;
  float roughness = 0.8f;
  glm::vec3 emissive{0.0f};  // linear; components above 1 become emissive_strength
  bool alpha_mask = false;   // alphaMode MASK with alpha_cutoff (cut-outs)
  float alpha_cutoff = 0.5f;
  bool double_sided = false;  // cloth, leaves, fence wire
};

// Accessors of one uploaded MeshData, which several primitives may share.
struct Geometry {
  int positions = -1, normals = -1, uvs = -1, indices = -1;
  std::size_t triangles = 0;
};

struct Primitive {
  Geometry geometry;
  int material = -1;
};

struct SceneStats {
  std::size_t triangles = 0;  // as drawn: each node counts its mesh's triangles
  std::size_t materials = 0;
  std::size_t lights = 0;
  std::size_t textures = 0;
  std::size_t nodes = 0;
};

class GltfBuilder {
 public:
  explicit GltfBuilder(const std::string& scene_name);

  // Uploads vertex and index data. with_uvs = false leaves TEXCOORD_0 out (untextured).
  Geometry add_geometry(const MeshData& mesh, bool with_uvs = true);
  // An embedded PNG texture with the shared sampler (REPEAT, trilinear minification), named
  // `name` (default: the image's own name).
  int add_texture(const Rgba8Image& image, const std::string& name = "");
  int add_material(const MaterialDesc& desc);
  int add_mesh(const std::string& name, const std::vector<Primitive>& primitives);
  // Uploads mesh and adds it as a one-primitive mesh on a node at the origin.
  int add_object(const std::string& name, const MeshData& mesh, int material,
                 const glm::mat4& transform = glm::mat4(1.0f));
  // A root node showing `mesh`; returns the node index.
  int add_node(const std::string& name, int mesh, const glm::mat4& transform = glm::mat4(1.0f));

  // A perspective camera at position looking at target (the node's -Z), aspect 16:9, no
  // zfar (infinite projection).
  void add_camera(const std::string& name, const glm::vec3& position, const glm::vec3& target,
                  float yfov);
  // KHR_lights_punctual. Directional: lux; point and spot: candela.
  void add_directional_light(const std::string& name, const glm::vec3& colour, float intensity,
                             const glm::vec3& direction);
  void add_point_light(const std::string& name, const glm::vec3& colour, float intensity,
                       const glm::vec3& position, float range = 0.0f);
  void add_spot_light(const std::string& name, const glm::vec3& colour, float intensity,
                      const glm::vec3& position, const glm::vec3& direction, float inner_cone,
                      float outer_cone, float range = 0.0f);

  const SceneStats& stats() const { return stats_; }
  // Writes the binary glTF; false with *error set on failure.
  bool write_glb(const std::string& path, std::string* error);

 private:
  int add_buffer_view(const void* data, std::size_t bytes, int target);
  int add_light_node(const std::string& name, const tinygltf::Light& light,
                     const glm::vec3& position, const glm::vec3& direction);
  void use_extension(const std::string& name);

  tinygltf::Model model_;
  std::vector<std::size_t> mesh_triangles_;  // per glTF mesh, for the stats
  int sampler_ = -1;
  SceneStats stats_;
};

}  // namespace scenes
