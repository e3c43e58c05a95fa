// The loader's third part: images (decoded to RGBA8), samplers, textures and materials.
#include "gltf/loader.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <set>
#include <utility>

#include <stb/stb_image.h>

namespace engine::gltf {

namespace {

std::uint8_t SixteenToEight(std::uint16_t v) {
  return static_cast<std::uint8_t>((static_cast<std::uint32_t>(v) * 255u + 32767u) / 65535u);
}

// Converts a decoded tinygltf image (1..4 components, 8 or 16 bits) to RGBA8.
Image ToRgba8(const tinygltf::Image& decoded, const std::string& label) {
  const int components = decoded.component;
  const int bits = decoded.bits;
  if (decoded.width < 1 || decoded.height < 1 || components < 1 || components > 4 ||
      (bits != 8 && bits != 16)) {
    Fail(label + ": unsupported decoded image (" + std::to_string(decoded.width) + "x" +
         std::to_string(decoded.height) + ", " + std::to_string(components) + " components, " +
         std::to_string(bits) + " bits)");
  }
  const std::size_t pixels =
      static_cast<std::size_t>(decoded.width) * static_cast<std::size_t>(decoded.height);
  const std::size_t bytes_per_component = static_cast<std::size_t>(bits / 8);
  const auto comps = static_cast<std::size_t>(components);
  if (decoded.image.size() != pixels * comps * bytes_per_component) {
    Fail(label + ": decoded pixel data has the wrong size");
  }
  Image image;
  image.width = decoded.width;
  image.height = decoded.height;
  image.rgba.resize(pixels * 4);
  const unsigned char* src = decoded.image.data();
  const auto component = [&](std::size_t pixel, std::size_t c) -> std::uint8_t {
    const std::size_t at = (pixel * comps + c) * bytes_per_component;
    if (bits == 8) return src[at];
    std::uint16_t v;
    std::memcpy(&v, src + at, 2);
    return SixteenToEight(v);
  };
  for (std::size_t i = 0; i < pixels; ++i) {
    std::uint8_t* dst = &image.rgba[i * 4];
    if (components <= 2) {  // grey, grey + alpha
      dst[0] = dst[1] = dst[2] = component(i, 0);
      dst[3] = components == 2 ? component(i, 1) : 255;
    } else {
      dst[0] = component(i, 0);
      dst[1] = component(i, 1);
      dst[2] = component(i, 2);
      dst[3] = components == 4 ? component(i, 3) : 255;
    }
  }
  return image;
}

// Reads the size from the encoded header and checks it against the limits before stb_image
// allocates the pixels (it would take a PNG header's 60000x60000 at its word).
void CheckImageSize(const ByteSpan& encoded, const std::string& label, long long& total_pixels) {
  int width = 0, height = 0, components = 0;
  if (stbi_info_from_memory(encoded.data, static_cast<int>(encoded.size), &width, &height,
                            &components) == 0) {
    // stb_image refuses a PNG over 2^30 bytes as "unknown type" (it tried every format): read
    // the header's size to say why. Larger than any limit below, it fails there.
    static const unsigned char kPng[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
    if (encoded.size < 24 || std::memcmp(encoded.data, kPng, 8) != 0 ||
        std::memcmp(encoded.data + 12, "IHDR", 4) != 0) {
      const char* why = stbi_failure_reason();
      Fail(label + ": cannot decode image: " + (why ? why : "unknown format"));
    }
    const auto be32 = [&](std::size_t at) {
      const unsigned char* p = encoded.data + at;
      return std::uint32_t{p[0]} << 24 | std::uint32_t{p[1]} << 16 | std::uint32_t{p[2]} << 8 |
             std::uint32_t{p[3]};
    };
    width = static_cast<int>(std::min<std::uint32_t>(be32(16), 0x7FFFFFFF));
    height = static_cast<int>(std::min<std::uint32_t>(be32(20), 0x7FFFFFFF));
  }
  const long long pixels = static_cast<long long>(width) * height;
  if (width < 1 || height < 1 || width > kMaxTextureSide || height > kMaxTextureSide ||
      pixels > kMaxTexturePixels) {
    Fail(label + ": image of " + std::to_string(width) + "x" + std::to_string(height) +
         " pixels is over the limit (sides up to " + std::to_string(kMaxTextureSide) + ", " +
         std::to_string(kMaxTexturePixels) + " pixels)");
  }
  total_pixels += pixels;
  if (total_pixels > kMaxSceneTexturePixels) {
    Fail(label + ": the scene's images exceed " + std::to_string(kMaxSceneTexturePixels) +
         " pixels in all");
  }
}

Wrap ToWrap(int mode, Warnings& warnings) {
  switch (mode) {
    case TINYGLTF_TEXTURE_WRAP_REPEAT: return Wrap::Repeat;
    case TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE: return Wrap::ClampToEdge;
    case TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT: return Wrap::MirroredRepeat;
    default: warnings.Add("sampler with an invalid wrap mode; REPEAT used"); return Wrap::Repeat;
  }
}

Sampler ToSampler(const tinygltf::Sampler& source, Warnings& warnings) {
  Sampler sampler;
  sampler.wrap_s = ToWrap(source.wrapS, warnings);
  sampler.wrap_t = ToWrap(source.wrapT, warnings);
  switch (source.magFilter) {
    case -1: break;  // absent: the default
    case TINYGLTF_TEXTURE_FILTER_NEAREST: sampler.mag_linear = false; break;
    case TINYGLTF_TEXTURE_FILTER_LINEAR: sampler.mag_linear = true; break;
    default: warnings.Add("sampler with an invalid magFilter; LINEAR used");
  }
  switch (source.minFilter) {
    case -1: break;
    case TINYGLTF_TEXTURE_FILTER_NEAREST:
      sampler.min_linear = false;
      sampler.mipmaps = false;
      break;
    case TINYGLTF_TEXTURE_FILTER_LINEAR:
      sampler.min_linear = true;
      sampler.mipmaps = false;
      break;
    case TINYGLTF_TEXTURE_FILTER_NEAREST_MIPMAP_NEAREST:
    case TINYGLTF_TEXTURE_FILTER_NEAREST_MIPMAP_LINEAR:
      sampler.min_linear = false;
      sampler.mipmaps = true;
      break;
    case TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_NEAREST:
    case TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_LINEAR:
      sampler.min_linear = true;
      sampler.mipmaps = true;
      break;
    default: warnings.Add("sampler with an invalid minFilter; LINEAR_MIPMAP_LINEAR used");
  }
  return sampler;
}

}  // namespace

void CheckExtensions(const tinygltf::Model& model, Warnings& warnings) {
  static const std::set<std::string> kSupported = {"KHR_lights_punctual",
                                                   "KHR_materials_emissive_strength"};
  // Extensions whose absence only makes the shading plainer.
  const auto only_shading = [](const std::string& name) {
    return name.rfind("KHR_materials_", 0) == 0 || name == "KHR_texture_transform";
  };
  for (const std::string& name : model.extensionsRequired) {
    if (kSupported.count(name) != 0) continue;
    if (!only_shading(name)) {
      Fail("extensionsRequired names '" + name + "', which this loader does not support");
    }
    warnings.Add("required extension " + name + " is not supported; its effect is ignored");
  }
  for (const std::string& name : model.extensionsUsed) {
    if (kSupported.count(name) != 0) continue;
    if (std::find(model.extensionsRequired.begin(), model.extensionsRequired.end(), name) !=
        model.extensionsRequired.end()) {
      continue;  // warned above
    }
    warnings.Add("extension " + name + " is not supported; ignored");
  }
}

std::vector<Image> DecodeImages(const tinygltf::Model& model, const std::vector<ByteSpan>& views) {
  // Every image's size is checked before any is decoded, so the limit on all of them together
  // holds before the first allocation too.
  std::vector<ByteSpan> encoded(model.images.size());
  long long total_pixels = 0;
  for (std::size_t i = 0; i < model.images.size(); ++i) {
    const tinygltf::Image& source = model.images[i];
    const std::string label = Named("image", i, source.name);
    if (source.bufferView >= 0) {
      if (static_cast<std::size_t>(source.bufferView) >= views.size()) {
        Fail(label + ": buffer view " + std::to_string(source.bufferView) + " is out of range");
      }
      encoded[i] = views[static_cast<std::size_t>(source.bufferView)];
    } else if (source.as_is) {
      encoded[i] = {source.image.data(), source.image.size()};
    } else {
      // tinygltf only warns when an external image cannot be read.
      Fail(label + ": image file '" + source.uri + "' not found or unreadable");
    }
    if (encoded[i].size == 0 ||
        encoded[i].size > static_cast<std::size_t>(std::numeric_limits<int>::max())) {
      Fail(label + ": encoded image is empty or too large");
    }
    CheckImageSize(encoded[i], label, total_pixels);
  }
  std::vector<Image> images;
  images.reserve(model.images.size());
  for (std::size_t i = 0; i < model.images.size(); ++i) {
    const tinygltf::Image& source = model.images[i];
    const std::string label = Named("image", i, source.name);
    tinygltf::Image decoded;
    decoded.name = source.name;
    std::string error;
    std::string warning;
    if (!tinygltf::LoadImageData(&decoded, static_cast<int>(i), &error, &warning, 0, 0,
                                 encoded[i].data, static_cast<int>(encoded[i].size), nullptr)) {
      Fail(label + ": cannot decode image: " + Trimmed(error));
    }
    Image image = ToRgba8(decoded, label);
    image.name = !source.name.empty() ? source.name : source.uri;
    images.push_back(std::move(image));
  }
  return images;
}

// Converts glTF textures. A texture without an image source (one that only an unsupported
// extension could supply) is dropped with a warning, so every Scene texture has an image;
// the returned map takes a glTF texture index to a Scene texture index or -1.
std::vector<int> ConvertTextures(const tinygltf::Model& model, Scene& scene, Warnings& warnings) {
  std::vector<int> scene_index(model.textures.size(), -1);
  for (std::size_t i = 0; i < model.textures.size(); ++i) {
    const tinygltf::Texture& source = model.textures[i];
    const std::string label = Named("texture", i, source.name);
    if (source.source < -1 ||
        (source.source >= 0 && static_cast<std::size_t>(source.source) >= scene.images.size())) {
      Fail(label + ": image " + std::to_string(source.source) + " is out of range (" +
           std::to_string(scene.images.size()) + " images)");
    }
    if (source.sampler < -1 || (source.sampler >= 0 && static_cast<std::size_t>(source.sampler) >=
                                                           model.samplers.size())) {
      Fail(label + ": sampler " + std::to_string(source.sampler) + " is out of range (" +
           std::to_string(model.samplers.size()) + " samplers)");
    }
    if (source.source < 0) {
      warnings.Add("texture without an image source; materials use no texture there");
      continue;
    }
    Texture texture;
    texture.image = source.source;
    if (source.sampler >= 0) {
      texture.sampler =
          ToSampler(model.samplers[static_cast<std::size_t>(source.sampler)], warnings);
    }
    scene_index[i] = static_cast<int>(scene.textures.size());
    scene.textures.push_back(texture);
  }
  return scene_index;
}

float FiniteOrFail(double value, const std::string& what) {
  if (!std::isfinite(value) || std::fabs(value) > std::numeric_limits<float>::max()) {
    Fail(what + " is not a finite number");
  }
  return static_cast<float>(value);
}

Material ConvertMaterial(const tinygltf::Model& model, std::size_t index,
                         const std::vector<int>& texture_map, Warnings& warnings) {
  const tinygltf::Material& source = model.materials[index];
  const std::string label = Named("material", index, source.name);
  // Returns whether the slot names a texture; a bad index is a bad file even in a slot that
  // is not modelled.
  const auto check_slot = [&](int texture, const char* slot) {
    if (texture == -1) return false;
    if (texture < 0 || static_cast<std::size_t>(texture) >= texture_map.size()) {
      Fail(label + ": " + slot + " index " + std::to_string(texture) + " is out of range (" +
           std::to_string(texture_map.size()) + " textures)");
    }
    return true;
  };
  const auto texture_ref = [&](const tinygltf::TextureInfo& info, const char* slot) {
    TextureRef ref;
    if (!check_slot(info.index, slot)) return ref;
    if (info.texCoord != 0) {
      warnings.Add("textures using a texCoord set other than 0 are sampled with TEXCOORD_0");
    }
    ref.texture = texture_map[static_cast<std::size_t>(info.index)];
    return ref;
  };

  Material material;
  material.name = source.name;
  const auto& pbr = source.pbrMetallicRoughness;
  for (int c = 0; c < 4; ++c) {
    material.base_color[c] =
        FiniteOrFail(pbr.baseColorFactor[static_cast<std::size_t>(c)], label + ": baseColorFactor");
  }
  material.base_color_texture = texture_ref(pbr.baseColorTexture, "baseColorTexture");
  double emissive_strength = 1.0;
  const auto strength = source.extensions.find("KHR_materials_emissive_strength");
  if (strength != source.extensions.end() && strength->second.Has("emissiveStrength")) {
    const tinygltf::Value& value = strength->second.Get("emissiveStrength");
    if (!value.IsNumber()) Fail(label + ": emissiveStrength is not a number");
    emissive_strength = value.GetNumberAsDouble();
    if (!(emissive_strength >= 0.0)) Fail(label + ": emissiveStrength is negative");
  }
  for (int c = 0; c < 3; ++c) {
    material.emissive[c] =
        FiniteOrFail(source.emissiveFactor[static_cast<std::size_t>(c)] * emissive_strength,
                     label + ": emissive");
  }
  material.emissive_texture = texture_ref(source.emissiveTexture, "emissiveTexture");

  if (source.alphaMode == "OPAQUE") {
    material.alpha_mode = AlphaMode::Opaque;
  } else if (source.alphaMode == "MASK") {
    material.alpha_mode = AlphaMode::Mask;
  } else if (source.alphaMode == "BLEND") {
    material.alpha_mode = AlphaMode::Blend;
    warnings.Add("alphaMode BLEND is drawn as OPAQUE");
  } else {
    warnings.Add("unknown alphaMode; OPAQUE used");
  }
  material.alpha_cutoff = FiniteOrFail(source.alphaCutoff, label + ": alphaCutoff");
  material.double_sided = source.doubleSided;

  if (check_slot(pbr.metallicRoughnessTexture.index, "metallicRoughnessTexture")) {
    warnings.Add("metallicRoughnessTexture is ignored");
  }
  if (check_slot(source.normalTexture.index, "normalTexture")) {
    warnings.Add("normalTexture is ignored");
  }
  if (check_slot(source.occlusionTexture.index, "occlusionTexture")) {
    warnings.Add("occlusionTexture is ignored");
  }
  return material;
}

}  // namespace engine::gltf
