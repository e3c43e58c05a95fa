// Helpers for the glTF loader tests: a small JSON tree that can be edited before it is
// written (so a test can break exactly one field), a builder that lays out buffer views and
// accessors and writes .gltf (external .bin or data URI) and .glb files, and a PNG encoder
// (stored, uncompressed deflate) so image decoding can be checked pixel by pixel.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <glm/glm.hpp>

namespace gltf_test {

// A JSON value whose objects keep their insertion order. Numbers are kept as literal text, so
// tests can write values no double holds exactly (2^64 - 1) or that overflow one (1e400).
class Json {
 public:
  enum class Kind { Null, Bool, Number, String, Array, Object };

  Json() = default;
  Json(bool value) : kind_(Kind::Bool), text_(value ? "true" : "false") {}  // NOLINT
  template <typename T,
            std::enable_if_t<std::is_integral_v<T> && !std::is_same_v<T, bool>, int> = 0>
  Json(T value) : kind_(Kind::Number), text_(std::to_string(value)) {}  // NOLINT
  Json(double value) : kind_(Kind::Number) {                            // NOLINT
    std::ostringstream out;
    out.precision(17);
    out << value;
    text_ = out.str();
  }
  Json(float value) : Json(static_cast<double>(value)) {}                    // NOLINT
  Json(const char* value) : kind_(Kind::String), text_(value) {}             // NOLINT
  Json(std::string value) : kind_(Kind::String), text_(std::move(value)) {}  // NOLINT

  static Json Raw(std::string number_literal) {
    Json j;
    j.kind_ = Kind::Number;
    j.text_ = std::move(number_literal);
    return j;
  }
  static Json Object(std::initializer_list<std::pair<std::string, Json>> members = {}) {
    Json j;
    j.kind_ = Kind::Object;
    for (const auto& [key, value] : members) j[key] = value;
    return j;
  }
  static Json Array(std::initializer_list<Json> items = {}) {
    Json j;
    j.kind_ = Kind::Array;
    j.items_.assign(items.begin(), items.end());
    return j;
  }
  template <typename T>
  static Json ArrayOf(const std::vector<T>& values) {
    Json j = Array();
    for (const T& v : values) j.push_back(Json(v));
    return j;
  }

  Kind kind() const { return kind_; }
  std::size_t size() const { return items_.size(); }

  // Object member, created (as null) when absent; a null value becomes an object.
  Json& operator[](const std::string& key) {
    if (kind_ == Kind::Null) kind_ = Kind::Object;
    if (kind_ != Kind::Object) throw std::logic_error("Json: not an object");
    for (std::size_t i = 0; i < keys_.size(); ++i) {
      if (keys_[i] == key) return items_[i];
    }
    keys_.push_back(key);
    items_.emplace_back();
    return items_.back();
  }
  Json& operator[](std::size_t index) {
    if (kind_ != Kind::Array || index >= items_.size()) throw std::logic_error("Json: bad index");
    return items_[index];
  }
  Json& operator[](int index) { return (*this)[static_cast<std::size_t>(index)]; }
  bool contains(const std::string& key) const {
    for (const std::string& k : keys_) {
      if (k == key) return true;
    }
    return false;
  }
  void erase(const std::string& key) {
    for (std::size_t i = 0; i < keys_.size(); ++i) {
      if (keys_[i] == key) {
        keys_.erase(keys_.begin() + static_cast<std::ptrdiff_t>(i));
        items_.erase(items_.begin() + static_cast<std::ptrdiff_t>(i));
        return;
      }
    }
  }
  // Appends to an array; a null value becomes an array. Returns the new element's index.
  int push_back(Json value) {
    if (kind_ == Kind::Null) kind_ = Kind::Array;
    if (kind_ != Kind::Array) throw std::logic_error("Json: not an array");
    items_.push_back(std::move(value));
    return static_cast<int>(items_.size()) - 1;
  }

  std::string Dump() const {
    std::string out;
    DumpTo(out);
    return out;
  }

