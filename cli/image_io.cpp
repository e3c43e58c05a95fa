#include "image_io.h"

#include <fcntl.h>
#include <unistd.h>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
#include <memory>
#include <system_error>
#include <vector>

#include "args.h"
#include "base/srgb.h"
#include "layers.h"

namespace fs = std::filesystem;

namespace dofcli {

// In double, as image files have always been decoded and encoded here.
float srgb_to_linear(float v) {
  return static_cast<float>(base::srgb_to_linear(static_cast<double>(v)));
}

float linear_to_srgb(float v) {
  return static_cast<float>(base::linear_to_srgb(static_cast<double>(v)));
}

namespace {

std::string quoted(const std::string& s) {
  return "'" + s + "'";
}

std::string pixel_name(int x, int y) {
  return "pixel (" + std::to_string(x) + ", " + std::to_string(y) + ")";
}

std::string value_name(float v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v < 0 ? "-inf" : "+inf";
  return format_number(v);
}

// The checks on one part's header, before any pixel buffer: a 200-byte PNG may claim
// 60000x60000.
void check_header(const OIIO::ImageSpec& spec, const std::string& path, const std::string& what) {
  if (spec.deep)
    throw RuntimeError(what + " file " + quoted(path) + " is a deep image; not supported");
  if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0 || spec.depth > 1)
    throw RuntimeError(what + " file " + quoted(path) + " is not a 2-D image with pixels");
  const long long pixels = static_cast<long long>(spec.width) * spec.height;
  if (spec.width > kMaxImageSide || spec.height > kMaxImageSide || pixels > kMaxImagePixels)
    throw RuntimeError(what + " file " + quoted(path) + " is " + std::to_string(spec.width) + "x" +
                       std::to_string(spec.height) + " pixels, over the limit (sides up to " +
                       std::to_string(kMaxImageSide) + ", " + std::to_string(kMaxImagePixels) +
                       " pixels)");
}

// Opens an image for reading, with one clear message for a missing, unreadable or deep file.
std::unique_ptr<OIIO::ImageInput> open_input(const std::string& path, const std::string& what) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw RuntimeError(what + " file " + quoted(path) + " does not exist");
  if (fs::is_directory(path, ec))
    throw RuntimeError(what + " file " + quoted(path) + " is a folder");
  auto in = OIIO::ImageInput::open(path);
  if (!in) {
    std::string why = OIIO::geterror();
    if (why.empty()) why = "not an image OpenImageIO can read";
    throw RuntimeError("cannot read " + what + " file " + quoted(path) + ": " + why);
  }
  check_header(in->spec(), path, what);
  return in;
}

// Every channel of every part (OpenImageIO's subimages: a multi-part EXR's parts), in order.
// A channel of a multi-part file is named with its part's name in front unless it already
// starts with it (Blender's parts hold "ViewLayer.Combined.R" in part "ViewLayer.Combined").
struct ChannelTable {
  struct Where {
    int part, index;
  };
  std::vector<std::string> names;
  std::vector<Where> at;
  std::vector<OIIO::ImageSpec> parts;
};

ChannelTable list_channels(OIIO::ImageInput& in, const std::string& path, const std::string& what) {
  ChannelTable t;
  for (int p = 0; in.seek_subimage(p, 0); ++p) {
    check_header(in.spec(), path, what);
    t.parts.push_back(in.spec());
    if (static_cast<long long>(t.names.size()) + in.spec().nchannels > kMaxImageChannels)
      throw RuntimeError(what + " file " + quoted(path) + " has more than " +
                         std::to_string(kMaxImageChannels) + " channels, over the limit");
  }
  (void)in.geterror();  // seeking past the last part may leave a message
  const bool multi_part = t.parts.size() > 1;
  for (int p = 0; p < static_cast<int>(t.parts.size()); ++p) {
    const OIIO::ImageSpec& spec = t.parts[p];
    const std::string part = spec.get_string_attribute("oiio:subimagename");
    for (int i = 0; i < spec.nchannels; ++i) {
      // Appended: GCC 12's -Wrestrict misfires on "literal" + std::string here.
      std::string name = i < static_cast<int>(spec.channelnames.size())
                             ? spec.channelnames[i]
                             : std::string(1, '#').append(std::to_string(i));
      if (multi_part && !part.empty() && name.rfind(part + ".", 0) != 0) name = part + "." + name;
      t.names.push_back(name);
      t.at.push_back({p, i});
    }
  }
  return t;
}

