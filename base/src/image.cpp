#include "base/image.h"

#include <algorithm>
#include <cstdlib>
#include <new>
#include <stdexcept>

namespace base {

Plane::Plane(int width, int height) : width_(width), height_(height) {
  if (width < 0 || height < 0) throw std::invalid_argument("Plane: negative size");
  stride_ = (static_cast<std::ptrdiff_t>(width) + kRowAlignFloats - 1) / kRowAlignFloats *
            kRowAlignFloats;
  const std::size_t bytes =
      std::max<std::size_t>(64, static_cast<std::size_t>(stride_) * height * sizeof(float));
  void* p = std::aligned_alloc(64, (bytes + 63) / 64 * 64);
  if (!p) throw std::bad_alloc();
  data_.reset(static_cast<float*>(p));
  fill(0.0f);  // padding too, so SIMD reads past the width see defined values
}

void Plane::Free::operator()(float* p) const {
  std::free(p);
}

void Plane::fill(float value) {
  std::fill_n(data_.get(), static_cast<std::size_t>(stride_) * height_, value);
}

}  // namespace base
