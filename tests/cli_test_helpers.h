// Helpers for the dof command-line tests: run the built binary, make small images, read
// results back.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace clitest {

struct RunResult {
  int status = -1;  // exit status; 128 + signal number if it died of a signal
  std::string out, err;
};

// Runs the dof binary (DOF_EXE) with these arguments, no shell involved.
RunResult run_dof(const std::vector<std::string>& args);

// A fresh folder under the system temp folder, removed with everything in it.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::string operator/(const std::string& name) const { return (path_ / name).string(); }
  std::vector<std::string> list() const;  // file names, sorted

 private:
  std::filesystem::path path_;
};

struct Image {
  int width = 0, height = 0, channels = 0;
  std::string format;              // "float", "half", "uint8", ...
  std::vector<std::string> names;  // channel names
  std::vector<float> pixels;       // interleaved, as float (8-bit as 0..1)
  float at(int x, int y, int c) const {
    return pixels[(static_cast<std::size_t>(y) * width + x) * channels + c];
  }
};

// Float EXR with these channel names; pixels interleaved, width * height * names.size().
void write_exr(const std::string& path, int width, int height,
               const std::vector<std::string>& names, const std::vector<float>& pixels);
// 8-bit image (PNG by extension); pixels interleaved 0..255.
void write_8bit(const std::string& path, int width, int height, int channels,
                const std::vector<unsigned char>& pixels);
Image read_image(const std::string& path);
void write_text(const std::string& path, const std::string& text);
std::string read_text(const std::string& path);

}  // namespace clitest
