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
  int channels_in_file = 0;
  long long non_finite = 0;  // values kept as they are (accept_non_finite); postfx sanitises
  bool grey = false;         // one channel (or two: grey + alpha) became R = G = B
  bool decoded_srgb = false;
  std::string format;  // the file's pixel type, e.g. "uint8", "half"
};

// Limits on colour and depth files, checked from the header before pixels are allocated
// (RuntimeError naming the size): 8K frames fit with room, a hostile header does not.
inline constexpr int kMaxImageSide = 16384;
inline constexpr long long kMaxImagePixels = 1LL << 26;  // 64 Mpx
inline constexpr int kMaxImageChannels = 64;
inline constexpr long long kMaxImageValues = 1LL << 28;  // pixels x channels: 1 GiB as float

// First three channels (R, G, B by name when present) as linear float. A NaN or infinite value
// is a RuntimeError naming the first, unless accept_non_finite: then it is kept (and counted
// in info) for DepthOfField, whose shared passes sanitise it.
postfx::RgbImage read_color(const std::string& path, Encoding encoding, ColorInfo* info = nullptr,
                            bool accept_non_finite = false);

// "FILE" or "FILE:CHANNEL". A path that exists as given is never split at a colon.
struct DepthSource {
  std::string path, channel;  // channel empty: "Z" if the file has one, else the first
};
DepthSource parse_depth_source(const std::string& arg);

// Depth in metres along the view axis; +inf (sky) is allowed, NaN / -inf / negative values
// throw a RuntimeError naming the first bad pixel. Integer pixel formats are refused.
// *channel_used receives the channel name read. accept_non_finite keeps NaN and negative
// depth (postfx takes them as sky) and counts them in *bad.
postfx::Plane read_depth(const DepthSource& src, std::string* channel_used = nullptr,
                         bool accept_non_finite = false, long long* bad = nullptr);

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
