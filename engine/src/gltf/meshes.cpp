// The loader's fourth part: meshes, decoded once per primitive and instanced per node.
#include "gltf/loader.h"

#include <cmath>
#include <limits>
#include <type_traits>
#include <utility>

namespace engine::gltf {

namespace {

std::vector<std::uint32_t> ToTriangleList(const std::vector<std::uint32_t>& vertices, int mode,
                                          Warnings& warnings) {
  std::vector<std::uint32_t> out;
  const std::size_t n = vertices.size();
  if (mode == TINYGLTF_MODE_TRIANGLES) {
    if (n % 3 != 0) {
      warnings.Add(
          "triangle primitive whose index count is not a multiple of 3; extra indices ignored");
    }
    out.assign(vertices.begin(), vertices.begin() + static_cast<std::ptrdiff_t>(n - n % 3));
  } else if (n >= 3) {
    out.reserve((n - 2) * 3);
    for (std::size_t i = 0; i + 2 < n; ++i) {
      if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
        // Every other triangle of a strip is wound the other way round (spec 3.7.2.1).
        const bool odd = (i % 2) != 0;
        out.insert(out.end(),
                   {vertices[i], vertices[i + (odd ? 2 : 1)], vertices[i + (odd ? 1 : 2)]});
      } else {
        out.insert(out.end(), {vertices[i + 1], vertices[i + 2], vertices[0]});
      }
    }
  }
  return out;
}

glm::dmat3 Cofactor(const glm::dmat3& m) {
  glm::dmat3 c;
  c[0] = glm::cross(m[1], m[2]);
  c[1] = glm::cross(m[2], m[0]);
  c[2] = glm::cross(m[0], m[1]);
  return c;  // = det(m) * transpose(inverse(m)), defined even when m is singular
}

// Drops triangles that touch a non-finite position and the non-finite vertices themselves.
// Returns the old-to-new vertex map (empty when nothing was dropped).
std::vector<std::uint32_t> DropNonFiniteVertices(Mesh& mesh) {
  const std::size_t n = mesh.positions.size();
  std::vector<bool> finite(n);
  bool all_finite = true;
  for (std::size_t i = 0; i < n; ++i) {
    finite[i] = IsFinite(mesh.positions[i]);
    all_finite = all_finite && finite[i];
  }
  if (all_finite) return {};
  constexpr std::uint32_t kDropped = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> remap(n, kDropped);
  std::vector<glm::vec3> kept;
  for (std::size_t i = 0; i < n; ++i) {
    if (!finite[i]) continue;
    remap[i] = static_cast<std::uint32_t>(kept.size());
    kept.push_back(mesh.positions[i]);
  }
  std::vector<std::uint32_t> indices;
  for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    const std::uint32_t a = remap[mesh.indices[t]];
    const std::uint32_t b = remap[mesh.indices[t + 1]];
    const std::uint32_t c = remap[mesh.indices[t + 2]];
    if (a == kDropped || b == kDropped || c == kDropped) continue;
    indices.insert(indices.end(), {a, b, c});
  }
  mesh.positions = std::move(kept);
  mesh.indices = std::move(indices);
  return remap;
}

// Area-weighted smooth normals: the unnormalised cross product of a triangle is twice its area.
std::vector<glm::vec3> SmoothNormals(const Mesh& mesh) {
  std::vector<glm::dvec3> sums(mesh.positions.size(), glm::dvec3(0.0));
  for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    const glm::dvec3 a = mesh.positions[mesh.indices[t]];
    const glm::dvec3 b = mesh.positions[mesh.indices[t + 1]];
    const glm::dvec3 c = mesh.positions[mesh.indices[t + 2]];
    const glm::dvec3 face = glm::cross(b - a, c - a);
    for (int k = 0; k < 3; ++k) sums[mesh.indices[t + static_cast<std::size_t>(k)]] += face;
  }
  std::vector<glm::vec3> normals(sums.size());
  for (std::size_t i = 0; i < sums.size(); ++i) {
    const double length = glm::length(sums[i]);
    normals[i] = (std::isfinite(length) && length > 1e-300) ? glm::vec3(sums[i] / length)
                                                            : glm::vec3(0.0f, 1.0f, 0.0f);
  }
  return normals;
}

}  // namespace

