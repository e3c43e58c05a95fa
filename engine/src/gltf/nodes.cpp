// The loader's fifth part: nodes, cameras and lights, and load_gltf, which runs the parts in
// order.
#include "gltf/loader.h"

#include <algorithm>
#include <cmath>
#include <new>
#include <utility>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>

namespace engine {
namespace gltf {
namespace {

glm::dmat4 LocalMatrix(const tinygltf::Node& node, const std::string& label) {
  const auto check = [&](const std::vector<double>& values, std::size_t size, const char* what) {
    if (!values.empty() && values.size() != size) {
      Fail(label + ": " + what + " has " + std::to_string(values.size()) + " numbers, expected " +
           std::to_string(size));
    }
    for (double v : values) {
      if (!std::isfinite(v)) Fail(label + ": " + what + " has a non-finite number");
    }
  };
  check(node.matrix, 16, "matrix");
  if (!node.matrix.empty()) return glm::make_mat4(node.matrix.data());  // column-major, as glTF
  check(node.translation, 3, "translation");
  check(node.rotation, 4, "rotation");
  check(node.scale, 3, "scale");
  glm::dmat4 m(1.0);
  if (!node.translation.empty()) {
    m[3] = glm::dvec4(node.translation[0], node.translation[1], node.translation[2], 1.0);
  }
  if (!node.rotation.empty()) {
    // glTF stores x, y, z, w; glm's constructor takes w first.
    glm::dquat q(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]);
    const double length = glm::length(q);
    if (length > 1e-12 && std::isfinite(length)) m *= glm::mat4_cast(q / length);
  }
  if (!node.scale.empty()) {
    m = glm::scale(m, glm::dvec3(node.scale[0], node.scale[1], node.scale[2]));
  }
  return m;
}

// Checks the node graph is a set of disjoint trees (every index in range, at most one parent,
// no cycles) and returns each node's parent (-1 for roots).
std::vector<int> ValidateHierarchy(const tinygltf::Model& model) {
  const std::size_t n = model.nodes.size();
  std::vector<int> parent(n, -1);
  for (std::size_t i = 0; i < n; ++i) {
    for (int child : model.nodes[i].children) {
      const std::string label = Named("node", i, model.nodes[i].name);
      if (child < 0 || static_cast<std::size_t>(child) >= n) {
        Fail(label + ": child node " + std::to_string(child) + " is out of range (" +
             std::to_string(n) + " nodes)");
      }
      if (static_cast<std::size_t>(child) == i) Fail(label + ": node cycle (it is its own child)");
      int& slot = parent[static_cast<std::size_t>(child)];
      if (slot != -1) {
        Fail(Named("node", static_cast<std::size_t>(child),
                   model.nodes[static_cast<std::size_t>(child)].name) +
             " has more than one parent (nodes " + std::to_string(slot) + " and " +
             std::to_string(i) + ")");
      }
      slot = static_cast<int>(i);
    }
  }
  // With one parent each, a cycle is a loop of parent links. 0: unvisited, 1: on the current
  // walk up, 2: known to reach a root.
  std::vector<std::uint8_t> state(n, 0);
  std::vector<std::size_t> walk;
  for (std::size_t start = 0; start < n; ++start) {
    walk.clear();
    for (std::size_t at = start; state[at] != 2;) {
      if (state[at] == 1) Fail(Named("node", at, model.nodes[at].name) + ": node cycle");
      state[at] = 1;
      walk.push_back(at);
      if (parent[at] < 0) break;
      at = static_cast<std::size_t>(parent[at]);
    }
    for (std::size_t visited : walk) state[visited] = 2;
  }
  return parent;
}

std::vector<int> RootNodes(const tinygltf::Model& model, const std::vector<int>& parent) {
  if (model.defaultScene >= 0 &&
      static_cast<std::size_t>(model.defaultScene) >= model.scenes.size()) {
    Fail("default scene " + std::to_string(model.defaultScene) + " is out of range (" +
         std::to_string(model.scenes.size()) + " scenes)");
  }
  if (model.scenes.empty()) {
    std::vector<int> roots;
    for (std::size_t i = 0; i < parent.size(); ++i) {
      if (parent[i] < 0) roots.push_back(static_cast<int>(i));
    }
    return roots;
  }
  const std::size_t scene_index =
      model.defaultScene >= 0 ? static_cast<std::size_t>(model.defaultScene) : 0;
  const tinygltf::Scene& scene = model.scenes[scene_index];
  const std::string label = Named("scene", scene_index, scene.name);
  std::vector<bool> listed(parent.size(), false);
  for (int node : scene.nodes) {
    if (node < 0 || static_cast<std::size_t>(node) >= parent.size()) {
      Fail(label + ": node " + std::to_string(node) + " is out of range (" +
           std::to_string(parent.size()) + " nodes)");
    }
    const auto at = static_cast<std::size_t>(node);
    if (parent[at] >= 0) {
      Fail(label + ": root node " + std::to_string(node) + " is a child of node " +
           std::to_string(parent[at]));
    }
    if (listed[at]) Fail(label + ": node " + std::to_string(node) + " is listed twice");
    listed[at] = true;
  }
  return scene.nodes;
}

glm::vec3 AxisOr(const glm::dvec3& axis, const glm::vec3& fallback) {
  const double length = glm::length(axis);
  return (std::isfinite(length) && length > 1e-12) ? glm::vec3(axis / length) : fallback;
}

Camera ToCamera(const tinygltf::Camera& source, const std::string& label, const glm::dmat4& world,
                const std::string& node_name) {
  const tinygltf::PerspectiveCamera& p = source.perspective;
  Camera camera;
  camera.name = !source.name.empty() ? source.name : node_name;
  camera.position = ToFloat(glm::dvec3(world[3]));
  if (!IsFinite(camera.position)) Fail(label + ": camera position is not finite");
  camera.forward = AxisOr(-glm::dvec3(world[2]), glm::vec3(0.0f, 0.0f, -1.0f));
  // Gram-Schmidt: the node's +Y made orthogonal to forward.
  const glm::dvec3 forward(camera.forward);
  const glm::dvec3 y(world[1]);
  glm::dvec3 up = y - glm::dot(y, forward) * forward;
  if (!(glm::length(up) > 1e-9 * std::max(1.0, glm::length(y)))) {
    // Degenerate (+Y along forward or zero): any perpendicular will do.
    up =
        glm::cross(std::fabs(forward.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 0, 1), forward);
  }
  camera.up = AxisOr(up, glm::vec3(0.0f, 1.0f, 0.0f));
  camera.yfov = FiniteOrFail(p.yfov, label + ": yfov");
  camera.znear = FiniteOrFail(p.znear, label + ": znear");
  camera.aspect = FiniteOrFail(p.aspectRatio, label + ": aspectRatio");
  if (!(camera.yfov > 0.0f) || !(camera.yfov < 3.14159f)) Fail(label + ": yfov must be in (0, pi)");
  if (!(camera.znear > 0.0f)) Fail(label + ": znear must be positive");
  if (camera.aspect < 0.0f) Fail(label + ": aspectRatio is negative");
  if (p.zfar > 0.0) {
    camera.zfar = FiniteOrFail(p.zfar, label + ": zfar");
    if (!(camera.zfar > camera.znear)) Fail(label + ": zfar must exceed znear");
  }
  return camera;
}

Light ToLight(const tinygltf::Light& source, const std::string& label, const glm::dmat4& world,
              const std::string& node_name) {
  Light light;
  light.name = !source.name.empty() ? source.name : node_name;
  if (source.type == "directional") {
    light.type = LightType::Directional;
  } else if (source.type == "point") {
    light.type = LightType::Point;
  } else if (source.type == "spot") {
    light.type = LightType::Spot;
  } else {
    Fail(label + ": unknown light type '" + source.type + "'");
  }
  if (!source.color.empty()) {
    if (source.color.size() != 3) Fail(label + ": color must have 3 numbers");
    for (int c = 0; c < 3; ++c) {
      light.color[c] = FiniteOrFail(source.color[static_cast<std::size_t>(c)], label + ": color");
    }
  }
  light.intensity = FiniteOrFail(source.intensity, label + ": intensity");
  light.range = std::max(0.0f, FiniteOrFail(source.range, label + ": range"));
  if (light.type == LightType::Spot) {
    light.inner_cone = FiniteOrFail(source.spot.innerConeAngle, label + ": innerConeAngle");
    light.outer_cone = FiniteOrFail(source.spot.outerConeAngle, label + ": outerConeAngle");
    if (!(light.inner_cone >= 0.0f && light.inner_cone <= light.outer_cone &&
          light.outer_cone <= 1.5707964f)) {
      Fail(label + ": spot cone angles must satisfy 0 <= inner <= outer <= pi/2");
    }
  }
  light.position = ToFloat(glm::dvec3(world[3]));
  if (!IsFinite(light.position)) Fail(label + ": light position is not finite");
  light.direction = AxisOr(-glm::dvec3(world[2]), glm::vec3(0.0f, 0.0f, -1.0f));
  return light;
}

// The light a node instances through KHR_lights_punctual, or -1. tinygltf 2.7.0 parses the
// root light list into Model::lights but has no Node::light; the reference stays in
// Node::extensions.
int NodeLight(const tinygltf::Model& model, const tinygltf::Node& node, const std::string& label) {
  const auto it = node.extensions.find("KHR_lights_punctual");
  if (it == node.extensions.end()) return -1;
  const tinygltf::Value& light = it->second.Get("light");
  if (!light.IsNumber()) Fail(label + ": KHR_lights_punctual has no numeric 'light'");
  if (!light.IsInt()) Fail(label + ": KHR_lights_punctual 'light' is not an integer");
  const int index = light.GetNumberAsInt();
  if (index < 0 || static_cast<std::size_t>(index) >= model.lights.size()) {
    Fail(label + ": light " + std::to_string(index) + " is out of range (" +
         std::to_string(model.lights.size()) + " lights)");
  }
  return index;
}

class SceneBuilder {
 public:
  SceneBuilder(const tinygltf::Model& model, Scene& scene, Warnings& warnings,
               const AccessorDecoder& accessors)
      : model_(model), scene_(scene), warnings_(warnings), accessors_(accessors) {
    primitives_.resize(model.meshes.size());
    for (std::size_t i = 0; i < model.meshes.size(); ++i) {
      primitives_[i].resize(model.meshes[i].primitives.size());
    }
  }

