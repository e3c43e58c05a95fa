// glTF 2.0 (.gltf and .glb) to engine::Scene, through tinygltf.
//
// tinygltf parses the JSON and loads buffers and images, but it checks few indices and ranges,
// so everything this file reads is validated here first: every index, every accessor range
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
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <tiny_gltf.h>
#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "engine/scene.h"

namespace engine {
namespace {

// Limits that no real game asset reaches; they keep a hostile file from making us allocate
// without bound (a count of 2^31 zero-filled elements, a tree of instances, ...).
constexpr std::size_t kMaxAccessorCount = std::size_t{1} << 26;
constexpr std::size_t kMaxSceneVertices = std::size_t{1} << 26;
constexpr std::size_t kMaxSceneIndices = std::size_t{3} << 26;
constexpr int kMaxJsonDepth = 256;

[[noreturn]] void Fail(const std::string& message) {
  throw SceneError(message);
}

std::string Named(const std::string& kind, std::size_t index, const std::string& name) {
  std::string label = kind + " " + std::to_string(index);
  if (!name.empty()) label += " ('" + name + "')";
  return label;
}

bool CheckedMul(std::size_t a, std::size_t b, std::size_t* out) {
  return !__builtin_mul_overflow(a, b, out);
}
bool CheckedAdd(std::size_t a, std::size_t b, std::size_t* out) {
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

// ---------------------------------------------------------------------------------------------
// Reading the file and checking what tinygltf would trust.

std::vector<unsigned char> ReadWholeFile(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) Fail("file not found (or not a regular file)");
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) Fail("cannot read file size: " + ec.message());
  if (size == 0) Fail("file is empty");
  // tinygltf takes the length as unsigned int.
  if (size >= std::numeric_limits<std::uint32_t>::max()) Fail("file is larger than 4 GiB");
  std::vector<unsigned char> bytes(static_cast<std::size_t>(size));
  std::ifstream in(path, std::ios::binary);
  if (!in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(size))) {
    Fail("cannot read file");
  }
  return bytes;
}

// tinygltf converts extras and extensions recursively and would overflow the stack on a
// deeply nested document; a truncated document also gets a clearer message from here.
void CheckJsonNesting(const unsigned char* text, std::size_t size) {
  int depth = 0;
  bool in_string = false;
  bool escaped = false;
  for (std::size_t i = 0; i < size; ++i) {
    const unsigned char c = text[i];
    if (in_string) {
      if (escaped) {
        escaped = false;
      } else if (c == '\\') {
        escaped = true;
      } else if (c == '"') {
        in_string = false;
      }
      continue;
    }
    if (c == '"') {
      in_string = true;
    } else if (c == '{' || c == '[') {
      if (++depth > kMaxJsonDepth) {
        Fail("JSON nests deeper than " + std::to_string(kMaxJsonDepth) + " levels");
      }
    } else if (c == '}' || c == ']') {
      --depth;  // unbalanced closers are left to the JSON parser to report
    }
  }
  if (in_string) Fail("truncated JSON: the text ends inside a string");
  if (depth > 0) Fail("truncated JSON: the text ends inside an object or array");
}

std::uint32_t ReadLittleEndian32(const unsigned char* p) {
  return static_cast<std::uint32_t>(p[0]) | static_cast<std::uint32_t>(p[1]) << 8 |
         static_cast<std::uint32_t>(p[2]) << 16 | static_cast<std::uint32_t>(p[3]) << 24;
}

bool HasGlbMagic(const std::vector<unsigned char>& bytes) {
  return bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;
}