// Channels [chbegin, chend) of one part, interleaved, as float.
std::vector<float> read_channels(OIIO::ImageInput& in, const ChannelTable& t, int part, int chbegin,
                                 int chend, const std::string& path, const std::string& what) {
  const OIIO::ImageSpec& spec = t.parts[part];
  const long long values = static_cast<long long>(spec.width) * spec.height * (chend - chbegin);
  if (values > kMaxImageValues)
    throw RuntimeError(
        what + " file " + quoted(path) + ": reading " + std::to_string(chend - chbegin) +
        " channels of " + std::to_string(spec.width) + "x" + std::to_string(spec.height) +
        " pixels is over the limit of " + std::to_string(kMaxImageValues) + " values");
  std::vector<float> buf(static_cast<std::size_t>(values));
  if (!in.read_image(part, 0, chbegin, chend, OIIO::TypeDesc::FLOAT, buf.data())) {
    std::string why = in.geterror();
    if (why.empty()) why = OIIO::geterror();
    throw RuntimeError("cannot read the pixels of " + what + " file " + quoted(path) + ": " + why);
  }
  return buf;
}

// "ViewLayer.Combined.{R,G,B}" for three channels sharing a prefix, else "R, G, B".
std::string describe_channels(const std::vector<std::string>& names) {
  const std::size_t dot = names.front().rfind('.');
  std::string prefix = dot == std::string::npos ? "" : names.front().substr(0, dot + 1);
  for (const std::string& n : names)
    if (prefix.empty() || n.rfind(prefix, 0) != 0 || n.find('.', prefix.size()) != n.npos)
      prefix.clear();
  std::string s;
  for (const std::string& n : names)
    s += (s.empty() ? "" : prefix.empty() ? ", " : ",") + n.substr(prefix.size());
  return prefix.empty() ? s : prefix + "{" + s + "}";
}

std::string lower_extension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

fs::path folder_of(const std::string& path) {
  fs::path dir = fs::path(path).parent_path();
  return dir.empty() ? fs::path(".") : dir;
}

// The temporary file being written, for the signal handler: SIGINT or SIGTERM mid-write
// removes it before the process dies, so an interrupted run leaves no partial file.
char g_partial[4096];
volatile std::sig_atomic_t g_partial_set = 0;

extern "C" void remove_partial_and_die(int sig) {
  if (g_partial_set) ::unlink(g_partial);
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

void install_partial_cleanup() {
  static const bool installed = [] {
    for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
      struct sigaction sa {};
      sa.sa_handler = remove_partial_and_die;
      sigemptyset(&sa.sa_mask);
      ::sigaction(sig, &sa, nullptr);
    }
    return true;
  }();
  (void)installed;
}

// Every byte to fd, then fsync: a full disk (ENOSPC) or an I/O error is an error here, where
// buffered writes through stdio would lose it at close.
std::string write_all(int fd, const std::vector<unsigned char>& bytes, bool sync) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return std::strerror(n < 0 ? errno : ENOSPC);
    done += static_cast<std::size_t>(n);
  }
  if (sync && ::fsync(fd) != 0) return std::strerror(errno);
  return {};
}

