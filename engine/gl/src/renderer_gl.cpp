#include "engine_gl/renderer_gl.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include <glm/glm.hpp>

#include "gbuffer.frag.h"
#include "gbuffer.vert.h"
#include "glpath/context.h"
#include "glpath/gl.h"
#include "light.comp.h"
#include "light_reference.h"

namespace engine_gl {

using glpath::set_uniform;

namespace {

constexpr int kGroup = 8;  // light.comp's local size

GLint wrap_mode(engine::Wrap w) {
  switch (w) {
    case engine::Wrap::ClampToEdge: return GL_CLAMP_TO_EDGE;
    case engine::Wrap::MirroredRepeat: return GL_MIRRORED_REPEAT;
    case engine::Wrap::Repeat: break;
  }
  return GL_REPEAT;
}

GLint min_filter(const engine::Sampler& s) {
  if (!s.mipmaps) return s.min_linear ? GL_LINEAR : GL_NEAREST;
  return s.min_linear ? GL_LINEAR_MIPMAP_LINEAR : GL_NEAREST_MIPMAP_NEAREST;
}

struct GpuMesh {
  glpath::VertexArray vao;
  glpath::Buffer positions, normals, uvs, indices;
  GLsizei index_count = 0;
  int material = -1;
};

void set_vec3(GLuint program, const char* name, const glm::vec3& v) {
  glProgramUniform3f(program, glGetUniformLocation(program, name), v.x, v.y, v.z);
}

}  // namespace

struct GlRenderer::Impl {
  const engine::Scene& scene;
  glpath::Program gbuffer, light;
  std::vector<glpath::Texture> textures;  // per scene texture; 0 where its image is bad
  std::vector<GpuMesh> meshes;
  glpath::PassTimers timers{2};
  int width = 0, height = 0;
  glpath::Framebuffer fbo;
  glpath::Texture albedo, normal, emissive, linear_depth, depth_buffer, out;
  std::vector<float> staging;

  explicit Impl(const engine::Scene& s) : scene(s) {}

