// Image files for the dof subcommands, through OpenImageIO: colour in as linear float,
// depth in as metres, output written atomically (temporary file in the same folder, then
// rename) as linear EXR or tone-mapped 8-bit sRGB. Failures throw RuntimeError.
#pragma once

#include <initializer_list>
#include <string>

#include "postfx/image.h"

namespace dofcli {

// How 8/16-bit integer and float inputs are decoded into linear light.
enum class Encoding {
  Auto,    // integer pixel formats (8/16-bit PNG, JPEG, TIFF) are sRGB; float/half is linear
  Srgb,    // always decode the sRGB transfer curve
  Linear,  // never decode
};

struct ColorInfo {
  int channels_in_file = 0;  // in all parts of a multi-part EXR
  long long non_finite = 0;  // values kept as they are (accept_non_finite); postfx sanitises
  bool grey = false;         // one channel (or two: grey + alpha) became R = G = B
  bool decoded_srgb = false;
  std::string format;    // the pixel type of the channels read, e.g. "uint8", "half"
  std::string channels;  // the channels read: "R, G, B", "ViewLayer.Combined.{R,G,B}"
};

// Limits on colour and depth files, checked from the header before pixels are allocated
// (RuntimeError naming the size): 8K frames fit with room, a hostile header does not. A
// multilayer EXR may hold many passes; only the channels used are read.
inline constexpr int kMaxImageSide = 16384;
inline constexpr long long kMaxImagePixels = 1LL << 26;  // 64 Mpx
inline constexpr int kMaxImageChannels = 1024;           // in all parts together
inline constexpr long long kMaxImageValues = 1LL << 28;  // pixels x channels read: 1 GiB as float

// Depths this far or farther are sky and become +inf: Blender Cycles writes 1e10 m where its
// Z pass sees the background. (The CoC of 1e10 m and of +inf are the same float.)
inline constexpr float kSkyDepthM = 1e10f;

// "FILE" or "FILE:NAME" (--color FILE[:LAYER], --depth FILE[:CHANNEL]). A path that exists
// as given is never split at a colon.
struct ColorSource {
  std::string path, layer;  // layer empty: chosen from the names (cli/layers.h)
};
struct DepthSource {
  std::string path, channel;  // channel empty: chosen from the names (cli/layers.h)
};
ColorSource parse_color_source(const std::string& arg);
DepthSource parse_depth_source(const std::string& arg);

// Linear float colour: the channels pick_color_channels (cli/layers.h) chooses among all the
// file's channels (every part of a multi-part EXR), with view_layer (--layer) and the depth's
// layer. A NaN or infinite value is a RuntimeError naming the first, unless accept_non_finite:
// then it is kept (and counted in info) for DepthOfField, whose shared passes sanitise it.
postfx::RgbImage read_color(const ColorSource& src, Encoding encoding, ColorInfo* info = nullptr,
                            bool accept_non_finite = false, const std::string& view_layer = "",
                            const std::string& depth_layer = "");
inline postfx::RgbImage read_color(const std::string& path, Encoding encoding,
                                   ColorInfo* info = nullptr, bool accept_non_finite = false) {
  return read_color(ColorSource{path, ""}, encoding, info, accept_non_finite);
}

struct DepthInfo {
  std::string channel;  // the channel read
  std::string layer;    // its layer ("ViewLayer" for ViewLayer.Depth.Z), for the colour's choice
  long long bad = 0;    // NaN or negative depths kept (accept_non_finite)
  long long sky = 0;    // depths >= kSkyDepthM made +inf
};

// Depth in metres along the view axis from the channel pick_depth_channel (cli/layers.h)
// chooses; +inf (sky) is allowed and depths >= kSkyDepthM become +inf; NaN / -inf / negative
// values throw a RuntimeError naming the first bad pixel. Integer pixel formats are refused.
// accept_non_finite keeps NaN and negative depth (postfx takes them as sky), counted in info.
postfx::Plane read_depth(const DepthSource& src, DepthInfo* info = nullptr,
                         bool accept_non_finite = false, const std::string& view_layer = "");

// The layer read_depth takes the depth from (DepthInfo::layer), from the header alone, so the
// colour can be read first.
std::string depth_layer(const DepthSource& src, const std::string& view_layer = "");

// The focal length Blender stamps into a render's header (the "Lens" metadata field, in mm,
// written when Output Properties > Metadata > Lens is on), in a file Blender wrote; 0 if none.
float blender_lens_mm(const std::string& path);

enum class OutputKind {
  ExrFloat,  // linear, 32-bit float R, G, B
  ExrHalf,   // linear, 16-bit half (values clamped to +-65504, the largest finite half)
  Ldr8,      // 8-bit sRGB after tone mapping: exposure, clamp to [0, 1], sRGB encode
};
// From the file name's extension (.exr, .png, .jpg/.jpeg, .tif/.tiff); UsageError otherwise.
OutputKind output_kind(const std::string& path, bool half);
const char* describe(OutputKind kind);

// Checks made before any work: a known extension (UsageError), an existing writable folder
// (RuntimeError), and that the output is not one of the inputs (UsageError).
void check_output_path(const std::string& out, const std::string& flag,
                       std::initializer_list<std::string> inputs);

// Writes atomically; exposure (EV) scales the colour before tone mapping (Ldr8 only).
void write_rgb(const std::string& path, const postfx::ConstRgbView& img, OutputKind kind,
               float exposure_ev = 0.0f);
// One float channel named `channel` (EXR only).
void write_plane_exr(const std::string& path, postfx::ConstImageView plane,
                     const std::string& channel);

// Linear float R, G, B and a depth channel Z (metres) in one EXR, which `dof apply` reads
// as --color FILE --depth FILE (Z is the default depth channel).
// `checksum`, when given, is stored as the string attribute "bokeh:checksum".
void write_rgbz_exr(const std::string& path, const postfx::ConstRgbView& img,
                    postfx::ConstImageView depth, bool half, const std::string& checksum = "");
// A string attribute of an image file's header; "" when absent or unreadable.
std::string read_string_attribute(const std::string& path, const std::string& name);

// The sRGB transfer curve (IEC 61966-2-1), both ways, on [0, 1].
float srgb_to_linear(float v);
float linear_to_srgb(float v);

}  // namespace dofcli