// Encodes in memory, then writes a temporary file next to `path` and renames it over `path`
// only once every byte is on disk. An existing output that is not a regular file (/dev/full,
// a pipe) is written in place: renaming over a device would replace it.
void write_atomically(const std::string& path, const OIIO::ImageSpec& spec, OIIO::TypeDesc type,
                      const void* pixels) {
  const fs::path target(path);
  auto fail = [&](const std::string& why) {
    throw RuntimeError("cannot write " + quoted(path) + ": " + why);
  };
  // The plugin is chosen by the real name's extension.
  auto out = OIIO::ImageOutput::create(path);
  if (!out) fail(OIIO::geterror());
  std::vector<unsigned char> encoded;
  OIIO::Filesystem::IOVecOutput memory(encoded);
  if (!out->supports("ioproxy") || !out->set_ioproxy(&memory)) fail("no in-memory writer");
  if (!out->open(path, spec)) fail(out->geterror());
  if (!out->write_image(type, pixels)) {
    const std::string why = out->geterror();
    out->close();
    fail(why);
  }
  if (!out->close()) fail(out->geterror());
  out.reset();

  std::error_code type_ec;
  if (fs::exists(target, type_ec) && !fs::is_regular_file(target, type_ec)) {
    const int fd = ::open(path.c_str(), O_WRONLY | O_CLOEXEC);
    if (fd < 0) fail(std::strerror(errno));
    const std::string why = write_all(fd, encoded, false);
    ::close(fd);
    if (!why.empty()) fail(why);
    return;
  }
  // Appended piece by piece: GCC 12's -Wrestrict misfires on "literal" + std::string here.
  std::string tmp_name(1, '.');
  tmp_name.append(target.filename().string()).append(".tmp-").append(std::to_string(::getpid()));
  const fs::path tmp = folder_of(path) / tmp_name;
  if (tmp.string().size() >= sizeof g_partial) fail("path too long");
  install_partial_cleanup();
  std::strcpy(g_partial, tmp.c_str());
  g_partial_set = 1;
  auto fail_removing = [&](const std::string& why) {
    ::unlink(tmp.c_str());
    g_partial_set = 0;
    fail(why);
  };
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0) fail_removing(std::strerror(errno));
  std::string why = write_all(fd, encoded, true);
  if (::close(fd) != 0 && why.empty()) why = std::strerror(errno);
  if (!why.empty()) fail_removing(why);
  std::error_code ec;
  fs::rename(tmp, target, ec);
  if (ec) fail_removing(ec.message());
  g_partial_set = 0;
}

}  // namespace

