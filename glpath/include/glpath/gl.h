// Shader programs, owned GL objects and per-pass GPU timers on the current GL 4.5 context.
#pragma once

#include <epoxy/gl.h>

#include <string>
#include <utility>
#include <vector>

namespace glpath {

// Owns one GL name; Delete is the matching glDelete* call.
template <void (*Delete)(GLuint)>
class Handle {
 public:
  Handle() = default;
  explicit Handle(GLuint id) : id_(id) {}
  ~Handle() { reset(); }
  Handle(Handle&& o) noexcept : id_(std::exchange(o.id_, 0)) {}
  Handle& operator=(Handle&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = std::exchange(o.id_, 0);
    }
    return *this;
  }
  GLuint get() const { return id_; }
  void reset() {
    if (id_) Delete(id_);
    id_ = 0;
  }

 private:
  GLuint id_ = 0;
};

void delete_program(GLuint id);
void delete_texture(GLuint id);
void delete_buffer(GLuint id);
void delete_framebuffer(GLuint id);
void delete_vertex_array(GLuint id);
void delete_query(GLuint id);
using Program = Handle<delete_program>;
using Texture = Handle<delete_texture>;
using Buffer = Handle<delete_buffer>;
using Framebuffer = Handle<delete_framebuffer>;
using VertexArray = Handle<delete_vertex_array>;
using Query = Handle<delete_query>;

// Compiles and links; throws GlError naming the shader and quoting the driver's log.
Program compute_program(const char* name, const char* source);
Program graphics_program(const char* name, const char* vertex_source, const char* fragment_source);

Texture texture_2d(GLenum internal_format, int width, int height);
Texture texture_2d_array(GLenum internal_format, int width, int height, int layers);
// An immutable buffer holding these bytes (SSBO, vertex or index data).
Buffer buffer(const void* data, std::size_t bytes);
// A buffer of this size whose bytes glNamedBufferSubData may rewrite (a uniform block).
Buffer dynamic_buffer(std::size_t bytes);
template <class T>
Buffer buffer(const std::vector<T>& v) {
  return buffer(v.data(), v.size() * sizeof(T));
}

// Uniform setters by name; a name the linker dropped is ignored, as GL does.
void set_uniform(GLuint program, const char* name, int v);
void set_uniform(GLuint program, const char* name, float v);

// GPU time of each of n passes, from a GL_TIMESTAMP query before and after it (ARB_timer_query).
// Not GL_TIME_ELAPSED: Mesa's llvmpipe reports 0 for that around compute dispatches, while
// its timestamps, like a GPU's, are taken when the work before them has run.
// results_ms() waits for the GPU.
class PassTimers {
 public:
  explicit PassTimers(int passes);
  void begin(int pass);
  void end();
  std::vector<double> results_ms();  // 0 for a pass not timed this frame

 private:
  std::vector<Query> start_, end_;
  std::vector<bool> used_;
  int open_ = -1;
};

// Throws GlError with the first glGetError code and where it was seen.
void check_errors(const char* where);

}  // namespace glpath
