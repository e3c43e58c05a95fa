#include "truth_cache.h"

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>
#include <system_error>

#include <unistd.h>  // isatty, getpid

#include "args.h"
#include "image_io.h"
#include "scene_view.h"

namespace dofcli {
namespace {

namespace fs = std::filesystem;

std::uint64_t fnv1a(const std::string& bytes, std::uint64_t h = 1469598103934665603ull) {
  for (const unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace

std::uint64_t scene_file_hash(const std::string& path) {
  return fnv1a(read_file(path));
}

fs::path default_truth_cache_dir() {
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg)
    return fs::path(xdg) / "bokeh" / "truth";
  if (const char* home = std::getenv("HOME"); home && *home)
    return fs::path(home) / ".cache" / "bokeh" / "truth";
  return fs::temp_directory_path() / "bokeh-truth";
}

void copy_atomically(const fs::path& from, const fs::path& to) {
  std::error_code ec;
  // Appended piece by piece: GCC 12's -Wrestrict misfires on "literal" + std::string here.
  std::string name(1, '.');
  name.append(to.filename().string()).append(".tmp-").append(std::to_string(::getpid()));
  const fs::path tmp = to.parent_path() / name;
  fs::copy_file(from, tmp, fs::copy_options::overwrite_existing, ec);
  if (!ec) fs::rename(tmp, to, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw RuntimeError("cannot write '" + to.string() + "': " + ec.message());
  }
}

fs::path truth_cache_file(const fs::path& dir, const TruthRequest& r) {
  // Every setting that changes a pixel, and the scene's bytes. The version names the order
  // and values of the lens samples (engine/thin_lens.h): v2 was a jittered square grid swept
  // row by row, v3 the scrambled Sobol sequence; a change of the sequence must change it.
  const engine::Camera& c = r.camera;
  const engine::RenderSettings& s = r.settings;
  const base::ThinLens& l = r.lens.lens;  // its sensor width is left out: yfov frames
  std::ostringstream key;
  key.precision(9);
  key << "truth-v3 " << s.width << "x" << s.height << " "
      << (s.shading == engine::Shading::Lit ? "lit" : "unlit") << " " << s.environment.exposure
      << " " << c.position.x << "," << c.position.y << "," << c.position.z << " " << c.forward.x
      << "," << c.forward.y << "," << c.forward.z << " " << c.up.x << "," << c.up.y << "," << c.up.z
      << " " << c.yfov << " " << c.znear << " " << c.zfar << " " << l.focal_length_mm << " "
      << l.f_number << " " << l.focus_m << " " << r.lens.samples;
  if (r.lens.sequence != 0) key << " sequence " << r.lens.sequence;  // 0 adds nothing
  // A round aperture adds nothing, so the entries made before apertures had shapes stay valid.
  if (!l.aperture.is_round())
    key << " aperture " << l.aperture.blades << " " << l.aperture.rotation_deg << " "
        << l.aperture.ratio;
  char name[32];
  std::snprintf(name, sizeof name, "%016llx.exr",
                static_cast<unsigned long long>(fnv1a(key.str(), r.scene_hash)));
  return dir / name;
}

// FNV-1a over the frame's colour and depth as stored (float EXR keeps every bit), written
// into the entry and checked on reading: a truncated or corrupted entry is re-rendered.
std::string frame_checksum(const engine::Frame& frame) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (int y = 0; y < frame.height(); ++y)
    for (int x = 0; x < frame.width(); ++x) {
      const std::ptrdiff_t i = y * frame.stride() + x;
      for (int c = 0; c < 4; ++c) {
        const float v = c < 3 ? frame.plane(c)[i] : frame.depth()[i];
        unsigned char b[4];
        std::memcpy(b, &v, 4);
        for (unsigned char byte : b) h = (h ^ byte) * 0x100000001b3ull;
      }
    }
  char text[24];
  std::snprintf(text, sizeof text, "fnv1a:%016llx", static_cast<unsigned long long>(h));
  return text;
}

bool truth_cache_entry_intact(const fs::path& file, const TruthRequest& r) {
  std::error_code ec;
  if (!fs::exists(file, ec)) return false;
  try {
    const postfx::RgbImage rgb = read_color(file.string(), Encoding::Linear);
    const postfx::Plane depth = read_depth({file.string(), "Z"});
    if (rgb.width() != r.settings.width || rgb.height() != r.settings.height) return false;
    engine::Frame frame(rgb.width(), rgb.height());
    for (int y = 0; y < rgb.height(); ++y)
      for (int x = 0; x < rgb.width(); ++x) {
        const std::ptrdiff_t i = y * frame.stride() + x;
        for (int c = 0; c < 3; ++c) frame.plane(c)[i] = rgb.c[c].at(x, y);
        frame.depth()[i] = depth.at(x, y);
      }
    return read_string_attribute(file.string(), "bokeh:checksum") == frame_checksum(frame);
  } catch (const RuntimeError&) {
    return false;
  }
}

engine::Frame cached_truth(engine::Renderer& renderer, const TruthRequest& request,
                           const fs::path& cache_dir, bool use_cache, const std::string& label,
                           bool* from_cache) {
  const fs::path cached = truth_cache_file(cache_dir, request);
  std::error_code ec;
  engine::Frame frame;
  if (use_cache && fs::exists(cached, ec)) {
    std::string why;
    try {
      const postfx::RgbImage rgb = read_color(cached.string(), Encoding::Linear);
      const postfx::Plane depth = read_depth({cached.string(), "Z"});
      if (rgb.width() == request.settings.width && rgb.height() == request.settings.height) {
        frame = engine::Frame(rgb.width(), rgb.height());
        for (int y = 0; y < rgb.height(); ++y)
          for (int x = 0; x < rgb.width(); ++x) {
            const std::ptrdiff_t i = y * frame.stride() + x;
            for (int c = 0; c < 3; ++c) frame.plane(c)[i] = rgb.c[c].at(x, y);
            frame.depth()[i] = depth.at(x, y);
          }
        if (read_string_attribute(cached.string(), "bokeh:checksum") == frame_checksum(frame)) {
          if (from_cache) *from_cache = true;
          return frame;
        }
        why = "checksum mismatch";
      } else {
        why = "wrong size";
      }
    } catch (const RuntimeError& e) {
      why = e.what();
    }
    std::fprintf(stderr, "%s: warning: cache entry %s is damaged (%s); rendering it again\n",
                 label.c_str(), cached.string().c_str(), why.c_str());
    frame = engine::Frame();
  }
  const bool tty = ::isatty(2) != 0;
  int last_decile = -1;
  engine::render_thin_lens(
      renderer, request.camera, request.settings, request.lens, frame, [&](int done, int total) {
        const int decile = done * 10 / total;
        if (tty) {
          std::fprintf(stderr, "\r%s: sample %d/%d", label.c_str(), done, total);
          if (done == total) std::fprintf(stderr, "\n");
        } else if (decile != last_decile) {
          std::fprintf(stderr, "%s: %d%% (%d/%d samples)\n", label.c_str(), decile * 10, done,
                       total);
        }
        last_decile = decile;
      });
  if (use_cache) {
    try {
      fs::create_directories(cache_dir);
      write_rgbz_exr(cached.string(), frame.color(), frame.depth_view(), false,
                     frame_checksum(frame));
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s: warning: not cached: %s\n", label.c_str(), e.what());
    }
  }
  if (from_cache) *from_cache = false;
  return frame;
}

}  // namespace dofcli