postfx::RgbImage read_color(const ColorSource& src, Encoding encoding, ColorInfo* info,
                            bool accept_non_finite, const std::string& view_layer,
                            const std::string& depth_layer) {
  const std::string& path = src.path;
  auto in = open_input(path, "colour");
  const ChannelTable t = list_channels(*in, path, "colour");
  const ColorChannels pick = pick_color_channels(t.names, src.layer, view_layer, depth_layer, path);
  // The three channels, read together when they are in one part (as a layer's always are).
  struct ChannelPlane {
    const float* data;
    int stride;
  };
  std::vector<std::vector<float>> bufs;
  std::array<ChannelPlane, 3> planes{};
  const ChannelTable::Where first = t.at[pick.rgb[0]];
  const bool one_part = std::all_of(pick.rgb.begin(), pick.rgb.end(),
                                    [&](int c) { return t.at[c].part == first.part; });
  if (one_part) {
    int lo = t.at[pick.rgb[0]].index, hi = lo;
    for (int c : pick.rgb) lo = std::min(lo, t.at[c].index), hi = std::max(hi, t.at[c].index);
    bufs.push_back(read_channels(*in, t, first.part, lo, hi + 1, path, "colour"));
    for (int ch = 0; ch < 3; ++ch)
      planes[ch] = {bufs[0].data() + (t.at[pick.rgb[ch]].index - lo), hi + 1 - lo};
  } else {
    for (int ch = 0; ch < 3; ++ch) {
      const ChannelTable::Where at = t.at[pick.rgb[ch]];
      bufs.push_back(read_channels(*in, t, at.part, at.index, at.index + 1, path, "colour"));
      planes[ch] = {bufs.back().data(), 1};
    }
  }
  const OIIO::ImageSpec& spec = t.parts[first.part];
  const int w = spec.width, h = spec.height;
  for (int c : pick.rgb)
    if (t.parts[t.at[c].part].width != w || t.parts[t.at[c].part].height != h)
      throw RuntimeError("colour file " + quoted(path) + ": channels " + t.names[pick.rgb[0]] +
                         " and " + t.names[c] + " are in parts of different sizes");
  const OIIO::TypeDesc format = spec.channelformat(first.index);
  const bool decode =
      encoding == Encoding::Srgb || (encoding == Encoding::Auto && !format.is_floating_point());
  postfx::RgbImage img(w, h);
  long long non_finite = 0;
  for (int ch = 0; ch < 3; ++ch)
    for (int y = 0; y < h; ++y) {
      float* row = img.c[ch].row(y);
      const ChannelPlane p = planes[ch];
      const float* in_row = p.data + static_cast<std::size_t>(y) * w * p.stride;
      for (int x = 0; x < w; ++x) {
        const float v = in_row[static_cast<std::size_t>(x) * p.stride];
        if (!std::isfinite(v) && accept_non_finite) {
          ++non_finite;
          row[x] = v;
          continue;
        }
        if (!std::isfinite(v))
          throw RuntimeError("colour file " + quoted(path) + " has a non-finite value (" +
                             value_name(v) + ") at " + pixel_name(x, y) +
                             "; colour must be finite");
        row[x] = decode ? srgb_to_linear(v) : v;
      }
    }
  if (info) {
    info->channels_in_file = static_cast<int>(t.names.size());
    info->non_finite = non_finite;
    info->grey = pick.grey;
    info->decoded_srgb = decode;
    info->format = format.c_str();
    info->channels =
        pick.grey
            ? t.names[pick.rgb[0]]
            : describe_channels({t.names[pick.rgb[0]], t.names[pick.rgb[1]], t.names[pick.rgb[2]]});
  }
  return img;
}

namespace {

// FILE or FILE:NAME; a path that exists as given is never split.
std::pair<std::string, std::string> split_source(const std::string& arg, const std::string& flag,
                                                 const std::string& name) {
  std::error_code ec;
  const std::size_t colon = arg.rfind(':');
  if (colon == std::string::npos || fs::exists(arg, ec)) return {arg, ""};
  std::pair<std::string, std::string> s{arg.substr(0, colon), arg.substr(colon + 1)};
  if (s.first.empty() || s.second.empty())
    throw UsageError("--" + flag + " " + quoted(arg) + ": expected FILE or FILE:" + name);
  return s;
}

}  // namespace

ColorSource parse_color_source(const std::string& arg) {
  auto [path, layer] = split_source(arg, "color", "LAYER");
  return {path, layer};
}

DepthSource parse_depth_source(const std::string& arg) {
  auto [path, channel] = split_source(arg, "depth", "CHANNEL");
  return {path, channel};
}

postfx::Plane read_depth(const DepthSource& src, DepthInfo* info, bool accept_non_finite,
                         const std::string& view_layer) {
  auto in = open_input(src.path, "depth");
  const ChannelTable t = list_channels(*in, src.path, "depth");
  const DepthChannel pick = pick_depth_channel(t.names, src.channel, view_layer, src.path);
  const ChannelTable::Where at = t.at[pick.index];
  const OIIO::ImageSpec& spec = t.parts[at.part];
  const std::string& name = t.names[pick.index];
  if (!spec.channelformat(at.index).is_floating_point())
    throw RuntimeError("depth channel " + quoted(name) + " of " + quoted(src.path) + " is " +
                       spec.channelformat(at.index).c_str() +
                       "; depth must be a float (EXR) channel in metres");
  const std::vector<float> buf =
      read_channels(*in, t, at.part, at.index, at.index + 1, src.path, "depth");
  const int w = spec.width, h = spec.height;
  postfx::Plane depth(w, h);
  long long bad = 0, sky = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      float v = buf[static_cast<std::size_t>(y) * w + x];
      if ((std::isnan(v) || v < 0) && accept_non_finite) {
        ++bad;
      } else if (std::isnan(v) || v < 0) {
        throw RuntimeError("depth " + quoted(name) + " of " + quoted(src.path) + " is " +
                           value_name(v) + " at " + pixel_name(x, y) +
                           "; depth must be >= 0 m or +inf (sky)");
      } else if (v >= kSkyDepthM && std::isfinite(v)) {
        v = std::numeric_limits<float>::infinity();
        ++sky;
      }
      depth.at(x, y) = v;
    }
  if (info) *info = {name, pick.layer, bad, sky};
  return depth;
}

