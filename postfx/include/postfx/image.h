// Planar float32 images: the types live in base/ (shared with engine/); postfx names them as
// its own so its API and callers read postfx::ImageView and so on.
#pragma once

#include "base/image.h"

namespace postfx {

using base::ConstImageView;
using base::ConstRgbView;
using base::ImageView;
using base::kRowAlignFloats;
using base::Plane;
using base::RgbImage;
using base::RgbView;

}  // namespace postfx
