// What the window does with the pointer, focus and its size, apart from GLFW, so it can be
// tested without a window: mouse look from cursor positions (captured or free), what losing
// focus releases, and the size the frame is rendered at for a framebuffer of any size
// (a minimised window's is 0x0 on some platforms).
#pragma once

#include "game/input.h"

namespace game {

class MouseLook {
 public:
  bool captured() const { return captured_; }
  // Capturing (or freeing) forgets the last position: the first one after is a reference,
  // not a move, so the pointer's travel while free never becomes a look.
  void capture(bool on) {
    captured_ = on;
    have_last_ = false;
  }
  // The pointer at (x, y), window pixels: the motion since the last position goes to input
  // while captured (and focused).
  void cursor(double x, double y, InputState& input);
  // Focus lost: the pointer is freed (another window has it) and every held key and button is
  // released, as their release events go to the other window. Regained: nothing is captured
  // until the player clicks the scene (a click that only raises the window may land anywhere).
  void focus(bool focused, InputState& input);
  bool focused() const { return focused_; }

 private:
  bool captured_ = false, focused_ = true, have_last_ = false;
  double last_x_ = 0, last_y_ = 0;
};

// The size to render at for a framebuffer of fb_w x fb_h pixels: the framebuffer's own, or
// none (render = false) when it has no pixels (minimised) or a negative size.
struct RenderSize {
  bool render = false;
  int width = 0, height = 0;
};
RenderSize render_size_for(int fb_w, int fb_h);

}  // namespace game