// Validates the GLB container completely (tinygltf's own check of the BIN chunk misses its
// 8-byte header and can read past the end) and returns the JSON chunk's extent.
std::pair<std::size_t, std::size_t> CheckGlbContainer(const std::vector<unsigned char>& bytes) {
  const std::size_t size = bytes.size();
  if (size < 12) Fail("truncated GLB: " + std::to_string(size) + " bytes, the header needs 12");
  if (!HasGlbMagic(bytes)) Fail("not a GLB file (no 'glTF' magic)");
  const std::uint32_t version = ReadLittleEndian32(&bytes[4]);
  const std::uint32_t length = ReadLittleEndian32(&bytes[8]);
  if (version != 2) Fail("GLB version " + std::to_string(version) + ", expected 2");
  if (length > size) {
    Fail("truncated GLB: the header declares " + std::to_string(length) +
         " bytes but the file has " + std::to_string(size));
  }
  if (length < 20) Fail("truncated GLB: no room for the JSON chunk header");
  const std::uint32_t json_length = ReadLittleEndian32(&bytes[12]);
  if (ReadLittleEndian32(&bytes[16]) != 0x4E4F534Au) Fail("GLB: the first chunk is not JSON");
  const std::uint64_t json_end = 20u + std::uint64_t{json_length};
  if (json_length == 0 || json_end > length) {
    Fail("truncated GLB: JSON chunk of " + std::to_string(json_length) +
         " bytes runs past the declared length " + std::to_string(length));
  }
  const std::uint64_t rest = length - json_end;
  if (rest > 0) {
    if (rest < 8) Fail("truncated GLB: partial BIN chunk header");
    const std::uint64_t bin_length = ReadLittleEndian32(&bytes[json_end]);
    if (bin_length > rest - 8) {
      Fail("truncated GLB: BIN chunk declares " + std::to_string(bin_length) + " bytes but only " +
           std::to_string(rest - 8) + " remain");
    }
  }
  return {20, json_length};
}

// Image loader for tinygltf: keeps the encoded bytes and decodes nothing yet. Images that
// live in buffer views are left for later, because tinygltf hands their bytes over without
// checking the view against its buffer; they are decoded once the view has been validated.
bool KeepEncodedImage(tinygltf::Image* image, int image_index, std::string* err, std::string*, int,
                      int, const unsigned char* bytes, int size, void*) {
  if (image->bufferView >= 0) return true;
  if (size <= 0) {
    if (err) *err += "image " + std::to_string(image_index) + ": encoded data is too large\n";
    return false;
  }
  image->image.assign(bytes, bytes + size);
  image->as_is = true;  // marks "encoded bytes kept" for DecodeImages
  return true;
}

// Only files inside the glTF's own directory tree are opened: tinygltf would otherwise also
// look in the current working directory, which makes "missing file" depend on where we run.
bool FileExistsNextToScene(const std::string& path, void* user_data) {
  const std::string& base = *static_cast<const std::string*>(user_data);
  if (path.size() <= base.size() || path.compare(0, base.size(), base) != 0 ||
      (base.back() != '/' && path[base.size()] != '/')) {
    return false;
  }
  return tinygltf::FileExists(path, nullptr);
}

std::string Trimmed(std::string text) {
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  for (char& c : text) {
    if (c == '\n') c = ';';
  }
  return text;
}

