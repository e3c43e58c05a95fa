// The GL registry: one line per method, beside its line in postfx/src/registry.cpp.
#include <stdexcept>

#include "gl_method.h"

namespace postfx_gl {

const GlMethodModule& poisson_gl_module();
const GlMethodModule& gaussian_gl_module();
const GlMethodModule& circular_gl_module();
const GlMethodModule& layered_gl_module();

const GlMethodModule& gl_method_module(std::string_view name) {
  static const GlMethodModule* const all[] = {
      &poisson_gl_module(),
      &gaussian_gl_module(),
      &circular_gl_module(),
      &layered_gl_module(),
  };
  for (const GlMethodModule* m : all)
    if (m->name == name) return *m;
  throw std::invalid_argument("method '" + std::string(name) + "' has no GL path");
}

void dispatch(int width, int height) {
  glDispatchCompute(static_cast<GLuint>((width + kGroup - 1) / kGroup),
                    static_cast<GLuint>((height + kGroup - 1) / kGroup), 1);
  glMemoryBarrier(GL_TEXTURE_FETCH_BARRIER_BIT | GL_SHADER_IMAGE_ACCESS_BARRIER_BIT);
}

void bind_output(GLuint texture, GLenum format, bool layered) {
  glBindImageTexture(0, texture, 0, layered ? GL_TRUE : GL_FALSE, 0, GL_WRITE_ONLY, format);
}

}  // namespace postfx_gl