  void resize(int w, int h) {
    width = w;
    height = h;
    albedo = glpath::texture_2d(GL_RGBA32F, w, h);
    normal = glpath::texture_2d(GL_RGBA32F, w, h);
    emissive = glpath::texture_2d(GL_RGBA32F, w, h);
    linear_depth = glpath::texture_2d(GL_R32F, w, h);
    depth_buffer = glpath::texture_2d(GL_DEPTH_COMPONENT32F, w, h);
    out = glpath::texture_2d(GL_RGBA32F, w, h);
    GLuint id = 0;
    glCreateFramebuffers(1, &id);
    fbo = glpath::Framebuffer(id);
    glNamedFramebufferTexture(id, GL_COLOR_ATTACHMENT0, albedo.get(), 0);
    glNamedFramebufferTexture(id, GL_COLOR_ATTACHMENT1, normal.get(), 0);
    glNamedFramebufferTexture(id, GL_COLOR_ATTACHMENT2, emissive.get(), 0);
    glNamedFramebufferTexture(id, GL_COLOR_ATTACHMENT3, linear_depth.get(), 0);
    glNamedFramebufferTexture(id, GL_DEPTH_ATTACHMENT, depth_buffer.get(), 0);
    const GLenum draw[] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1, GL_COLOR_ATTACHMENT2,
                           GL_COLOR_ATTACHMENT3};
    glNamedFramebufferDrawBuffers(id, 4, draw);
    if (glCheckNamedFramebufferStatus(id, GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw glpath::GlError("the G-buffer framebuffer is incomplete");
  }
};

GlRenderer::GlRenderer(const engine::Scene& scene) : impl_(std::make_unique<Impl>(scene)) {
  Impl& m = *impl_;
  m.gbuffer =
      glpath::graphics_program("gbuffer", kEngineGlsl_gbuffer_vert, kEngineGlsl_gbuffer_frag);
  m.light = glpath::compute_program("light.comp", kEngineGlsl_light_comp);
  for (const engine::Texture& t : scene.textures) {
    if (t.image < 0 || static_cast<std::size_t>(t.image) >= scene.images.size()) {
      m.textures.emplace_back();
      continue;
    }
    const engine::Image& img = scene.images[static_cast<std::size_t>(t.image)];
    if (img.width <= 0 || img.height <= 0) {
      m.textures.emplace_back();
      continue;
    }
    const int levels =
        t.sampler.mipmaps
            ? 1 + static_cast<int>(std::floor(std::log2(std::max(img.width, img.height))))
            : 1;
    GLuint id = 0;
    glCreateTextures(GL_TEXTURE_2D, 1, &id);
    glpath::Texture tex(id);
    glTextureStorage2D(id, levels, GL_SRGB8_ALPHA8, img.width, img.height);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
    // Row 0 of the image is v = 0, which is where GL's t = 0 reads too.
    glTextureSubImage2D(id, 0, 0, 0, img.width, img.height, GL_RGBA, GL_UNSIGNED_BYTE,
                        img.rgba.data());
    if (levels > 1) glGenerateTextureMipmap(id);
    glTextureParameteri(id, GL_TEXTURE_WRAP_S, wrap_mode(t.sampler.wrap_s));
    glTextureParameteri(id, GL_TEXTURE_WRAP_T, wrap_mode(t.sampler.wrap_t));
    glTextureParameteri(id, GL_TEXTURE_MIN_FILTER, min_filter(t.sampler));
    glTextureParameteri(id, GL_TEXTURE_MAG_FILTER, t.sampler.mag_linear ? GL_LINEAR : GL_NEAREST);
    m.textures.push_back(std::move(tex));
  }
  for (const engine::Mesh& mesh : scene.meshes) {
    if (mesh.indices.empty()) continue;
    GpuMesh g;
    GLuint id = 0;
    glCreateVertexArrays(1, &id);
    g.vao = glpath::VertexArray(id);
    g.positions = glpath::buffer(mesh.positions);
    g.normals = glpath::buffer(mesh.normals);
    // A mesh without TEXCOORD_0 reads (0, 0), as the software renderer's zero planes do.
    g.uvs = mesh.uvs.empty() ? glpath::buffer(std::vector<glm::vec2>(mesh.positions.size()))
                             : glpath::buffer(mesh.uvs);
    g.indices = glpath::buffer(mesh.indices);
    g.index_count = static_cast<GLsizei>(mesh.indices.size());
    g.material = mesh.material;
    const GLuint buffers[] = {g.positions.get(), g.normals.get(), g.uvs.get()};
    const int sizes[] = {3, 3, 2};
    for (GLuint a = 0; a < 3; ++a) {
      glVertexArrayVertexBuffer(id, a, buffers[a], 0,
                                static_cast<GLsizei>(sizes[a] * sizeof(float)));
      glVertexArrayAttribFormat(id, a, sizes[a], GL_FLOAT, GL_FALSE, 0);
      glVertexArrayAttribBinding(id, a, a);
      glEnableVertexArrayAttrib(id, a);
    }
    glVertexArrayElementBuffer(id, g.indices.get());
    m.meshes.push_back(std::move(g));
  }
  glpath::check_errors("uploading the scene");
}

GlRenderer::~GlRenderer() = default;

void GlRenderer::render(const engine::Camera& camera, const engine::RenderSettings& settings,
                        engine::Frame& frame, GlRenderTimes* times) {
  render_to_textures(camera, settings, times);
  read_frame(frame);
}

unsigned GlRenderer::color_texture() const {
  return impl_->out.get();
}

unsigned GlRenderer::depth_texture() const {
  return impl_->linear_depth.get();
}

void GlRenderer::read_frame(engine::Frame& frame) {
  Impl& m = *impl_;
  const int w = m.width, h = m.height;
  if (w == 0) throw std::logic_error("GlRenderer::read_frame before a render");
  // Colour in rgb and the linear depth in a, in the Frame's planes.
  m.staging.resize(static_cast<std::size_t>(w) * h * 4);
  glGetTextureImage(m.out.get(), 0, GL_RGBA, GL_FLOAT,
                    static_cast<GLsizei>(m.staging.size() * sizeof(float)), m.staging.data());
  glpath::check_errors("reading the frame back");
  if (frame.width() != w || frame.height() != h) frame = engine::Frame(w, h);
  for (int y = 0; y < h; ++y) {
    const float* src = m.staging.data() + static_cast<std::size_t>(y) * w * 4;
    const std::ptrdiff_t o = y * frame.stride();
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 4; ++c) frame.plane(c)[o + x] = src[4 * x + c];
  }
}

void GlRenderer::read_depth(engine::Frame& frame) {
  Impl& m = *impl_;
  const int w = m.width, h = m.height;
  if (w == 0) throw std::logic_error("GlRenderer::read_depth before a render");
  if (frame.width() != w || frame.height() != h) frame = engine::Frame(w, h);
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  glPixelStorei(GL_PACK_ROW_LENGTH, static_cast<GLint>(frame.stride()));
  glGetTextureImage(m.linear_depth.get(), 0, GL_RED, GL_FLOAT,
                    static_cast<GLsizei>(frame.stride() * h * sizeof(float)), frame.plane(3));
  glPixelStorei(GL_PACK_ROW_LENGTH, 0);
  glpath::check_errors("reading the depth back");
}

void GlRenderer::render_to_textures(const engine::Camera& camera,
                                    const engine::RenderSettings& settings, GlRenderTimes* times) {
  if (settings.lens_offset != glm::vec2(0.0f) || settings.focus_distance != 0.0f ||
      settings.jitter != glm::vec2(0.0f))
    throw std::invalid_argument("the GL renderer draws pinhole cameras only");
  if (settings.width <= 0 || settings.height <= 0)
    throw std::invalid_argument("image size must be positive");
  Impl& m = *impl_;
  const int w = settings.width, h = settings.height;
  if (w != m.width || h != m.height) m.resize(w, h);

  // The software renderer's camera frame and projection; the aspect follows the image.
  const glm::vec3 forward = glm::normalize(camera.forward);
  const glm::vec3 right = glm::normalize(glm::cross(forward, camera.up));
  const glm::vec3 up = glm::cross(right, forward);
  const float tan_half = std::tan(0.5f * camera.yfov);
  const float aspect = static_cast<float>(w) / static_cast<float>(h);
  const float sx = 1.0f / (tan_half * aspect), sy = 1.0f / tan_half;
  const glm::vec3 eye = camera.position;
  // Rows: x = sx right, y = -sy up (image row 0 at the top of the framebuffer's first row),
  // z = znear (reversed depth, 1 at the near plane, 0 at infinity), w = forward.
  glm::mat4 vp(0.0f);
  const glm::vec4 rows[4] = {glm::vec4(sx * right, -sx * glm::dot(right, eye)),
                             glm::vec4(-sy * up, sy * glm::dot(up, eye)),
                             glm::vec4(0.0f, 0.0f, 0.0f, camera.znear),
                             glm::vec4(forward, -glm::dot(forward, eye))};
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) vp[c][r] = rows[r][c];

