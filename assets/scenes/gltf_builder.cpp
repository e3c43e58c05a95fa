#include "gltf_builder.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>

#include <glm/gtc/quaternion.hpp>

namespace scenes {

namespace {

// The double nearest the float's shortest decimal form, so the JSON says 0.7, not
// 0.699999988079071.
double tidy(float f) {
  char text[32];
  const char* end = std::to_chars(text, text + sizeof(text), f).ptr;
  double d = f;
  std::from_chars(text, end, d);  // locale-independent, unlike strtod
  return d;
}

std::vector<double> to_doubles(const float* v, int n) {
  std::vector<double> out;
  for (int i = 0; i < n; ++i) out.push_back(tidy(v[i]));
  return out;
}

std::vector<double> column_major(const glm::mat4& m) {
  std::vector<double> out;
  for (int c = 0; c < 4; ++c) {
    for (int r = 0; r < 4; ++r) out.push_back(tidy(m[c][r]));
  }
  return out;
}

// The rotation that turns a node's -Z into `forward` with its +Y as close to `up` as can be.
glm::quat orientation(const glm::vec3& forward, const glm::vec3& up) {
  const glm::vec3 f = glm::normalize(forward);
  glm::vec3 reference = up;
  if (std::abs(glm::dot(f, glm::normalize(up))) > 0.999f) reference = glm::vec3(0.0f, 0.0f, -1.0f);
  const glm::vec3 right = glm::normalize(glm::cross(f, reference));
  const glm::vec3 true_up = glm::cross(right, f);
  return glm::normalize(glm::quat_cast(glm::mat3(right, true_up, -f)));
}

std::vector<double> quat_xyzw(const glm::quat& q) {
  return {tidy(q.x), tidy(q.y), tidy(q.z), tidy(q.w)};
}

std::uint32_t read_u32(const std::string& s, std::size_t at) {
  std::uint32_t v;
  std::memcpy(&v, s.data() + at, 4);
  return v;  // GLB is little-endian, as is every machine this builds on
}
void write_u32(std::string& s, std::size_t at, std::uint32_t v) {
  std::memcpy(s.data() + at, &v, 4);
}

// tinygltf 2.7.0 always writes a perspective camera's "zfar", as 0 when unset, but the spec
// requires zfar > 0 when present and reads an absent zfar as an infinite projection. Remove
// the zero entries from the GLB's JSON chunk and fix the chunk and file lengths.
bool drop_zero_zfar(std::string& glb, std::string* error) {
  constexpr std::uint32_t kJsonChunk = 0x4E4F534A;
  if (glb.size() < 20 || glb.compare(0, 4, "glTF") != 0 || read_u32(glb, 16) != kJsonChunk) {
    *error = "tinygltf wrote an unexpected GLB layout";
    return false;
  }
  const std::uint32_t json_length = read_u32(glb, 12);
  std::string json = glb.substr(20, json_length);
  const std::string rest = glb.substr(20 + json_length);
  // The writer sorts keys, so a camera's "zfar" is always followed by its "znear"; matching
  // both cannot hit a non-zero zfar such as 0.05.
  std::size_t removed = 0;
  for (const std::string zero : {"\"zfar\":0.0,", "\"zfar\":0,"}) {
    for (std::size_t at; (at = json.find(zero + "\"znear\"")) != std::string::npos; ++removed) {
      json.erase(at, zero.size());
    }
  }
  if (removed == 0) return true;
  while (json.size() % 4 != 0) json.push_back(' ');  // chunks are 4-byte aligned, space-padded
  std::string out = glb.substr(0, 20) + json + rest;
  write_u32(out, 8, static_cast<std::uint32_t>(out.size()));
  write_u32(out, 12, static_cast<std::uint32_t>(json.size()));
  glb = std::move(out);
  return true;
}

}  // namespace

GltfBuilder::GltfBuilder(const std::string& scene_name) {
  model_.asset.version = "2.0";
  model_.asset.generator = "bokeh make_scenes";
  model_.buffers.emplace_back();
  tinygltf::Scene scene;
  scene.name = scene_name;
  model_.scenes.push_back(scene);
  model_.defaultScene = 0;

  // One sampler for everything: the scenes tile their textures, and trilinear minification
  // is what a renderer needs to not alias on the far floor.
  tinygltf::Sampler sampler;
  sampler.name = "repeat_trilinear";
  sampler.magFilter = TINYGLTF_TEXTURE_FILTER_LINEAR;
  sampler.minFilter = TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_LINEAR;
  sampler.wrapS = TINYGLTF_TEXTURE_WRAP_REPEAT;
  sampler.wrapT = TINYGLTF_TEXTURE_WRAP_REPEAT;
  model_.samplers.push_back(sampler);
  sampler_ = 0;
}

int GltfBuilder::add_buffer_view(const void* data, std::size_t bytes, int target) {
  std::vector<unsigned char>& buffer = model_.buffers[0].data;
  while (buffer.size() % 4 != 0) buffer.push_back(0);  // every component type aligned
  tinygltf::BufferView view;
  view.buffer = 0;
  view.byteOffset = buffer.size();
  view.byteLength = bytes;
  view.target = target;
  const auto* p = static_cast<const unsigned char*>(data);
  buffer.insert(buffer.end(), p, p + bytes);
  model_.bufferViews.push_back(view);
  return static_cast<int>(model_.bufferViews.size() - 1);
}

Geometry GltfBuilder::add_geometry(const MeshData& mesh, bool with_uvs) {
  Geometry g;
  g.triangles = mesh.triangle_count();
  const std::size_t count = mesh.vertex_count();
  auto add_accessor = [&](int view, int component, int type, std::size_t n) {
    tinygltf::Accessor a;
    a.bufferView = view;
    a.byteOffset = 0;
    a.componentType = component;
    a.type = type;
    a.count = n;
    model_.accessors.push_back(a);
    return static_cast<int>(model_.accessors.size() - 1);
  };

  g.positions = add_accessor(add_buffer_view(mesh.positions.data(), count * sizeof(glm::vec3),
                                             TINYGLTF_TARGET_ARRAY_BUFFER),
                             TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, count);
  const Bounds b = bounds_of(mesh);
  model_.accessors[static_cast<std::size_t>(g.positions)].minValues = to_doubles(&b.lo.x, 3);
  model_.accessors[static_cast<std::size_t>(g.positions)].maxValues = to_doubles(&b.hi.x, 3);

  g.normals = add_accessor(
      add_buffer_view(mesh.normals.data(), count * sizeof(glm::vec3), TINYGLTF_TARGET_ARRAY_BUFFER),
      TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, count);
  if (with_uvs) {
    g.uvs = add_accessor(
        add_buffer_view(mesh.uvs.data(), count * sizeof(glm::vec2), TINYGLTF_TARGET_ARRAY_BUFFER),
        TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC2, count);
  }

  // 16-bit indices where they suffice: half the index bytes for most objects.
  if (count <= std::numeric_limits<std::uint16_t>::max()) {
    std::vector<std::uint16_t> narrow(mesh.indices.begin(), mesh.indices.end());
    g.indices = add_accessor(
        add_buffer_view(narrow.data(), narrow.size() * 2, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER),
        TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, TINYGLTF_TYPE_SCALAR, narrow.size());
  } else {
    g.indices = add_accessor(add_buffer_view(mesh.indices.data(), mesh.indices.size() * 4,
                                             TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER),
                             TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TYPE_SCALAR,
                             mesh.indices.size());
  }
  return g;
}

int GltfBuilder::add_texture(const Rgba8Image& image, const std::string& name) {
  const std::vector<std::uint8_t> png = encode_png(image);
  tinygltf::Image img;
  img.name = name.empty() ? image.name : name;
  img.mimeType = "image/png";
  img.bufferView = add_buffer_view(png.data(), png.size(), 0);  // images have no target
  img.width = image.width;
  img.height = image.height;
  img.component = 4;
  img.bits = 8;
  img.pixel_type = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
  model_.images.push_back(img);

  tinygltf::Texture texture;
  texture.name = img.name;
  texture.source = static_cast<int>(model_.images.size() - 1);
  texture.sampler = sampler_;
  model_.textures.push_back(texture);
  stats_.textures = model_.textures.size();
  return static_cast<int>(model_.textures.size() - 1);
}

int GltfBuilder::add_material(const MaterialDesc& desc) {
  tinygltf::Material m;
  m.name = desc.name;
  m.pbrMetallicRoughness.baseColorFactor = to_doubles(&desc.base_color.x, 4);
  m.pbrMetallicRoughness.baseColorTexture.index = desc.base_color_texture;
  m.pbrMetallicRoughness.metallicFactor = tidy(desc.metallic);
  m.pbrMetallicRoughness.roughnessFactor = tidy(desc.roughness);
  const float peak = std::max({desc.emissive.r, desc.emissive.g, desc.emissive.b});
  if (peak > 1.0f) {
    // emissiveFactor is limited to [0, 1]; the HDR multiplier goes in the extension.
    const glm::vec3 factor = desc.emissive / peak;
    m.emissiveFactor = to_doubles(&factor.x, 3);
    tinygltf::Value::Object strength;
    strength["emissiveStrength"] = tinygltf::Value(tidy(peak));
    m.extensions["KHR_materials_emissive_strength"] = tinygltf::Value(std::move(strength));
    use_extension("KHR_materials_emissive_strength");
  } else {
    m.emissiveFactor = to_doubles(&desc.emissive.x, 3);
  }
  m.alphaMode = desc.alpha_mask ? "MASK" : "OPAQUE";
  m.alphaCutoff = tidy(desc.alpha_cutoff);
  m.doubleSided = desc.double_sided;
  model_.materials.push_back(m);
  stats_.materials = model_.materials.size();
  return static_cast<int>(model_.materials.size() - 1);
}

int GltfBuilder::add_mesh(const std::string& name, const std::vector<Primitive>& primitives) {
  tinygltf::Mesh mesh;
  mesh.name = name;
  std::size_t triangles = 0;
  for (const Primitive& p : primitives) {
    tinygltf::Primitive prim;
    prim.attributes["POSITION"] = p.geometry.positions;
    prim.attributes["NORMAL"] = p.geometry.normals;
    if (p.geometry.uvs >= 0) prim.attributes["TEXCOORD_0"] = p.geometry.uvs;
    prim.indices = p.geometry.indices;
    prim.material = p.material;
    prim.mode = TINYGLTF_MODE_TRIANGLES;
    mesh.primitives.push_back(prim);
    triangles += p.geometry.triangles;
  }
  model_.meshes.push_back(mesh);
  mesh_triangles_.push_back(triangles);
  return static_cast<int>(model_.meshes.size() - 1);
}

int GltfBuilder::add_object(const std::string& name, const MeshData& mesh, int material,
                            const glm::mat4& transform) {
  const bool textured = material >= 0 && model_.materials[static_cast<std::size_t>(material)]
                                                 .pbrMetallicRoughness.baseColorTexture.index >= 0;
  const Geometry g = add_geometry(mesh, textured);
  return add_node(name, add_mesh(name, {{g, material}}), transform);
}

int GltfBuilder::add_node(const std::string& name, int mesh, const glm::mat4& transform) {
  tinygltf::Node node;
  node.name = name;
  node.mesh = mesh;
  if (transform != glm::mat4(1.0f)) node.matrix = column_major(transform);
  model_.nodes.push_back(node);
  const int index = static_cast<int>(model_.nodes.size() - 1);
  model_.scenes[0].nodes.push_back(index);
  if (mesh >= 0) stats_.triangles += mesh_triangles_[static_cast<std::size_t>(mesh)];
  stats_.nodes = model_.nodes.size();
  return index;
}

void GltfBuilder::add_camera(const std::string& name, const glm::vec3& position,
                             const glm::vec3& target, float yfov) {
  tinygltf::Camera camera;
  camera.name = name;
  camera.type = "perspective";
  camera.perspective.yfov = tidy(yfov);
  camera.perspective.aspectRatio = 16.0 / 9.0;
  camera.perspective.znear = 0.05;
  camera.perspective.zfar = 0.0;  // none: removed from the file by drop_zero_zfar
  model_.cameras.push_back(camera);

  tinygltf::Node node;
  node.name = name;
  node.camera = static_cast<int>(model_.cameras.size() - 1);
  node.translation = to_doubles(&position.x, 3);
  node.rotation = quat_xyzw(orientation(target - position, glm::vec3(0.0f, 1.0f, 0.0f)));
  model_.nodes.push_back(node);
  // The camera goes first in the scene so that "the first camera" is never ambiguous.
  model_.scenes[0].nodes.insert(model_.scenes[0].nodes.begin(),
                                static_cast<int>(model_.nodes.size() - 1));
  stats_.nodes = model_.nodes.size();
}

int GltfBuilder::add_light_node(const std::string& name, const tinygltf::Light& light,
                                const glm::vec3& position, const glm::vec3& direction) {
  model_.lights.push_back(light);
  use_extension("KHR_lights_punctual");
  tinygltf::Node node;
  node.name = name;
  if (position != glm::vec3(0.0f)) node.translation = to_doubles(&position.x, 3);
  if (glm::length(direction) > 0.0f) {
    node.rotation = quat_xyzw(orientation(direction, glm::vec3(0.0f, 1.0f, 0.0f)));
  }
  // tinygltf 2.7.0's Node has no light field: the reference goes in the node's extensions.
  tinygltf::Value::Object ref;
  ref["light"] = tinygltf::Value(static_cast<int>(model_.lights.size() - 1));
  node.extensions["KHR_lights_punctual"] = tinygltf::Value(std::move(ref));
  model_.nodes.push_back(node);
  const int index = static_cast<int>(model_.nodes.size() - 1);
  model_.scenes[0].nodes.push_back(index);
  stats_.lights = model_.lights.size();
  stats_.nodes = model_.nodes.size();
  return index;
}

void GltfBuilder::add_directional_light(const std::string& name, const glm::vec3& colour,
                                        float intensity, const glm::vec3& direction) {
  tinygltf::Light light;
  light.name = name;
  light.type = "directional";
  light.color = to_doubles(&colour.x, 3);
  light.intensity = tidy(intensity);
  add_light_node(name, light, glm::vec3(0.0f), direction);
}

void GltfBuilder::add_point_light(const std::string& name, const glm::vec3& colour, float intensity,
                                  const glm::vec3& position, float range) {
  tinygltf::Light light;
  light.name = name;
  light.type = "point";
  light.color = to_doubles(&colour.x, 3);
  light.intensity = tidy(intensity);
  light.range = tidy(range);
  add_light_node(name, light, position, glm::vec3(0.0f));
}

void GltfBuilder::add_spot_light(const std::string& name, const glm::vec3& colour, float intensity,
                                 const glm::vec3& position, const glm::vec3& direction,
                                 float inner_cone, float outer_cone, float range) {
  tinygltf::Light light;
  light.name = name;
  light.type = "spot";
  light.color = to_doubles(&colour.x, 3);
  light.intensity = tidy(intensity);
  light.range = tidy(range);
  light.spot.innerConeAngle = tidy(inner_cone);
  light.spot.outerConeAngle = tidy(outer_cone);
  add_light_node(name, light, position, direction);
}

void GltfBuilder::use_extension(const std::string& name) {
  auto& used = model_.extensionsUsed;
  if (std::find(used.begin(), used.end(), name) == used.end()) used.push_back(name);
}

bool GltfBuilder::write_glb(const std::string& path, std::string* error) {
  model_.buffers[0].data.resize((model_.buffers[0].data.size() + 3) / 4 * 4, 0);
  tinygltf::TinyGLTF writer;
  std::ostringstream stream;
  if (!writer.WriteGltfSceneToStream(&model_, stream, /*prettyPrint=*/false,
                                     /*writeBinary=*/true)) {
    *error = "tinygltf could not serialise the model";
    return false;
  }
  std::string glb = stream.str();
  if (!drop_zero_zfar(glb, error)) return false;
  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  file.write(glb.data(), static_cast<std::streamsize>(glb.size()));
  file.close();
  if (!file) {
    *error = "cannot write " + path;
    return false;
  }
  return true;
}

}  // namespace scenes
