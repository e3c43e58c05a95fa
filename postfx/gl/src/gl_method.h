// What a method is to the GL chain: its compute programs, tables and textures, and its passes
// between the shared downsample and composite. Each method's file is methods/<name>/<name>_gl.cpp.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "glpath/gl.h"
#include "postfx/methods.h"

namespace postfx_gl {

inline constexpr int kGroup = 8;  // the shaders' local_size_x and local_size_y

// Runs a compute program over a width x height image, then makes its writes visible to the
// next pass, which reads them through samplers or images.
void dispatch(int width, int height);
void bind_output(GLuint texture, GLenum format, bool layered = false);

// The shared textures a method's passes read and write: quarter-res (width x height) and,
// for a method that downsamples or composites itself, full-res.
struct GlHalfRes {
  GLuint half = 0;     // colour (rgb) and CoC (a), from the downsample (or the method's)
  GLuint blurred = 0;  // where the method leaves its result
  int width = 0, height = 0;
  GLuint color = 0, coc = 0, out = 0;  // full-res: the frame, its CoC, the output
  int full_width = 0, full_height = 0;
  float max_coc_px = 0;   // the frame's CoC clamp
  GLuint coc_params = 0;  // the frame's lens: coc_params.glsl's std140 block (aperture included)
};

struct GlPass {
  std::string name;
  std::function<void(const GlHalfRes&)> run;
};

class GlMethodChain {
 public:
  virtual ~GlMethodChain() = default;
  // (Re)allocates the method's own textures for this quarter-res size.
  virtual void resize(int half_width, int half_height) = 0;
  virtual const std::vector<GlPass>& passes() const = 0;
};

struct GlMethodModule {
  std::string name;  // as in postfx::methods()
  std::unique_ptr<GlMethodChain> (*make)(const postfx::MethodParams& params);
  // As postfx's MethodModule says: the method's first pass downsamples, its last composites.
  bool downsamples = false, composites = false;
};

// The GL registry (gl_methods.cpp). Throws std::invalid_argument for a method without GL passes.
const GlMethodModule& gl_method_module(std::string_view name);

}  // namespace postfx_gl
