#include "game/window_input.h"

#include <cmath>

namespace game {

void MouseLook::cursor(double x, double y, InputState& input) {
  // A position that is not a number (never from a real pointer) is not a reference either.
  if (!std::isfinite(x) || !std::isfinite(y)) {
    have_last_ = false;
    return;
  }
  if (captured_ && focused_ && have_last_)
    input.add_mouse({static_cast<float>(x - last_x_), static_cast<float>(y - last_y_)});
  last_x_ = x;
  last_y_ = y;
  have_last_ = true;
}

void MouseLook::focus(bool focused, InputState& input) {
  focused_ = focused;
  have_last_ = false;
  if (focused) return;
  captured_ = false;
  for (int k = 0; k < kKeyCount; ++k) input.release(static_cast<Key>(k));
}

RenderSize render_size_for(int fb_w, int fb_h) {
  if (fb_w <= 0 || fb_h <= 0) return {};
  return {true, fb_w, fb_h};
}

}  // namespace game