  const GLuint gp = m.gbuffer.get();
  glProgramUniformMatrix4fv(gp, glGetUniformLocation(gp, "u_viewProjection"), 1, GL_FALSE,
                            &vp[0][0]);
  set_vec3(gp, "u_eye", eye);
  set_vec3(gp, "u_forward", forward);

  m.timers.begin(0);
  glBindFramebuffer(GL_FRAMEBUFFER, m.fbo.get());
  glViewport(0, 0, w, h);
  glClipControl(GL_LOWER_LEFT, GL_ZERO_TO_ONE);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_GREATER);  // nearer wins; ties to the first drawn, as in the software renderer
  glDepthMask(GL_TRUE);
  // The y flip mirrors the winding: glTF's counter-clockwise front faces arrive clockwise.
  glFrontFace(GL_CW);
  glCullFace(GL_BACK);
  const float zero[4] = {0, 0, 0, 0}, inf = std::numeric_limits<float>::infinity();
  const float sky_depth[4] = {inf, 0, 0, 0};
  glClearNamedFramebufferfv(m.fbo.get(), GL_COLOR, 0, zero);
  glClearNamedFramebufferfv(m.fbo.get(), GL_COLOR, 1, zero);
  glClearNamedFramebufferfv(m.fbo.get(), GL_COLOR, 2, zero);
  glClearNamedFramebufferfv(m.fbo.get(), GL_COLOR, 3, sky_depth);
  glClearNamedFramebufferfi(m.fbo.get(), GL_DEPTH_STENCIL, 0, 0.0f, 0);
  glUseProgram(gp);
  const GLint loc_base = glGetUniformLocation(gp, "u_baseColor"),
              loc_emissive = glGetUniformLocation(gp, "u_emissive"),
              loc_has_base = glGetUniformLocation(gp, "u_hasBaseTexture"),
              loc_has_emissive = glGetUniformLocation(gp, "u_hasEmissiveTexture"),
              loc_mask = glGetUniformLocation(gp, "u_alphaMask"),
              loc_cutoff = glGetUniformLocation(gp, "u_alphaCutoff");
  const engine::Material default_material;
  const auto texture_of = [&](const engine::TextureRef& ref) -> GLuint {
    if (ref.texture < 0 || static_cast<std::size_t>(ref.texture) >= m.textures.size()) return 0;
    return m.textures[static_cast<std::size_t>(ref.texture)].get();
  };
  for (const GpuMesh& g : m.meshes) {
    const bool known =
        g.material >= 0 && static_cast<std::size_t>(g.material) < m.scene.materials.size();
    const engine::Material& mat =
        known ? m.scene.materials[static_cast<std::size_t>(g.material)] : default_material;
    const GLuint base = texture_of(mat.base_color_texture);
    const GLuint emissive = texture_of(mat.emissive_texture);
    glUniform4fv(loc_base, 1, &mat.base_color[0]);
    glUniform3fv(loc_emissive, 1, &mat.emissive[0]);
    glUniform1i(loc_has_base, base ? 1 : 0);
    glUniform1i(loc_has_emissive, emissive ? 1 : 0);
    glUniform1i(loc_mask, mat.alpha_mode == engine::AlphaMode::Mask ? 1 : 0);
    glUniform1f(loc_cutoff, mat.alpha_cutoff);
    glBindTextureUnit(0, base);
    glBindTextureUnit(1, emissive);
    if (mat.double_sided)
      glDisable(GL_CULL_FACE);
    else
      glEnable(GL_CULL_FACE);
    glBindVertexArray(g.vao.get());
    glDrawElements(GL_TRIANGLES, g.index_count, GL_UNSIGNED_INT, nullptr);
  }
  glBindVertexArray(0);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  m.timers.end();

  // The light pass: the lights' constants from the shared source, the frame's environment.
  const engine::Environment& env = settings.environment;
  const std::vector<float> table = engine::detail::punctual_light_table(
      settings.shading == engine::Shading::Lit ? m.scene.lights : std::vector<engine::Light>{},
      env.exposure);
  const glpath::Buffer lights = glpath::buffer(table);
  const GLuint lp = m.light.get();
  set_uniform(lp, "u_lightCount", static_cast<int>(table.size() / 16));
  set_uniform(lp, "u_shading", static_cast<int>(settings.shading));
  set_vec3(lp, "u_eye", eye);
  set_vec3(lp, "u_forward", forward);
  set_vec3(lp, "u_right", right * (tan_half * aspect));
  set_vec3(lp, "u_up", up * tan_half);
  set_vec3(lp, "u_skyZenith", env.sky_zenith);
  set_vec3(lp, "u_skyHorizon", env.sky_horizon);
  set_vec3(lp, "u_ground", env.ground);
  set_uniform(lp, "u_ambient", env.ambient);
  set_uniform(lp, "u_exposure", env.exposure);
  m.timers.begin(1);
  glUseProgram(lp);
  glBindTextureUnit(0, m.albedo.get());
  glBindTextureUnit(1, m.normal.get());
  glBindTextureUnit(2, m.emissive.get());
  glBindTextureUnit(3, m.linear_depth.get());
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, lights.get());
  glBindImageTexture(0, m.out.get(), 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_RGBA32F);
  glDispatchCompute(static_cast<GLuint>((w + kGroup - 1) / kGroup),
                    static_cast<GLuint>((h + kGroup - 1) / kGroup), 1);
  // Read back (texture update) or sampled by the next GL pass (texture fetch).
  glMemoryBarrier(GL_TEXTURE_UPDATE_BARRIER_BIT | GL_TEXTURE_FETCH_BARRIER_BIT);
  m.timers.end();
  glpath::check_errors("rendering the scene");

  const std::vector<double> ms = m.timers.results_ms();
  if (times) *times = {ms[0], ms[1]};
}

}  // namespace engine_gl