tinygltf::Model ParseWithTinyGltf(const std::filesystem::path& path) {
  const std::vector<unsigned char> bytes = ReadWholeFile(path);
  std::string extension = path.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  // The magic decides; a .glb without it is reported as a broken GLB, not parsed as JSON.
  const bool binary = HasGlbMagic(bytes) || extension == ".glb";

  if (binary) {
    const auto [json_offset, json_length] = CheckGlbContainer(bytes);
    CheckJsonNesting(&bytes[json_offset], json_length);
  } else {
    CheckJsonNesting(bytes.data(), bytes.size());
  }

  std::string base_dir = std::filesystem::absolute(path).parent_path().string();
  tinygltf::TinyGLTF parser;
  parser.SetImageLoader(&KeepEncodedImage, nullptr);
  parser.SetFsCallbacks(tinygltf::FsCallbacks{&FileExistsNextToScene, &tinygltf::ExpandFilePath,
                                              &tinygltf::ReadWholeFile, &tinygltf::WriteWholeFile,
                                              &base_dir});
  tinygltf::Model model;
  std::string error;
  std::string warning;
  bool ok = false;
  try {
    const auto length = static_cast<unsigned int>(bytes.size());
    ok = binary
             ? parser.LoadBinaryFromMemory(&model, &error, &warning, bytes.data(), length, base_dir)
             : parser.LoadASCIIFromString(&model, &error, &warning,
                                          reinterpret_cast<const char*>(bytes.data()), length,
                                          base_dir);
  } catch (const std::exception& e) {
    // nlohmann::json and std::vector::at inside tinygltf throw on some malformed input.
    Fail(std::string("glTF parse error: ") + e.what());
  }
  if (!ok) Fail("glTF parse error: " + (error.empty() ? "unknown" : Trimmed(error)));
  return model;
}

// ---------------------------------------------------------------------------------------------
// Accessors: validation and decoding.

struct ByteSpan {
  const unsigned char* data = nullptr;
  std::size_t size = 0;
};

// All buffer views, checked against their buffers once.
std::vector<ByteSpan> ValidateBufferViews(const tinygltf::Model& model) {
  std::vector<ByteSpan> views;
  views.reserve(model.bufferViews.size());
  for (std::size_t i = 0; i < model.bufferViews.size(); ++i) {
    const tinygltf::BufferView& view = model.bufferViews[i];
    const std::string label = Named("buffer view", i, view.name);
    if (view.buffer < 0 || static_cast<std::size_t>(view.buffer) >= model.buffers.size()) {
      Fail(label + ": buffer " + std::to_string(view.buffer) + " is out of range (" +
           std::to_string(model.buffers.size()) + " buffers)");
    }
    const std::vector<unsigned char>& data =
        model.buffers[static_cast<std::size_t>(view.buffer)].data;
    std::size_t end = 0;
    if (!CheckedAdd(view.byteOffset, view.byteLength, &end) || end > data.size()) {
      Fail(label + ": byteOffset " + std::to_string(view.byteOffset) + " + byteLength " +
           std::to_string(view.byteLength) + " exceeds buffer " + std::to_string(view.buffer) +
           " length " + std::to_string(data.size()));
    }
    views.push_back({data.data() + view.byteOffset, view.byteLength});
  }
  return views;
}

const char* TypeName(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR: return "SCALAR";
    case TINYGLTF_TYPE_VEC2: return "VEC2";
    case TINYGLTF_TYPE_VEC3: return "VEC3";
    case TINYGLTF_TYPE_VEC4: return "VEC4";
    case TINYGLTF_TYPE_MAT2: return "MAT2";
    case TINYGLTF_TYPE_MAT3: return "MAT3";
    case TINYGLTF_TYPE_MAT4: return "MAT4";
    default: return "unknown";
  }
}

const char* ComponentTypeName(int component_type) {
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE: return "byte";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return "unsigned byte";
    case TINYGLTF_COMPONENT_TYPE_SHORT: return "short";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return "unsigned short";
    case TINYGLTF_COMPONENT_TYPE_INT: return "int";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: return "unsigned int";
    case TINYGLTF_COMPONENT_TYPE_FLOAT: return "float";
    default: return "unknown";
  }
}

std::size_t ComponentSize(int component_type) {
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
    case TINYGLTF_COMPONENT_TYPE_INT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT: return 4;
    default: return 0;
  }
}

// Reads one component as float, applying the spec's normalisation for integer types.
float ReadComponent(const unsigned char* p, int component_type, bool normalized) {
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_FLOAT: {
      float v;
      std::memcpy(&v, p, 4);
      return v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return normalized ? static_cast<float>(p[0]) / 255.0f : static_cast<float>(p[0]);
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
      const auto v = static_cast<float>(static_cast<std::int8_t>(p[0]));
      return normalized ? std::max(v / 127.0f, -1.0f) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      std::uint16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? static_cast<float>(v) / 65535.0f : static_cast<float>(v);
    }
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
      std::int16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? std::max(static_cast<float>(v) / 32767.0f, -1.0f) : static_cast<float>(v);
    }
    default: return 0.0f;  // excluded by validation
  }
}