LocalPrimitive DecodePrimitive(const tinygltf::Model& model, const AccessorDecoder& accessors,
                               std::size_t mesh_index, std::size_t primitive_index,
                               Warnings& warnings) {
  const tinygltf::Mesh& mesh = model.meshes[mesh_index];
  const tinygltf::Primitive& primitive = mesh.primitives[primitive_index];
  const std::string where =
      Named("mesh", mesh_index, mesh.name) + " primitive " + std::to_string(primitive_index);
  LocalPrimitive local;
  local.decoded = true;
  local.name = mesh.name.empty() ? "mesh " + std::to_string(mesh_index) : mesh.name;
  if (mesh.primitives.size() > 1) local.name += " primitive " + std::to_string(primitive_index);

  switch (primitive.mode) {
    case TINYGLTF_MODE_TRIANGLES:
    case TINYGLTF_MODE_TRIANGLE_STRIP:
    case TINYGLTF_MODE_TRIANGLE_FAN: break;
    case TINYGLTF_MODE_POINTS:
    case TINYGLTF_MODE_LINE:
    case TINYGLTF_MODE_LINE_LOOP:
    case TINYGLTF_MODE_LINE_STRIP:
      warnings.Add("point and line primitives are skipped");
      return local;
    default:
      Fail(where + ": mode " + std::to_string(primitive.mode) + " is not a glTF primitive mode");
  }
  if (primitive.material < -1 ||
      (primitive.material >= 0 &&
       static_cast<std::size_t>(primitive.material) >= model.materials.size())) {
    Fail(where + ": material " + std::to_string(primitive.material) + " is out of range (" +
         std::to_string(model.materials.size()) + " materials)");
  }
  local.material = primitive.material;
  if (!primitive.targets.empty()) warnings.Add("morph targets are ignored");

  const auto attribute = [&](const char* name) {
    const auto it = primitive.attributes.find(name);
    return it == primitive.attributes.end() ? -2 : it->second;  // -2: absent
  };
  const int position_accessor = attribute("POSITION");
  if (position_accessor == -2) {
    warnings.Add("primitives without POSITION are skipped");
    return local;
  }
  for (const auto& entry : primitive.attributes) {
    const std::string& name = entry.first;
    if (name.rfind("COLOR_", 0) == 0) warnings.Add("vertex colours (COLOR_n) are ignored");
    if (name.rfind("JOINTS_", 0) == 0 || name.rfind("WEIGHTS_", 0) == 0) {
      warnings.Add("skinning attributes are ignored; meshes are drawn in their bind pose");
    }
  }

  static const AccessorRule kVec3Float{TINYGLTF_TYPE_VEC3, {TINYGLTF_COMPONENT_TYPE_FLOAT}, false};
  static const AccessorRule kTexcoord{
      TINYGLTF_TYPE_VEC2,
      {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
       TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT},
      true};
  local.positions = accessors.ReadFloats<3>(position_accessor, kVec3Float, "POSITION of " + where);
  const std::size_t vertex_count = local.positions.size();
  const auto check_count = [&](int index, std::size_t count, const std::string& role) {
    if (count != vertex_count) {
      Fail(accessors.Label(index, role + " of " + where) + ": count " + std::to_string(count) +
           " differs from the POSITION count " + std::to_string(vertex_count));
    }
  };
  if (const int normal_accessor = attribute("NORMAL"); normal_accessor != -2) {
    local.normals = accessors.ReadFloats<3>(normal_accessor, kVec3Float, "NORMAL of " + where);
    check_count(normal_accessor, local.normals.size(), "NORMAL");
  }
  if (const int uv_accessor = attribute("TEXCOORD_0"); uv_accessor != -2) {
    local.uvs = accessors.ReadFloats<2>(uv_accessor, kTexcoord, "TEXCOORD_0 of " + where);
    check_count(uv_accessor, local.uvs.size(), "TEXCOORD_0");
  }

  std::vector<std::uint32_t> vertices;
  if (primitive.indices >= 0 || primitive.indices < -1) {
    const std::string role = "indices of " + where;
    vertices = accessors.ReadIndices(primitive.indices, role);
    for (std::size_t i = 0; i < vertices.size(); ++i) {
      if (vertices[i] >= vertex_count) {
        Fail(accessors.Label(primitive.indices, role) + ": index " + std::to_string(vertices[i]) +
             " at position " + std::to_string(i) + " is out of range of the " +
             std::to_string(vertex_count) + " vertices");
      }
    }
  } else {
    vertices.resize(vertex_count);
    for (std::size_t i = 0; i < vertex_count; ++i) vertices[i] = static_cast<std::uint32_t>(i);
  }
  local.indices = ToTriangleList(vertices, primitive.mode, warnings);
  local.drawable = !local.indices.empty();
  return local;
}

