// The loader's second part: accessors, validated against their buffer views and decoded.
#include "gltf/loader.h"

#include <algorithm>
#include <cstring>

#include <glm/gtc/type_ptr.hpp>

namespace engine::gltf {

namespace {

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

}  // namespace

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

const tinygltf::Accessor& AccessorDecoder::Validate(int index, const AccessorRule& rule,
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
  if (rule.integers_must_be_normalized && accessor.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT &&
      !accessor.normalized) {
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
void AccessorDecoder::ApplySparse(const tinygltf::Accessor& accessor, const std::string& label,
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
                                         static_cast<std::size_t>(sparse.values.byteOffset), count,
                                         element_size, false, sparse_label + " values");
  for (std::size_t k = 0; k < count; ++k) {
    const std::uint32_t at = ReadUnsigned(indices.data + k * index_size, index_type);
    if (at >= accessor.count) {
      Fail(sparse_label + ": index " + std::to_string(at) + " is out of range of count " +
           std::to_string(accessor.count));
    }
    store(at, values.data + k * element_size);
  }
}

template <int N>
std::vector<glm::vec<N, float>> AccessorDecoder::ReadFloats(int index, const AccessorRule& rule,
                                                            const std::string& role) const {
  const tinygltf::Accessor& accessor = Validate(index, rule, role);
  const std::string label = Label(index, role);
  const std::size_t component_size = ComponentSize(accessor.componentType);
  const std::size_t element_size = component_size * N;
  const Elements elements = LocateElements(model_, views_, accessor.bufferView, accessor.byteOffset,
                                           accessor.count, element_size, true, label);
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

// The attributes meshes.cpp reads: TEXCOORD_0 (2) and POSITION, NORMAL (3).
template std::vector<glm::vec2> AccessorDecoder::ReadFloats<2>(int, const AccessorRule&,
                                                               const std::string&) const;
template std::vector<glm::vec3> AccessorDecoder::ReadFloats<3>(int, const AccessorRule&,
                                                               const std::string&) const;

std::vector<std::uint32_t> AccessorDecoder::ReadIndices(int index, const std::string& role) const {
  static const AccessorRule kRule{
      TINYGLTF_TYPE_SCALAR,
      {TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
       TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT},
      false};
  const tinygltf::Accessor& accessor = Validate(index, kRule, role);
  const std::string label = Label(index, role);
  const std::size_t element_size = ComponentSize(accessor.componentType);
  const Elements elements = LocateElements(model_, views_, accessor.bufferView, accessor.byteOffset,
                                           accessor.count, element_size, true, label);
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

}  // namespace engine::gltf