std::string depth_layer(const DepthSource& src, const std::string& view_layer) {
  auto in = open_input(src.path, "depth");
  const ChannelTable t = list_channels(*in, src.path, "depth");
  return pick_depth_channel(t.names, src.channel, view_layer, src.path).layer;
}

float blender_lens_mm(const std::string& path) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) {
    (void)OIIO::geterror();  // clear it
    return 0;
  }
  // Only in a file Blender wrote: "Lens" is no standard attribute, another tool may mean
  // something else by it. Multilayer EXRs carry BlenderMultiChannel, newer ones Software.
  const OIIO::ImageSpec& spec = in->spec();
  const bool blender = !spec.get_string_attribute("BlenderMultiChannel").empty() ||
                       spec.get_string_attribute("Software").rfind("Blender", 0) == 0;
  const std::string lens = spec.get_string_attribute("Lens");  // "%.2f" mm
  if (!blender || lens.empty()) return 0;
  char* end = nullptr;
  const double mm = std::strtod(lens.c_str(), &end);
  return end == lens.c_str() + lens.size() && mm > 0 && mm < 1e6 ? static_cast<float>(mm) : 0;
}

OutputKind output_kind(const std::string& path, bool half) {
  const std::string ext = lower_extension(path);
  if (ext == ".exr") return half ? OutputKind::ExrHalf : OutputKind::ExrFloat;
  if (ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".tif" || ext == ".tiff") {
    if (half) throw UsageError("--half applies to EXR output only, not " + quoted(path));
    return OutputKind::Ldr8;
  }
  throw UsageError("cannot tell the output format of " + quoted(path) +
                   " (use .exr, .png, .jpg, .jpeg, .tif or .tiff)");
}

const char* describe(OutputKind kind) {
  switch (kind) {
    case OutputKind::ExrFloat: return "linear float EXR";
    case OutputKind::ExrHalf: return "linear half EXR";
    case OutputKind::Ldr8: return "8-bit sRGB, exposure then clamp";
  }
  return "?";
}

void check_output_path(const std::string& out, const std::string& flag,
                       std::initializer_list<std::string> inputs) {
  std::error_code ec;
  for (const std::string& in : inputs)
    if (fs::exists(out, ec) && fs::equivalent(out, in, ec))
      throw UsageError("--" + flag + " " + quoted(out) + " is the input file " + quoted(in) +
                       "; refusing to overwrite an input");
  if (fs::is_directory(out, ec)) throw RuntimeError("output " + quoted(out) + " is a folder");
  if (fs::exists(out, ec) && !fs::is_regular_file(out, ec)) return;  // a device: written in place
  const fs::path dir = folder_of(out);
  if (!fs::is_directory(dir, ec))
    throw RuntimeError("output folder " + quoted(dir.string()) + " does not exist");
  if (::access(dir.c_str(), W_OK) != 0)
    throw RuntimeError("output folder " + quoted(dir.string()) + " is not writable");
}