 private:
  static void Quote(const std::string& s, std::string& out) {
    out += '"';
    for (char c : s) {
      if (c == '"' || c == '\\') out += '\\';
      out += c;
    }
    out += '"';
  }
  void DumpTo(std::string& out) const {
    switch (kind_) {
      case Kind::Null: out += "null"; break;
      case Kind::Bool:
      case Kind::Number: out += text_; break;
      case Kind::String: Quote(text_, out); break;
      case Kind::Array:
        out += '[';
        for (std::size_t i = 0; i < items_.size(); ++i) {
          if (i) out += ',';
          items_[i].DumpTo(out);
        }
        out += ']';
        break;
      case Kind::Object:
        out += '{';
        for (std::size_t i = 0; i < items_.size(); ++i) {
          if (i) out += ',';
          Quote(keys_[i], out);
          out += ':';
          items_[i].DumpTo(out);
        }
        out += '}';
        break;
    }
  }

  Kind kind_ = Kind::Null;
  std::string text_;
  std::vector<std::string> keys_;  // objects only, parallel to items_
  std::vector<Json> items_;
};

// glTF enums, spelt out so the tests do not depend on tinygltf's header.
constexpr int kByte = 5120;
constexpr int kUnsignedByte = 5121;
constexpr int kShort = 5122;
constexpr int kUnsignedShort = 5123;
constexpr int kUnsignedInt = 5125;
constexpr int kFloat = 5126;

inline std::string Base64(const std::vector<std::uint8_t>& bytes) {
  static const char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::uint32_t b0 = bytes[i];
    const std::uint32_t b1 = i + 1 < bytes.size() ? bytes[i + 1] : 0;
    const std::uint32_t b2 = i + 2 < bytes.size() ? bytes[i + 2] : 0;
    const std::uint32_t triple = b0 << 16 | b1 << 8 | b2;
    out += kAlphabet[(triple >> 18) & 63];
    out += kAlphabet[(triple >> 12) & 63];
    out += i + 1 < bytes.size() ? kAlphabet[(triple >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? kAlphabet[triple & 63] : '=';
  }
  return out;
}

inline void AppendBigEndian32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8) out.push_back(static_cast<std::uint8_t>(v >> shift));
}

inline std::uint32_t Crc32(const std::uint8_t* data, std::size_t size) {
  std::uint32_t crc = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < size; ++i) {
    crc ^= data[i];
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
  }
  return crc ^ 0xFFFFFFFFu;
}

// A PNG with the given colour type (0 grey, 2 RGB, 4 grey + alpha, 6 RGBA) and bit depth (8 or
// 16); `samples` holds width * height * channels values, row 0 first. The image data is a
// zlib stream of stored (uncompressed) deflate blocks, which every decoder must accept.
inline std::vector<std::uint8_t> EncodePng(int width, int height, int color_type, int bit_depth,
                                           const std::vector<std::uint16_t>& samples) {
  const int channels = color_type == 0 ? 1 : color_type == 2 ? 3 : color_type == 4 ? 2 : 4;
  std::vector<std::uint8_t> raw;
  std::size_t at = 0;
  for (int y = 0; y < height; ++y) {
    raw.push_back(0);  // filter: none
    for (int x = 0; x < width * channels; ++x) {
      const std::uint16_t v = samples.at(at++);
      if (bit_depth == 16) raw.push_back(static_cast<std::uint8_t>(v >> 8));
      raw.push_back(static_cast<std::uint8_t>(v & 0xFF));
    }
  }
  std::vector<std::uint8_t> zlib = {0x78, 0x01};
  for (std::size_t start = 0; start < raw.size() || start == 0; start += 65535) {
    const std::size_t n = std::min<std::size_t>(65535, raw.size() - start);
    const bool last = start + n >= raw.size();
    zlib.push_back(last ? 1 : 0);
    zlib.push_back(static_cast<std::uint8_t>(n & 0xFF));
    zlib.push_back(static_cast<std::uint8_t>(n >> 8));
    zlib.push_back(static_cast<std::uint8_t>(~n & 0xFF));
    zlib.push_back(static_cast<std::uint8_t>((~n >> 8) & 0xFF));
    zlib.insert(zlib.end(), raw.begin() + static_cast<std::ptrdiff_t>(start),
                raw.begin() + static_cast<std::ptrdiff_t>(start + n));
    if (last) break;
  }
  std::uint32_t a = 1, b = 0;  // Adler-32
  for (std::uint8_t v : raw) {
    a = (a + v) % 65521;
    b = (b + a) % 65521;
  }
  AppendBigEndian32(zlib, b << 16 | a);

  std::vector<std::uint8_t> png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  const auto chunk = [&](const char* type, const std::vector<std::uint8_t>& data) {
    AppendBigEndian32(png, static_cast<std::uint32_t>(data.size()));
    const std::size_t type_at = png.size();
    png.insert(png.end(), type, type + 4);
    png.insert(png.end(), data.begin(), data.end());
    AppendBigEndian32(png, Crc32(&png[type_at], png.size() - type_at));
  };
  std::vector<std::uint8_t> header;
  AppendBigEndian32(header, static_cast<std::uint32_t>(width));
  AppendBigEndian32(header, static_cast<std::uint32_t>(height));
  header.insert(header.end(), {static_cast<std::uint8_t>(bit_depth),
                               static_cast<std::uint8_t>(color_type), 0, 0, 0});
  chunk("IHDR", header);
  chunk("IDAT", zlib);
  chunk("IEND", {});
  return png;
}

