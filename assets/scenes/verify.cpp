#include "verify.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string_view>

#include <tiny_gltf.h>
#include <glm/glm.hpp>

#include "mesh.h"

namespace scenes {

namespace {

class Checker {
 public:
  explicit Checker(VerifyReport& report) : report_(report) {}
  void fail(const std::string& what) {
    // A broken file tends to fail the same check thousands of times; keep the report short.
    if (report_.problems.size() < 40) report_.problems.push_back(what);
  }
  bool check(bool condition, const std::string& what) {
    if (!condition) fail(what);
    return condition;
  }

 private:
  VerifyReport& report_;
};

// Finds accessor `index`'s first element and stride in its buffer; false if the accessor,
// its view or its buffer is missing, or the data would run past the end of either.
bool accessor_bytes(const tinygltf::Model& model, int index, const unsigned char** data,
                    std::size_t* stride, const tinygltf::Accessor** out) {
  if (index < 0 || static_cast<std::size_t>(index) >= model.accessors.size()) return false;
  const tinygltf::Accessor& a = model.accessors[static_cast<std::size_t>(index)];
  if (a.bufferView < 0 || static_cast<std::size_t>(a.bufferView) >= model.bufferViews.size()) {
    return false;
  }
  const tinygltf::BufferView& view = model.bufferViews[static_cast<std::size_t>(a.bufferView)];
  if (view.buffer < 0 || static_cast<std::size_t>(view.buffer) >= model.buffers.size()) {
    return false;
  }
  const tinygltf::Buffer& buffer = model.buffers[static_cast<std::size_t>(view.buffer)];
  const int element =
      tinygltf::GetComponentSizeInBytes(static_cast<std::uint32_t>(a.componentType)) *
      tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(a.type));
  if (element <= 0) return false;
  const std::size_t s = view.byteStride ? view.byteStride : static_cast<std::size_t>(element);
  const std::size_t begin = view.byteOffset + a.byteOffset;
  const std::size_t needed = a.count ? (a.count - 1) * s + static_cast<std::size_t>(element) : 0;
  if (a.byteOffset + needed > view.byteLength || begin + needed > buffer.data.size()) return false;
  *data = buffer.data.data() + begin;
  *stride = s;
  *out = &a;
  return true;
}

std::vector<glm::vec3> read_vec3(const tinygltf::Model& model, int index, Checker& c,
                                 const std::string& what) {
  const unsigned char* data;
  std::size_t stride;
  const tinygltf::Accessor* a;
  std::vector<glm::vec3> out;
  if (!c.check(accessor_bytes(model, index, &data, &stride, &a), what + ": bad accessor")) {
    return out;
  }
  if (!c.check(a->componentType == TINYGLTF_COMPONENT_TYPE_FLOAT && a->type == TINYGLTF_TYPE_VEC3,
               what + ": not float VEC3")) {
    return out;
  }
  out.resize(a->count);
  for (std::size_t i = 0; i < a->count; ++i) std::memcpy(&out[i], data + i * stride, 12);
  return out;
}

}  // namespace