// double to float with overflow made explicit (+-inf) rather than undefined.
glm::vec3 ToFloat(const glm::dvec3& v) {
  const auto one = [](double x) {
    constexpr double kMax = std::numeric_limits<float>::max();
    if (x > kMax) return std::numeric_limits<float>::infinity();
    if (x < -kMax) return -std::numeric_limits<float>::infinity();
    return static_cast<float>(x);  // NaN stays NaN
  };
  return {one(v.x), one(v.y), one(v.z)};
}

bool IsFinite(const glm::vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// Places one primitive in the world. Returns false when nothing is left to draw.
bool Instance(const LocalPrimitive& local, const glm::dmat4& world, Mesh& out, Warnings& warnings) {
  out.name = local.name;
  out.material = local.material;
  out.positions.resize(local.positions.size());
  for (std::size_t i = 0; i < local.positions.size(); ++i) {
    out.positions[i] = ToFloat(glm::dvec3(world * glm::dvec4(glm::dvec3(local.positions[i]), 1.0)));
  }
  out.indices = local.indices;
  const glm::dmat3 linear(world);
  const double det = glm::determinant(linear);
  if (det < 0.0) {
    // A mirroring transform turns counter-clockwise into clockwise; swap two corners so the
    // front faces stay front faces.
    for (std::size_t t = 0; t + 2 < out.indices.size(); t += 3) {
      std::swap(out.indices[t + 1], out.indices[t + 2]);
    }
  }
  const std::vector<std::uint32_t> remap = DropNonFiniteVertices(out);
  if (!remap.empty()) warnings.Add("triangles with NaN or infinite vertex positions are dropped");
  if (out.indices.empty()) return false;
  // Copies a per-vertex attribute through the remap, so it lines up with out.positions.
  const auto remapped = [&](const auto& values) {
    using Vector = std::decay_t<decltype(values)>;
    if (remap.empty() || values.empty()) return Vector(values);
    Vector kept(out.positions.size());
    for (std::size_t i = 0; i < remap.size(); ++i) {
      if (remap[i] != std::numeric_limits<std::uint32_t>::max()) kept[remap[i]] = values[i];
    }
    return kept;
  };

  if (local.normals.empty()) {
    out.normals = SmoothNormals(out);
  } else {
    out.normals = remapped(local.normals);
    const glm::dmat3 normal_matrix = Cofactor(linear) * (det < 0.0 ? -1.0 : 1.0);
    std::vector<glm::vec3> generated;
    for (std::size_t i = 0; i < out.normals.size(); ++i) {
      const glm::dvec3 n = normal_matrix * glm::dvec3(out.normals[i]);
      const double length = glm::length(n);
      if (std::isfinite(length) && length > 1e-300) {
        out.normals[i] = glm::vec3(n / length);
      } else {
        // A zero or broken normal in the file: the generated one is a better guess than +Y.
        if (generated.empty()) generated = SmoothNormals(out);
        out.normals[i] = generated[i];
      }
    }
  }
  out.uvs = remapped(local.uvs);
  for (glm::vec2& uv : out.uvs) {
    if (!std::isfinite(uv.x) || !std::isfinite(uv.y)) uv = glm::vec2(0.0f);
  }
  return true;
}

}  // namespace engine::gltf