void write_rgb(const std::string& path, const postfx::ConstRgbView& img, OutputKind kind,
               float exposure_ev) {
  const int w = img.width(), h = img.height();
  const std::size_t n = static_cast<std::size_t>(w) * h * 3;
  OIIO::ImageSpec spec(w, h, 3, OIIO::TypeDesc::FLOAT);
  spec.channelnames = {"R", "G", "B"};
  if (kind == OutputKind::Ldr8) {
    const float scale = std::exp2(exposure_ev);
    std::vector<std::uint8_t> px(n);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        for (int ch = 0; ch < 3; ++ch) {
          float v = img.c[ch].at(x, y) * scale;
          v = std::isnan(v) ? 0.0f : std::clamp(v, 0.0f, 1.0f);
          px[(static_cast<std::size_t>(y) * w + x) * 3 + ch] =
              static_cast<std::uint8_t>(std::lround(linear_to_srgb(v) * 255.0f));
        }
    spec.set_format(OIIO::TypeDesc::UINT8);
    spec.attribute("oiio:ColorSpace", "sRGB");
    write_atomically(path, spec, OIIO::TypeDesc::UINT8, px.data());
    return;
  }
  constexpr float kHalfMax = 65504.0f;
  std::vector<float> px(n);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int ch = 0; ch < 3; ++ch) {
        float v = img.c[ch].at(x, y);
        if (kind == OutputKind::ExrHalf) v = std::clamp(v, -kHalfMax, kHalfMax);
        px[(static_cast<std::size_t>(y) * w + x) * 3 + ch] = v;
      }
  spec.set_format(kind == OutputKind::ExrHalf ? OIIO::TypeDesc::HALF : OIIO::TypeDesc::FLOAT);
  spec.attribute("oiio:ColorSpace", "Linear");
  spec.attribute("compression", "zip");
  write_atomically(path, spec, OIIO::TypeDesc::FLOAT, px.data());
}

void write_plane_exr(const std::string& path, postfx::ConstImageView plane,
                     const std::string& channel) {
  if (lower_extension(path) != ".exr")
    throw UsageError("a depth map needs an .exr output, not " + quoted(path));
  const int w = plane.width, h = plane.height;
  std::vector<float> px(static_cast<std::size_t>(w) * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) px[static_cast<std::size_t>(y) * w + x] = plane.at(x, y);
  OIIO::ImageSpec spec(w, h, 1, OIIO::TypeDesc::FLOAT);
  spec.channelnames = {channel};
  spec.attribute("compression", "zip");
  write_atomically(path, spec, OIIO::TypeDesc::FLOAT, px.data());
}

std::string read_string_attribute(const std::string& path, const std::string& name) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) {
    (void)OIIO::geterror();  // clear it
    return {};
  }
  return in->spec().get_string_attribute(name);
}

void write_rgbz_exr(const std::string& path, const postfx::ConstRgbView& img,
                    postfx::ConstImageView depth, bool half, const std::string& checksum) {
  if (lower_extension(path) != ".exr")
    throw UsageError("colour with a depth channel needs an .exr output, not " + quoted(path));
  const int w = img.width(), h = img.height();
  constexpr float kHalfMax = 65504.0f;
  std::vector<float> px(static_cast<std::size_t>(w) * h * 4);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      float* p = &px[(static_cast<std::size_t>(y) * w + x) * 4];
      for (int ch = 0; ch < 3; ++ch) {
        const float v = img.c[ch].at(x, y);
        p[ch] = half ? std::clamp(v, -kHalfMax, kHalfMax) : v;
      }
      p[3] = depth.at(x, y);
    }
  OIIO::ImageSpec spec(w, h, 4, OIIO::TypeDesc::FLOAT);
  spec.channelnames = {"R", "G", "B", "Z"};
  spec.alpha_channel = -1;
  spec.z_channel = 3;
  // Depth stays 32-bit float even when the colour is half: +inf and metres need the range.
  if (half)
    spec.channelformats = {OIIO::TypeDesc::HALF, OIIO::TypeDesc::HALF, OIIO::TypeDesc::HALF,
                           OIIO::TypeDesc::FLOAT};
  spec.attribute("oiio:ColorSpace", "Linear");
  if (!checksum.empty()) spec.attribute("bokeh:checksum", checksum);
  spec.attribute("compression", "zip");
  write_atomically(path, spec, OIIO::TypeDesc::FLOAT, px.data());
}

}  // namespace dofcli
