// Planar float32 images: what the renderer writes and every post-FX pass reads and writes,
// so a frame reaches postfx as views without a copy.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>

#include "base/export.h"

namespace base {

// Rows are padded to a multiple of this many floats (64 bytes) so every row starts aligned.
inline constexpr int kRowAlignFloats = 16;

// A non-owning view of one float plane.
struct ImageView {
  float* data = nullptr;
  int width = 0;
  int height = 0;
  std::ptrdiff_t stride = 0;  // in floats

  float* row(int y) const { return data + static_cast<std::ptrdiff_t>(y) * stride; }
  float& at(int x, int y) const { return row(y)[x]; }
};

struct ConstImageView {
  const float* data = nullptr;
  int width = 0;
  int height = 0;
  std::ptrdiff_t stride = 0;

  ConstImageView() = default;
  ConstImageView(const float* d, int w, int h, std::ptrdiff_t s)
      : data(d), width(w), height(h), stride(s) {}
  ConstImageView(const ImageView& v)  // NOLINT(google-explicit-constructor): views convert freely
      : data(v.data), width(v.width), height(v.height), stride(v.stride) {}
  const float* row(int y) const { return data + static_cast<std::ptrdiff_t>(y) * stride; }
  float at(int x, int y) const { return row(y)[x]; }
};

// An owning, 64-byte-aligned float plane.
class BOKEH_API Plane {
 public:
  Plane() = default;
  Plane(int width, int height);

  int width() const { return width_; }
  int height() const { return height_; }
  std::ptrdiff_t stride() const { return stride_; }
  std::size_t bytes() const { return static_cast<std::size_t>(stride_) * height_ * sizeof(float); }
  ImageView view() { return {data_.get(), width_, height_, stride_}; }
  ConstImageView view() const { return {data_.get(), width_, height_, stride_}; }
  float* row(int y) { return data_.get() + static_cast<std::ptrdiff_t>(y) * stride_; }
  const float* row(int y) const { return data_.get() + static_cast<std::ptrdiff_t>(y) * stride_; }
  float& at(int x, int y) { return row(y)[x]; }
  float at(int x, int y) const { return row(y)[x]; }
  void fill(float value);

 private:
  struct Free {
    void operator()(float* p) const;
  };
  std::unique_ptr<float, Free> data_;
  int width_ = 0;
  int height_ = 0;
  std::ptrdiff_t stride_ = 0;
};

// Linear RGB as three planes.
struct RgbView {
  std::array<ImageView, 3> c;
  int width() const { return c[0].width; }
  int height() const { return c[0].height; }
};
struct ConstRgbView {
  std::array<ConstImageView, 3> c;
  ConstRgbView() = default;
  ConstRgbView(const std::array<ConstImageView, 3>& planes) : c(planes) {}  // NOLINT
  ConstRgbView(const RgbView& v) : c{v.c[0], v.c[1], v.c[2]} {}             // NOLINT
  int width() const { return c[0].width; }
  int height() const { return c[0].height; }
};

class RgbImage {
 public:
  RgbImage() = default;
  RgbImage(int width, int height)
      : c{Plane(width, height), Plane(width, height), Plane(width, height)} {}
  int width() const { return c[0].width(); }
  int height() const { return c[0].height(); }
  RgbView view() { return {{c[0].view(), c[1].view(), c[2].view()}}; }
  ConstRgbView view() const { return ConstRgbView({c[0].view(), c[1].view(), c[2].view()}); }
  std::size_t bytes() const { return c[0].bytes() * 3; }

  std::array<Plane, 3> c;
};

}  // namespace base