VerifyReport verify_glb(const std::string& path) {
  VerifyReport report;
  Checker c(report);
  tinygltf::Model model;
  tinygltf::TinyGLTF loader;
  std::string err, warn;
  const bool loaded = loader.LoadBinaryFromFile(&model, &err, &warn, path);
  if (!err.empty()) c.fail("loader error: " + err);
  if (!warn.empty()) c.fail("loader warning: " + warn);
  if (!loaded) {
    c.fail("tinygltf could not load the file");
    return report;
  }

  c.check(model.asset.version == "2.0", "asset.version is not 2.0");
  if (!c.check(model.defaultScene >= 0 &&
                   static_cast<std::size_t>(model.defaultScene) < model.scenes.size(),
               "no valid default scene")) {
    return report;
  }
  auto used = [&](std::string_view ext) {
    return std::find(model.extensionsUsed.begin(), model.extensionsUsed.end(), ext) !=
           model.extensionsUsed.end();
  };

  // Samplers, images and textures.
  for (const tinygltf::Sampler& s : model.samplers) {
    c.check(s.wrapS == TINYGLTF_TEXTURE_WRAP_REPEAT && s.wrapT == TINYGLTF_TEXTURE_WRAP_REPEAT,
            "sampler " + s.name + " does not repeat");
    c.check(s.minFilter == TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_LINEAR,
            "sampler " + s.name + " is not trilinear");
  }
  for (const tinygltf::Image& img : model.images) {
    c.check(img.width > 0 && img.height > 0 && img.component == 4 && img.bits == 8 &&
                img.image.size() ==
                    static_cast<std::size_t>(img.width) * static_cast<std::size_t>(img.height) * 4u,
            "image " + img.name + " did not decode to 8-bit RGBA");
    c.check(img.bufferView >= 0 && img.mimeType == "image/png",
            "image " + img.name + " is not an embedded PNG");
  }
  for (const tinygltf::Texture& t : model.textures) {
    c.check(t.source >= 0 && static_cast<std::size_t>(t.source) < model.images.size(),
            "texture " + t.name + " has no image");
    c.check(t.sampler >= 0 && static_cast<std::size_t>(t.sampler) < model.samplers.size(),
            "texture " + t.name + " has no sampler");
  }
  report.textures = model.textures.size();

  // Materials.
  for (const tinygltf::Material& m : model.materials) {
    const int tex = m.pbrMetallicRoughness.baseColorTexture.index;
    c.check(tex < static_cast<int>(model.textures.size()), "material " + m.name + ": bad texture");
    c.check(m.pbrMetallicRoughness.baseColorFactor.size() == 4, "material " + m.name + ": colour");
    c.check(m.alphaMode == "OPAQUE" || m.alphaMode == "MASK", "material " + m.name + ": alphaMode");
    for (double e : m.emissiveFactor)
      c.check(e >= 0.0 && e <= 1.0, "material " + m.name + ": emissive");
    if (m.extensions.count("KHR_materials_emissive_strength")) {
      c.check(used("KHR_materials_emissive_strength"), "emissive strength used but not listed");
      const tinygltf::Value& s =
          m.extensions.at("KHR_materials_emissive_strength").Get("emissiveStrength");
      c.check(s.IsNumber() && s.GetNumberAsDouble() > 1.0, "material " + m.name + ": strength");
    }
  }
  report.materials = model.materials.size();

  // Meshes: every primitive an indexed triangle list with consistent attributes.
  std::vector<std::size_t> mesh_triangles(model.meshes.size(), 0);
  for (std::size_t mi = 0; mi < model.meshes.size(); ++mi) {
    for (const tinygltf::Primitive& p : model.meshes[mi].primitives) {
      const std::string what = "mesh " + model.meshes[mi].name;
      ++report.primitives;
      if (!c.check(p.mode == TINYGLTF_MODE_TRIANGLES, what + ": not TRIANGLES")) continue;
      if (!c.check(p.attributes.count("POSITION") && p.attributes.count("NORMAL"),
                   what + ": POSITION or NORMAL missing")) {
        continue;
      }
      const std::vector<glm::vec3> pos = read_vec3(model, p.attributes.at("POSITION"), c, what);
      const std::vector<glm::vec3> nrm = read_vec3(model, p.attributes.at("NORMAL"), c, what);
      if (!c.check(!pos.empty() && pos.size() == nrm.size(), what + ": attribute counts differ")) {
        continue;
      }
      if (p.attributes.count("TEXCOORD_0")) {
        const tinygltf::Accessor& uv =
            model.accessors[static_cast<std::size_t>(p.attributes.at("TEXCOORD_0"))];
        c.check(uv.count == pos.size() && uv.type == TINYGLTF_TYPE_VEC2, what + ": TEXCOORD_0");
      }
      if (p.material >= 0 && static_cast<std::size_t>(p.material) < model.materials.size()) {
        const auto& m = model.materials[static_cast<std::size_t>(p.material)];
        c.check(
            m.pbrMetallicRoughness.baseColorTexture.index < 0 || p.attributes.count("TEXCOORD_0"),
            what + ": textured material without TEXCOORD_0");
      } else {
        c.check(p.material < 0, what + ": bad material index");
      }

      // POSITION min/max must be present and exact.
      const tinygltf::Accessor& pa =
          model.accessors[static_cast<std::size_t>(p.attributes.at("POSITION"))];
      glm::vec3 lo = pos[0], hi = pos[0];
      for (const glm::vec3& v : pos) {
        lo = glm::min(lo, v);
        hi = glm::max(hi, v);
      }
      bool bounds_ok = pa.minValues.size() == 3 && pa.maxValues.size() == 3;
      for (int k = 0; bounds_ok && k < 3; ++k) {
        bounds_ok = std::abs(pa.minValues[static_cast<std::size_t>(k)] - lo[k]) < 1e-5 &&
                    std::abs(pa.maxValues[static_cast<std::size_t>(k)] - hi[k]) < 1e-5;
      }
      c.check(bounds_ok, what + ": POSITION min/max missing or wrong");

      std::size_t bad_normals = 0;
      for (const glm::vec3& n : nrm) bad_normals += std::abs(glm::length(n) - 1.0f) > 1e-3f;
      c.check(bad_normals == 0, what + ": " + std::to_string(bad_normals) + " normals not unit");

      // Indices.
      const unsigned char* data;
      std::size_t stride;
      const tinygltf::Accessor* ia;
      if (!c.check(accessor_bytes(model, p.indices, &data, &stride, &ia), what + ": no indices")) {
        continue;
      }
      const bool narrow = ia->componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
      if (!c.check(narrow || ia->componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT,
                   what + ": indices neither uint16 nor uint32") ||
          !c.check(ia->count % 3 == 0 && ia->count > 0, what + ": index count")) {
        continue;
      }
      std::vector<std::uint32_t> idx(ia->count);
      bool in_range = true;
      for (std::size_t i = 0; i < ia->count; ++i) {
        if (narrow) {
          std::uint16_t v;
          std::memcpy(&v, data + i * stride, 2);
          idx[i] = v;
        } else {
          std::memcpy(&idx[i], data + i * stride, 4);
        }
        in_range = in_range && idx[i] < pos.size();
      }
      if (!c.check(in_range, what + ": index out of range")) continue;

      // Winding against the normals: the face normal of a counter-clockwise front face points
      // the way its vertex normals do. Degenerate triangles are reported too.
      std::size_t flipped = 0, degenerate = 0;
      for (std::size_t t = 0; t < idx.size(); t += 3) {
        const glm::vec3 a = pos[idx[t]], b = pos[idx[t + 1]], d = pos[idx[t + 2]];
        const glm::vec3 face = glm::cross(b - a, d - a);
        if (is_degenerate(a, b, d)) {
          ++degenerate;
          continue;
        }
        const glm::vec3 avg = nrm[idx[t]] + nrm[idx[t + 1]] + nrm[idx[t + 2]];
        flipped += glm::dot(face, avg) <= 0.0f;
      }
      c.check(flipped == 0,
              what + ": " + std::to_string(flipped) + " triangles wound against their normals");
      c.check(degenerate == 0, what + ": " + std::to_string(degenerate) + " degenerate triangles");
      mesh_triangles[mi] += idx.size() / 3;
    }
  }

  // Nodes of the default scene (the generator writes flat scenes: roots only).
  for (int n : model.scenes[static_cast<std::size_t>(model.defaultScene)].nodes) {
    if (!c.check(n >= 0 && static_cast<std::size_t>(n) < model.nodes.size(), "bad node index")) {
      continue;
    }
    const tinygltf::Node& node = model.nodes[static_cast<std::size_t>(n)];
    if (node.mesh >= 0) {
      if (c.check(static_cast<std::size_t>(node.mesh) < model.meshes.size(), "bad mesh index")) {
        report.triangles += mesh_triangles[static_cast<std::size_t>(node.mesh)];
      }
    }
    if (node.camera >= 0) {
      if (!c.check(static_cast<std::size_t>(node.camera) < model.cameras.size(), "bad camera")) {
        continue;
      }
      const tinygltf::Camera& cam = model.cameras[static_cast<std::size_t>(node.camera)];
      c.check(cam.type == "perspective" && cam.perspective.yfov > 0.0 &&
                  std::abs(cam.perspective.aspectRatio - 16.0 / 9.0) < 1e-6 &&
                  cam.perspective.znear > 0.0 && cam.perspective.zfar == 0.0,
              "camera " + cam.name + ": not a 16:9 perspective camera without zfar");
      c.check(node.scale.empty() && node.matrix.empty(), "camera node is scaled");
      ++report.cameras;
    }
    auto ext = node.extensions.find("KHR_lights_punctual");
    if (ext != node.extensions.end()) {
      const tinygltf::Value& light = ext->second.Get("light");
      c.check(light.IsInt() && light.Get<int>() >= 0 &&
                  static_cast<std::size_t>(light.Get<int>()) < model.lights.size(),
              "node " + node.name + ": bad light reference");
      ++report.lights;
    }
  }
  c.check(report.cameras >= 1, "no camera in the default scene");
  c.check(report.lights >= 1 && used("KHR_lights_punctual"), "no KHR_lights_punctual lights");
  for (const tinygltf::Light& l : model.lights) {
    c.check(l.type == "directional" || l.type == "point" || l.type == "spot",
            "light " + l.name + ": type");
    c.check(l.intensity > 0.0 && l.color.size() == 3, "light " + l.name + ": intensity/colour");
  }
  c.check(report.triangles > 0, "nothing to draw");
  return report;
}

}  // namespace scenes