// A valid 1x1 RGBA PNG whose header (CRC and all) claims width x height: what a hostile
// file looks like to a decoder that trusts the header.
inline std::vector<std::uint8_t> PngClaiming(std::uint32_t width, std::uint32_t height) {
  std::vector<std::uint8_t> png = EncodePng(1, 1, 6, 8, {1, 2, 3, 4});
  std::vector<std::uint8_t> size;
  AppendBigEndian32(size, width);
  AppendBigEndian32(size, height);
  std::copy(size.begin(), size.end(), png.begin() + 16);  // IHDR data starts at byte 16
  std::vector<std::uint8_t> crc;
  AppendBigEndian32(crc, Crc32(&png[12], 17));  // over "IHDR" and its 13 bytes
  std::copy(crc.begin(), crc.end(), png.begin() + 29);
  return png;
}

inline void WriteFile(const std::filesystem::path& path, const void* data, std::size_t size) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(static_cast<const char*>(data), static_cast<std::streamsize>(size));
  if (!out) throw std::runtime_error("cannot write " + path.string());
}
inline void WriteFile(const std::filesystem::path& path, const std::string& text) {
  WriteFile(path, text.data(), text.size());
}
inline void WriteFile(const std::filesystem::path& path, const std::vector<std::uint8_t>& bytes) {
  WriteFile(path, bytes.data(), bytes.size());
}

enum class BufferStorage { kExternalFile, kDataUri };

// Builds a glTF document with one binary buffer (buffer 0).
class GltfBuilder {
 public:
  GltfBuilder() { doc["asset"] = Json::Object({{"version", "2.0"}}); }

  Json doc;
  std::vector<std::uint8_t> bin;

  // Appends bytes to the buffer (4-byte aligned) as a new buffer view; returns its index.
  int AddView(const void* data, std::size_t size, std::size_t stride = 0) {
    while (bin.size() % 4 != 0) bin.push_back(0);
    const std::size_t offset = bin.size();
    const auto* bytes = static_cast<const std::uint8_t*>(data);
    bin.insert(bin.end(), bytes, bytes + size);
    Json view = Json::Object({{"buffer", 0}, {"byteOffset", offset}, {"byteLength", size}});
    if (stride != 0) view["byteStride"] = stride;
    return doc["bufferViews"].push_back(view);
  }
  template <typename T>
  int AddView(const std::vector<T>& values, std::size_t stride = 0) {
    return AddView(values.data(), values.size() * sizeof(T), stride);
  }

  int AddAccessor(int view, int component_type, const char* type, std::size_t count,
                  std::size_t byte_offset = 0, bool normalized = false) {
    Json accessor =
        Json::Object({{"componentType", component_type}, {"count", count}, {"type", type}});
    if (view >= 0) accessor["bufferView"] = view;
    if (byte_offset != 0) accessor["byteOffset"] = byte_offset;
    if (normalized) accessor["normalized"] = true;
    return doc["accessors"].push_back(accessor);
  }