  void Walk(const std::vector<int>& roots) {
    // Iterative, so a deep chain of nodes cannot overflow the stack.
    std::vector<std::pair<int, glm::dmat4>> stack;
    for (auto root = roots.rbegin(); root != roots.rend(); ++root) {
      stack.emplace_back(*root, glm::dmat4(1.0));
    }
    while (!stack.empty()) {
      const auto [index, parent_world] = stack.back();
      stack.pop_back();
      const tinygltf::Node& node = model_.nodes[static_cast<std::size_t>(index)];
      const std::string label = Named("node", static_cast<std::size_t>(index), node.name);
      const glm::dmat4 world = parent_world * LocalMatrix(node, label);
      Visit(node, label, world);
      for (auto child = node.children.rbegin(); child != node.children.rend(); ++child) {
        stack.emplace_back(*child, world);
      }
    }
  }

 private:
  void Visit(const tinygltf::Node& node, const std::string& label, const glm::dmat4& world) {
    if (node.skin >= 0) warnings_.Add("skins are ignored; meshes are drawn in their bind pose");
    if (!node.weights.empty()) warnings_.Add("morph targets are ignored");
    if (node.mesh >= 0 || node.mesh < -1) {
      if (node.mesh < 0 || static_cast<std::size_t>(node.mesh) >= model_.meshes.size()) {
        Fail(label + ": mesh " + std::to_string(node.mesh) + " is out of range (" +
             std::to_string(model_.meshes.size()) + " meshes)");
      }
      EmitMesh(static_cast<std::size_t>(node.mesh), world);
    }
    if (node.camera >= 0 || node.camera < -1) {
      if (node.camera < 0 || static_cast<std::size_t>(node.camera) >= model_.cameras.size()) {
        Fail(label + ": camera " + std::to_string(node.camera) + " is out of range (" +
             std::to_string(model_.cameras.size()) + " cameras)");
      }
      const auto camera_index = static_cast<std::size_t>(node.camera);
      const tinygltf::Camera& camera = model_.cameras[camera_index];
      if (camera.type != "perspective") {
        warnings_.Add("orthographic cameras are ignored");
      } else if (!scene_.camera) {
        scene_.camera =
            ToCamera(camera, Named("camera", camera_index, camera.name), world, node.name);
      } else {
        warnings_.Add("more than one perspective camera; the first one found is used");
      }
    }
    if (const int light = NodeLight(model_, node, label); light >= 0) {
      const auto light_index = static_cast<std::size_t>(light);
      scene_.lights.push_back(ToLight(model_.lights[light_index],
                                      Named("light", light_index, model_.lights[light_index].name),
                                      world, node.name));
    }
  }

