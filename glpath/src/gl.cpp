#include "glpath/gl.h"

#include <string>

#include "glpath/context.h"

namespace glpath {

void delete_program(GLuint id) {
  glDeleteProgram(id);
}
void delete_texture(GLuint id) {
  glDeleteTextures(1, &id);
}
void delete_buffer(GLuint id) {
  glDeleteBuffers(1, &id);
}
void delete_framebuffer(GLuint id) {
  glDeleteFramebuffers(1, &id);
}
void delete_vertex_array(GLuint id) {
  glDeleteVertexArrays(1, &id);
}
void delete_query(GLuint id) {
  glDeleteQueries(1, &id);
}

namespace {

GLuint compile(const char* name, GLenum stage, const char* source) {
  GLuint s = glCreateShader(stage);
  glShaderSource(s, 1, &source, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    GLint len = 0;
    glGetShaderiv(s, GL_INFO_LOG_LENGTH, &len);
    std::string log(static_cast<std::size_t>(len > 0 ? len : 1), '\0');
    glGetShaderInfoLog(s, len, nullptr, log.data());
    glDeleteShader(s);
    throw GlError(std::string("shader ") + name + " does not compile: " + log.c_str());
  }
  return s;
}

Program link(const char* name, std::initializer_list<GLuint> shaders) {
  Program p(glCreateProgram());
  for (GLuint s : shaders) glAttachShader(p.get(), s);
  glLinkProgram(p.get());
  for (GLuint s : shaders) glDeleteShader(s);
  GLint ok = 0;
  glGetProgramiv(p.get(), GL_LINK_STATUS, &ok);
  if (!ok) {
    GLint len = 0;
    glGetProgramiv(p.get(), GL_INFO_LOG_LENGTH, &len);
    std::string log(static_cast<std::size_t>(len > 0 ? len : 1), '\0');
    glGetProgramInfoLog(p.get(), len, nullptr, log.data());
    throw GlError(std::string("program ") + name + " does not link: " + log.c_str());
  }
  return p;
}

}  // namespace

Program compute_program(const char* name, const char* source) {
  return link(name, {compile(name, GL_COMPUTE_SHADER, source)});
}

Program graphics_program(const char* name, const char* vertex_source, const char* fragment_source) {
  GLuint vs = compile(name, GL_VERTEX_SHADER, vertex_source);
  GLuint fs = 0;
  try {
    fs = compile(name, GL_FRAGMENT_SHADER, fragment_source);
  } catch (...) {
    glDeleteShader(vs);
    throw;
  }
  return link(name, {vs, fs});
}

Texture texture_2d(GLenum internal_format, int width, int height) {
  GLuint id = 0;
  glCreateTextures(GL_TEXTURE_2D, 1, &id);
  Texture t(id);
  glTextureStorage2D(id, 1, internal_format, width, height);
  // Passes read with texelFetch; nearest filtering keeps the one level complete anyway.
  glTextureParameteri(id, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTextureParameteri(id, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  return t;
}

Texture texture_2d_array(GLenum internal_format, int width, int height, int layers) {
  GLuint id = 0;
  glCreateTextures(GL_TEXTURE_2D_ARRAY, 1, &id);
  Texture t(id);
  glTextureStorage3D(id, 1, internal_format, width, height, layers);
  glTextureParameteri(id, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTextureParameteri(id, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  return t;
}

Buffer buffer(const void* data, std::size_t bytes) {
  GLuint id = 0;
  glCreateBuffers(1, &id);
  Buffer b(id);
  // GL refuses empty storage; a one-byte buffer stands for an empty table.
  static const char zero = 0;
  glNamedBufferStorage(id, static_cast<GLsizeiptr>(bytes ? bytes : 1), bytes ? data : &zero, 0);
  return b;
}

Buffer dynamic_buffer(std::size_t bytes) {
  GLuint id = 0;
  glCreateBuffers(1, &id);
  Buffer b(id);
  glNamedBufferStorage(id, static_cast<GLsizeiptr>(bytes), nullptr, GL_DYNAMIC_STORAGE_BIT);
  return b;
}

void set_uniform(GLuint program, const char* name, int v) {
  glProgramUniform1i(program, glGetUniformLocation(program, name), v);
}
void set_uniform(GLuint program, const char* name, float v) {
  glProgramUniform1f(program, glGetUniformLocation(program, name), v);
}

PassTimers::PassTimers(int passes) : used_(static_cast<std::size_t>(passes), false) {
  for (int i = 0; i < passes; ++i) {
    GLuint ids[2] = {0, 0};
    glCreateQueries(GL_TIMESTAMP, 2, ids);
    start_.emplace_back(ids[0]);
    end_.emplace_back(ids[1]);
  }
}

void PassTimers::begin(int pass) {
  open_ = pass;
  glQueryCounter(start_.at(static_cast<std::size_t>(pass)).get(), GL_TIMESTAMP);
}

void PassTimers::end() {
  if (open_ < 0) throw GlError("PassTimers::end without begin");
  const auto i = static_cast<std::size_t>(open_);
  glQueryCounter(end_[i].get(), GL_TIMESTAMP);
  used_[i] = true;
  open_ = -1;
}

std::vector<double> PassTimers::results_ms() {
  std::vector<double> out(start_.size(), 0.0);
  for (std::size_t i = 0; i < start_.size(); ++i) {
    if (!used_[i]) continue;
    GLuint64 t0 = 0, t1 = 0;
    glGetQueryObjectui64v(start_[i].get(), GL_QUERY_RESULT, &t0);
    glGetQueryObjectui64v(end_[i].get(), GL_QUERY_RESULT, &t1);
    out[i] = t1 > t0 ? static_cast<double>(t1 - t0) * 1e-6 : 0.0;
    used_[i] = false;
  }
  return out;
}

void check_errors(const char* where) {
  const GLenum e = glGetError();
  if (e == GL_NO_ERROR) return;
  char code[16];
  std::snprintf(code, sizeof code, "0x%04x", e);
  while (glGetError() != GL_NO_ERROR) {
  }
  throw GlError(std::string("GL error ") + code + " in " + where);
}

}  // namespace glpath