std::uint32_t ReadUnsigned(const unsigned char* p, int component_type) {
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return p[0];
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      std::uint16_t v;
      std::memcpy(&v, p, 2);
      return v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
      std::uint32_t v;
      std::memcpy(&v, p, 4);
      return v;
    }
    default: return 0;  // excluded by validation
  }
}

// Where `count` elements of `element_size` bytes start and how far apart they are, checked to
// lie inside buffer view `view_index`. data == nullptr means "no buffer view": zeros.
struct Elements {
  const unsigned char* data = nullptr;
  std::size_t stride = 0;
};

Elements LocateElements(const tinygltf::Model& model, const std::vector<ByteSpan>& views,
                        int view_index, std::size_t byte_offset, std::size_t count,
                        std::size_t element_size, bool use_view_stride, const std::string& label) {
  if (view_index < 0) return {};
  if (static_cast<std::size_t>(view_index) >= views.size()) {
    Fail(label + ": buffer view " + std::to_string(view_index) + " is out of range (" +
         std::to_string(views.size()) + " buffer views)");
  }
  const tinygltf::BufferView& view = model.bufferViews[static_cast<std::size_t>(view_index)];
  const ByteSpan span = views[static_cast<std::size_t>(view_index)];
  std::size_t stride = element_size;
  if (use_view_stride && view.byteStride != 0) {
    if (view.byteStride < element_size) {
      Fail(label + ": byteStride " + std::to_string(view.byteStride) + " of buffer view " +
           std::to_string(view_index) + " is smaller than the " + std::to_string(element_size) +
           "-byte element");
    }
    stride = view.byteStride;
  }
  if (count == 0) return {span.data, stride};
  // Needed bytes: byteOffset + (count - 1) * stride + element_size.
  std::size_t needed = 0;
  const bool fits = CheckedMul(count - 1, stride, &needed) &&
                    CheckedAdd(needed, element_size, &needed) &&
                    CheckedAdd(needed, byte_offset, &needed);
  if (!fits || needed > span.size) {
    Fail(label + ": byteOffset " + std::to_string(byte_offset) + " + (count " +
         std::to_string(count) + " - 1) * stride " + std::to_string(stride) + " + element " +
         std::to_string(element_size) + (fits ? " = " + std::to_string(needed) : " overflows") +
         " exceeds buffer view " + std::to_string(view_index) + " length " +
         std::to_string(span.size));
  }
  return {span.data + byte_offset, stride};
}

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
                                             const std::string& role) const {
    const tinygltf::Accessor& accessor = Validate(index, rule, role);
    const std::string label = Label(index, role);
    const std::size_t component_size = ComponentSize(accessor.componentType);
    const std::size_t element_size = component_size * N;
    const Elements elements =
        LocateElements(model_, views_, accessor.bufferView, accessor.byteOffset, accessor.count,
                       element_size, true, label);
    std::vector<glm::vec<N, float>> out(accessor.count, glm::vec<N, float>(0.0f));
    const auto decode = [&](const unsigned char* p, glm::vec<N, float>* v) {
      if (accessor.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT) {
        std::memcpy(glm::value_ptr(*v), p, element_size);
      } else {
        for (int c = 0; c < N; ++c) {
          (*v)[c] = ReadComponent(p + static_cast<std::size_t>(c) * component_size,
                                  accessor.componentType, accessor.normalized);
        }
      }
    };
    if (elements.data != nullptr) {
      for (std::size_t i = 0; i < out.size(); ++i) {
        decode(elements.data + i * elements.stride, &out[i]);
      }
    }
    if (accessor.sparse.isSparse) {
      ApplySparse(accessor, label, element_size,
                  [&](std::size_t at, const unsigned char* p) { decode(p, &out[at]); });
    }
    return out;
  }

  std::vector<std::uint32_t> ReadIndices(int index, const std::string& role) const {
    static const AccessorRule kRule{
        TINYGLTF_TYPE_SCALAR,
        {TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
         TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT},
        false};
    const tinygltf::Accessor& accessor = Validate(index, kRule, role);
    const std::string label = Label(index, role);
    const std::size_t element_size = ComponentSize(accessor.componentType);
    const Elements elements =
        LocateElements(model_, views_, accessor.bufferView, accessor.byteOffset, accessor.count,
                       element_size, true, label);
    std::vector<std::uint32_t> out(accessor.count, 0);
    if (elements.data != nullptr) {
      for (std::size_t i = 0; i < out.size(); ++i) {
        out[i] = ReadUnsigned(elements.data + i * elements.stride, accessor.componentType);
      }
    }
    if (accessor.sparse.isSparse) {
      ApplySparse(accessor, label, element_size, [&](std::size_t at, const unsigned char* p) {
        out[at] = ReadUnsigned(p, accessor.componentType);
      });
    }
    return out;
  }

  std::string Label(int index, const std::string& role) const {
    return "accessor " + std::to_string(index) + " (" + role + ")";
  }

 private:
  const tinygltf::Accessor& Validate(int index, const AccessorRule& rule,
                                     const std::string& role) const {
    if (index < 0 || static_cast<std::size_t>(index) >= model_.accessors.size()) {
      Fail(Label(index, role) + " is out of range (" + std::to_string(model_.accessors.size()) +
           " accessors)");
    }
    const tinygltf::Accessor& accessor = model_.accessors[static_cast<std::size_t>(index)];
    const std::string label = Label(index, role);
    if (accessor.type != rule.type) {
      Fail(label + ": type " + TypeName(accessor.type) + ", expected " + TypeName(rule.type));
    }
    const auto& allowed = rule.component_types;
    if (std::find(allowed.begin(), allowed.end(), accessor.componentType) == allowed.end()) {
      std::string expected;
      for (int t : allowed) {
        expected += std::string(expected.empty() ? "" : " or ") + ComponentTypeName(t);
      }
      Fail(label + ": component type " + ComponentTypeName(accessor.componentType) + " (" +
           std::to_string(accessor.componentType) + "), expected " + expected);
    }
    if (rule.integers_must_be_normalized &&
        accessor.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT && !accessor.normalized) {
      Fail(label + ": " + ComponentTypeName(accessor.componentType) +
           " components must be normalized");
    }
    if (accessor.count > kMaxAccessorCount) {
      Fail(label + ": count " + std::to_string(accessor.count) + " is absurd (limit " +
           std::to_string(kMaxAccessorCount) + ")");
    }
    return accessor;
  }

  // Overwrites the elements listed by a sparse accessor; `store(at, bytes)` decodes one.
  template <typename Store>
  void ApplySparse(const tinygltf::Accessor& accessor, const std::string& label,
                   std::size_t element_size, Store store) const {
    const auto& sparse = accessor.sparse;
    const std::string sparse_label = label + " sparse";
    if (sparse.count < 1 || static_cast<std::size_t>(sparse.count) > accessor.count) {
      Fail(sparse_label + ": count " + std::to_string(sparse.count) + " is not in 1.." +
           std::to_string(accessor.count));
    }
    const int index_type = sparse.indices.componentType;
    if (index_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
        index_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
        index_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT) {
      Fail(sparse_label + ": indices component type " + ComponentTypeName(index_type) + " (" +
           std::to_string(index_type) + "), expected unsigned byte, short or int");
    }
    if (sparse.indices.byteOffset < 0 || sparse.values.byteOffset < 0) {
      Fail(sparse_label + ": negative byteOffset");
    }
    if (sparse.indices.bufferView < 0 || sparse.values.bufferView < 0) {
      Fail(sparse_label + ": indices and values need a buffer view");
    }
    const auto count = static_cast<std::size_t>(sparse.count);
    const std::size_t index_size = ComponentSize(index_type);
    const Elements indices = LocateElements(model_, views_, sparse.indices.bufferView,
                                            static_cast<std::size_t>(sparse.indices.byteOffset),
                                            count, index_size, false, sparse_label + " indices");
    const Elements values = LocateElements(model_, views_, sparse.values.bufferView,
                                           static_cast<std::size_t>(sparse.values.byteOffset),
                                           count, element_size, false, sparse_label + " values");
    for (std::size_t k = 0; k < count; ++k) {
      const std::uint32_t at = ReadUnsigned(indices.data + k * index_size, index_type);
      if (at >= accessor.count) {
        Fail(sparse_label + ": index " + std::to_string(at) + " is out of range of count " +
             std::to_string(accessor.count));
      }
      store(at, values.data + k * element_size);
    }
  }

  const tinygltf::Model& model_;
  const std::vector<ByteSpan>& views_;
};

