// The loader's first part: reading the file and checking what tinygltf would trust.
#include "gltf/loader.h"

#include <algorithm>
#include <cctype>
#include <cstring>
#include <exception>
#include <fstream>
#include <limits>

namespace engine::gltf {
namespace {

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

// What the file-system callbacks share: the scene's folder, whether URIs may leave it, and
// the first URI refused (tinygltf only reports "not found", or merely warns for images).
struct FsContext {
  std::string base;  // absolute folder of the scene, no trailing '/'
  bool allow_outside = false;
  std::string refused_uri, refused_why;
};

bool StartsWithNoCase(const std::string& text, const char* prefix) {
  const std::size_t n = std::strlen(prefix);
  if (text.size() < n) return false;
  for (std::size_t i = 0; i < n; ++i) {
    if (std::tolower(static_cast<unsigned char>(text[i])) != prefix[i]) return false;
  }
  return true;
}

bool Inside(const std::filesystem::path& folder, const std::filesystem::path& p) {
  const auto [f, q] = std::mismatch(folder.begin(), folder.end(), p.begin(), p.end());
  return f == folder.end() && q != p.end();
}

// Maps tinygltf's "<base>/<uri>" (the URI already percent-decoded) to the file to open, or ""
// for none. Our own expansion also keeps tinygltf's default, wordexp(), away from URIs.
std::string ResolveUri(const std::string& joined, void* user_data) {
  auto& ctx = *static_cast<FsContext*>(user_data);
  // tinygltf also tries "./<uri>"; looking in the working directory makes "missing file"
  // depend on where we run.
  if (joined.size() <= ctx.base.size() + 1 || joined.compare(0, ctx.base.size(), ctx.base) != 0 ||
      joined[ctx.base.size()] != '/') {
    return {};
  }
  const std::string uri = joined.substr(ctx.base.size() + 1);
  namespace fs = std::filesystem;
  fs::path target;
  std::string why;
  if (StartsWithNoCase(uri, "file:")) {
    std::string rest = uri.substr(5);
    if (rest.rfind("//", 0) == 0) {  // file://host/path: only an empty host or localhost
      rest.erase(0, 2);
      if (StartsWithNoCase(rest, "localhost")) rest.erase(0, 9);
      if (rest.empty() || rest[0] != '/') rest = "/" + rest;
    }
    target = fs::path(rest);
    why = "a file: URI";
  } else if (!uri.empty() && (uri[0] == '/' || uri[0] == '\\')) {
    target = fs::path(uri);
    why = "an absolute path";
  } else {
    target = fs::path(ctx.base) / uri;
    std::error_code ec;
    const fs::path folder = fs::weakly_canonical(fs::path(ctx.base), ec);
    if (!Inside(fs::path(ctx.base), target.lexically_normal())) {
      why = "a path that climbs out of the scene's folder ('..')";
    } else if (const fs::path real = fs::weakly_canonical(target, ec);
               ec || !Inside(folder, real)) {
      why = "a symbolic link that leads out of the scene's folder";
    } else {
      return target.string();
    }
  }
  if (ctx.allow_outside) return target.lexically_normal().string();
  if (ctx.refused_uri.empty()) {
    ctx.refused_uri = uri;
    ctx.refused_why = why;
  }
  return {};
}

bool FileExistsResolved(const std::string& path, void*) {
  return !path.empty() && tinygltf::FileExists(path, nullptr);
}

}  // namespace

std::string Trimmed(std::string text) {
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  for (char& c : text) {
    if (c == '\n') c = ';';
  }
  return text;
}

tinygltf::Model ParseWithTinyGltf(const std::filesystem::path& path, const LoadOptions& options) {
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

  const std::string base_dir =
      std::filesystem::absolute(path).lexically_normal().parent_path().string();
  FsContext fs_context{base_dir, options.allow_outside_paths, {}, {}};
  tinygltf::TinyGLTF parser;
  parser.SetImageLoader(&KeepEncodedImage, nullptr);
  parser.SetFsCallbacks(tinygltf::FsCallbacks{&FileExistsResolved, &ResolveUri,
                                              &tinygltf::ReadWholeFile, &tinygltf::WriteWholeFile,
                                              &fs_context});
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
  if (!fs_context.refused_uri.empty()) {
    Fail("refused URI '" + fs_context.refused_uri + "': " + fs_context.refused_why +
         " (scenes may only read files inside their own folder; --allow-outside-paths lifts "
         "this)");
  }
  if (!ok) Fail("glTF parse error: " + (error.empty() ? "unknown" : Trimmed(error)));
  return model;
}

}  // namespace engine::gltf