  int AddVec3(const std::vector<glm::vec3>& values) {
    return AddAccessor(AddView(values), kFloat, "VEC3", values.size());
  }
  int AddVec2(const std::vector<glm::vec2>& values) {
    return AddAccessor(AddView(values), kFloat, "VEC2", values.size());
  }
  template <typename T>
  int AddScalars(const std::vector<T>& values, int component_type) {
    return AddAccessor(AddView(values), component_type, "SCALAR", values.size());
  }

  // A mesh with one primitive; returns the mesh index.
  int AddMesh(Json primitive, const std::string& name = "") {
    Json mesh = Json::Object({{"primitives", Json::Array({std::move(primitive)})}});
    if (!name.empty()) mesh["name"] = name;
    return doc["meshes"].push_back(mesh);
  }
  // A triangle-list mesh from positions (and optional indices accessor).
  int AddTriangleMesh(const std::vector<glm::vec3>& positions, int indices = -1) {
    Json primitive =
        Json::Object({{"attributes", Json::Object({{"POSITION", AddVec3(positions)}})}});
    if (indices >= 0) primitive["indices"] = indices;
    return AddMesh(primitive);
  }
  int AddNode(Json node) { return doc["nodes"].push_back(std::move(node)); }
  int AddScene(const std::vector<int>& roots) {
    return doc["scenes"].push_back(Json::Object({{"nodes", Json::ArrayOf(roots)}}));
  }

  // Writes `path` (.gltf) and, for kExternalFile, the buffer next to it as <stem>.bin.
  std::filesystem::path WriteGltf(const std::filesystem::path& path,
                                  BufferStorage storage = BufferStorage::kExternalFile) {
    Json out = doc;
    if (!bin.empty() && !out.contains("buffers")) {
      Json buffer = Json::Object({{"byteLength", bin.size()}});
      if (storage == BufferStorage::kExternalFile) {
        const std::string bin_name = path.stem().string() + ".bin";
        WriteFile(path.parent_path() / bin_name, bin);
        buffer["uri"] = bin_name;
      } else {
        buffer["uri"] = "data:application/octet-stream;base64," + Base64(bin);
      }
      out["buffers"] = Json::Array({buffer});
    }
    WriteFile(path, out.Dump());
    return path;
  }

  std::vector<std::uint8_t> Glb() const {
    Json out = doc;
    std::vector<std::uint8_t> payload = bin;
    while (payload.size() % 4 != 0) payload.push_back(0);
    if (!bin.empty() && !out.contains("buffers")) {
      out["buffers"] = Json::Array({Json::Object({{"byteLength", bin.size()}})});
    }
    std::string json = out.Dump();
    while (json.size() % 4 != 0) json += ' ';
    std::vector<std::uint8_t> glb;
    const auto u32 = [&glb](std::uint32_t v) {
      for (int k = 0; k < 4; ++k) glb.push_back(static_cast<std::uint8_t>(v >> (8 * k)));
    };
    const std::size_t total = 12 + 8 + json.size() + (payload.empty() ? 0 : 8 + payload.size());
    glb.insert(glb.end(), {'g', 'l', 'T', 'F'});
    u32(2);
    u32(static_cast<std::uint32_t>(total));
    u32(static_cast<std::uint32_t>(json.size()));
    u32(0x4E4F534Au);  // "JSON"
    glb.insert(glb.end(), json.begin(), json.end());
    if (!payload.empty()) {
      u32(static_cast<std::uint32_t>(payload.size()));
      u32(0x004E4942u);  // "BIN\0"
      glb.insert(glb.end(), payload.begin(), payload.end());
    }
    return glb;
  }
  std::filesystem::path WriteGlb(const std::filesystem::path& path) const {
    WriteFile(path, Glb());
    return path;
  }
};

// Deterministic PRNG for the mutation tests (xorshift64*).
class Prng {
 public:
  explicit Prng(std::uint64_t seed) : state_(seed ? seed : 1) {}
  std::uint64_t Next() {
    state_ ^= state_ >> 12;
    state_ ^= state_ << 25;
    state_ ^= state_ >> 27;
    return state_ * 0x2545F4914F6CDD1Dull;
  }
  std::size_t Below(std::size_t n) { return static_cast<std::size_t>(Next() % n); }

 private:
  std::uint64_t state_;
};

}  // namespace gltf_test