// ---------------------------------------------------------------------------------------------
// Images, textures, materials.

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

std::vector<Image> DecodeImages(const tinygltf::Model& model, const std::vector<ByteSpan>& views) {
  std::vector<Image> images;
  images.reserve(model.images.size());
  for (std::size_t i = 0; i < model.images.size(); ++i) {
    const tinygltf::Image& source = model.images[i];
    const std::string label = Named("image", i, source.name);
    ByteSpan encoded;
    if (source.bufferView >= 0) {
      if (static_cast<std::size_t>(source.bufferView) >= views.size()) {
        Fail(label + ": buffer view " + std::to_string(source.bufferView) + " is out of range");
      }
      encoded = views[static_cast<std::size_t>(source.bufferView)];
    } else if (source.as_is) {
      encoded = {source.image.data(), source.image.size()};
    } else {
      // tinygltf only warns when an external image cannot be read.
      Fail(label + ": image file '" + source.uri + "' not found or unreadable");
    }
    if (encoded.size == 0 ||
        encoded.size > static_cast<std::size_t>(std::numeric_limits<int>::max())) {
      Fail(label + ": encoded image is empty or too large");
    }
    tinygltf::Image decoded;
    decoded.name = source.name;
    std::string error;
    std::string warning;
    if (!tinygltf::LoadImageData(&decoded, static_cast<int>(i), &error, &warning, 0, 0,
                                 encoded.data, static_cast<int>(encoded.size), nullptr)) {
      Fail(label + ": cannot decode image: " + Trimmed(error));
    }
    Image image = ToRgba8(decoded, label);
    image.name = !source.name.empty() ? source.name : source.uri;
    images.push_back(std::move(image));
  }
  return images;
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

// ---------------------------------------------------------------------------------------------
// Meshes.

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

glm::dmat3 Cofactor(const glm::dmat3& m) {
  glm::dmat3 c;
  c[0] = glm::cross(m[1], m[2]);
  c[1] = glm::cross(m[2], m[0]);
  c[2] = glm::cross(m[0], m[1]);
  return c;  // = det(m) * transpose(inverse(m)), defined even when m is singular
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

// ---------------------------------------------------------------------------------------------
// Nodes, cameras, lights.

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

Scene load_gltf(const std::string& path) {
  try {
    const tinygltf::Model model = ParseWithTinyGltf(std::filesystem::path(path));
    return BuildScene(model);
  } catch (const SceneError& e) {
    throw SceneError(path + ": " + e.what());
  } catch (const std::bad_alloc&) {
    throw SceneError(path + ": out of memory");
  }
}

}  // namespace engine