  void EmitMesh(std::size_t mesh_index, const glm::dmat4& world) {
    if (!model_.meshes[mesh_index].weights.empty()) warnings_.Add("morph targets are ignored");
    for (std::size_t p = 0; p < primitives_[mesh_index].size(); ++p) {
      LocalPrimitive& local = primitives_[mesh_index][p];
      if (!local.decoded) local = DecodePrimitive(model_, accessors_, mesh_index, p, warnings_);
      if (!local.drawable) continue;
      vertices_ += local.positions.size();
      indices_ += local.indices.size();
      if (vertices_ > kMaxSceneVertices || indices_ > kMaxSceneIndices) {
        Fail("scene is too large: more than " + std::to_string(kMaxSceneVertices) +
             " vertices or " + std::to_string(kMaxSceneIndices) + " indices once instanced");
      }
      Mesh mesh;
      if (Instance(local, world, mesh, warnings_)) scene_.meshes.push_back(std::move(mesh));
    }
  }

  const tinygltf::Model& model_;
  Scene& scene_;
  Warnings& warnings_;
  const AccessorDecoder& accessors_;
  std::vector<std::vector<LocalPrimitive>> primitives_;  // decoded on first use
  std::size_t vertices_ = 0;
  std::size_t indices_ = 0;
};

Scene BuildScene(const tinygltf::Model& model) {
  Scene scene;
  Warnings warnings(&scene.warnings);
  CheckExtensions(model, warnings);
  if (!model.animations.empty()) warnings.Add("animations are ignored");
  if (!model.skins.empty()) warnings.Add("skins are ignored; meshes are drawn in their bind pose");

  const std::vector<ByteSpan> views = ValidateBufferViews(model);
  scene.images = DecodeImages(model, views);
  const std::vector<int> texture_map = ConvertTextures(model, scene, warnings);
  scene.materials.reserve(model.materials.size());
  for (std::size_t i = 0; i < model.materials.size(); ++i) {
    scene.materials.push_back(ConvertMaterial(model, i, texture_map, warnings));
  }

  const std::vector<int> parent = ValidateHierarchy(model);
  const std::vector<int> roots = RootNodes(model, parent);
  const AccessorDecoder accessors(model, views);
  SceneBuilder builder(model, scene, warnings, accessors);
  builder.Walk(roots);
  return scene;
}

}  // namespace
}  // namespace gltf

Scene load_gltf(const std::string& path, const LoadOptions& options) {
  try {
    const tinygltf::Model model = gltf::ParseWithTinyGltf(std::filesystem::path(path), options);
    return gltf::BuildScene(model);
  } catch (const SceneError& e) {
    throw SceneError(path + ": " + e.what());
  } catch (const std::bad_alloc&) {
    throw SceneError(path + ": out of memory");
  }
}

}  // namespace engine
