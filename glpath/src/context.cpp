#include "glpath/context.h"

#include <dlfcn.h>
#include <epoxy/egl.h>
#include <epoxy/gl.h>
#include <link.h>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <cstring>
#include <string>
#include <vector>

namespace glpath {
namespace {

// libepoxy loads libEGL on first use and aborts the process if it is missing; look first so
// that a machine without it gets a message instead.
bool egl_library_present() {
  void* lib = dlopen("libEGL.so.1", RTLD_LAZY | RTLD_LOCAL);
  if (!lib) return false;
  dlclose(lib);
  return true;
}

bool has_extension(const char* list, const char* name) {
  if (!list) return false;
  const std::size_t n = std::strlen(name);
  for (const char* p = list; (p = std::strstr(p, name)) != nullptr; p += n)
    if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
  return false;
}

std::string hex(EGLint v) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%04x", static_cast<unsigned>(v));
  return buf;
}

// Under AddressSanitizer, keeps every library loaded now (the GL driver and what it pulled in)
// mapped until exit. EGL unloads Mesa's driver when the display is terminated; its caches,
// still pointed to from the driver's own globals, then looked leaked to LeakSanitizer, with
// frames it could not name. Kept mapped, that memory is reachable, and what the driver really
// never frees is named, so scripts/lsan_mesa.supp can suppress it by library.
void keep_driver_mapped_for_leak_reports() {
#if defined(__SANITIZE_ADDRESS__)
  dl_iterate_phdr(
      [](dl_phdr_info* info, std::size_t, void*) {
        if (info->dlpi_name && info->dlpi_name[0] == '/')
          dlopen(info->dlpi_name, RTLD_LAZY | RTLD_NOLOAD | RTLD_NODELETE);
        return 0;
      },
      nullptr);
#endif
}

// eglTerminate for a display that gave no usable context: the libraries it loaded are kept
// mapped first, as for a context made, or the driver's unfreed memory would be reported with
// frames LeakSanitizer cannot name (the too-old-GL test's path).
void terminate_unused(EGLDisplay display) {
  keep_driver_mapped_for_leak_reports();
  eglTerminate(display);
}

struct Candidate {
  EGLDisplay display;
  const char* name;
};

std::vector<Candidate> egl_displays() {
  std::vector<Candidate> out;
  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (has_extension(client, "EGL_MESA_platform_surfaceless")) {
    EGLDisplay d =
        eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (d != EGL_NO_DISPLAY) out.push_back({d, "EGL surfaceless"});
  }
  if (has_extension(client, "EGL_EXT_platform_device") &&
      has_extension(client, "EGL_EXT_device_enumeration")) {
    EGLDeviceEXT device;
    EGLint count = 0;
    if (eglQueryDevicesEXT(1, &device, &count) && count > 0) {
      EGLDisplay d = eglGetPlatformDisplayEXT(EGL_PLATFORM_DEVICE_EXT, device, nullptr);
      if (d != EGL_NO_DISPLAY) out.push_back({d, "EGL device"});
    }
  }
  EGLDisplay d = eglGetDisplay(EGL_DEFAULT_DISPLAY);
  if (d != EGL_NO_DISPLAY) out.push_back({d, "EGL default display"});
  return out;
}

// The version a plain context offers, for the message when 4.5 core is refused.
std::string offered_version(EGLDisplay display, EGLConfig config) {
  EGLContext ctx = eglCreateContext(display, config, EGL_NO_CONTEXT, nullptr);
  if (ctx == EGL_NO_CONTEXT) return "no GL context at all";
  std::string v = "no version";
  if (eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, ctx)) {
    v = gl_version() + " (" + gl_renderer() + ")";
    eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  }
  eglDestroyContext(display, ctx);
  return v;
}

}  // namespace

std::unique_ptr<Context> Context::headless() {
  if (!egl_library_present())
    throw GlUnavailable("no GL: libEGL.so.1 is not installed (Debian: libegl1, libegl-mesa0)");
  std::string reasons;
  for (const Candidate& c : egl_displays()) {
    auto note = [&](const std::string& why) {
      reasons += (reasons.empty() ? "" : "; ") + std::string(c.name) + ": " + why;
    };
    EGLint major = 0, minor = 0;
    if (!eglInitialize(c.display, &major, &minor)) {
      note("eglInitialize failed (" + hex(eglGetError()) + ")");
      continue;
    }
    const char* ext = eglQueryString(c.display, EGL_EXTENSIONS);
    if (!eglBindAPI(EGL_OPENGL_API)) {
      note("no desktop OpenGL API");
      terminate_unused(c.display);
      continue;
    }
    // Without a surface the context needs no config where the driver allows it.
    EGLConfig config = EGL_NO_CONFIG_KHR;
    if (!has_extension(ext, "EGL_KHR_no_config_context")) {
      const EGLint want[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_SURFACE_TYPE, EGL_PBUFFER_BIT,
                             EGL_NONE};
      EGLint n = 0;
      if (!eglChooseConfig(c.display, want, &config, 1, &n) || n < 1) {
        note("no OpenGL config");
        terminate_unused(c.display);
        continue;
      }
    }
    const EGLint attribs[] = {EGL_CONTEXT_MAJOR_VERSION,
                              4,
                              EGL_CONTEXT_MINOR_VERSION,
                              5,
                              EGL_CONTEXT_OPENGL_PROFILE_MASK,
                              EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                              EGL_NONE};
    EGLContext ctx = eglCreateContext(c.display, config, EGL_NO_CONTEXT, attribs);
    if (ctx == EGL_NO_CONTEXT) {
      note("GL 4.5 core refused; the driver offers " + offered_version(c.display, config));
      terminate_unused(c.display);
      continue;
    }
    if (!eglMakeCurrent(c.display, EGL_NO_SURFACE, EGL_NO_SURFACE, ctx)) {
      note("cannot make a context current without a surface (" + hex(eglGetError()) + ")");
      eglDestroyContext(c.display, ctx);
      terminate_unused(c.display);
      continue;
    }
    std::unique_ptr<Context> out(new Context);
    out->egl_display_ = c.display;
    out->egl_context_ = ctx;
    out->platform_ = c.name;
    try {
      require_gl45();
    } catch (const GlUnavailable& e) {
      note(e.what());
      keep_driver_mapped_for_leak_reports();
      continue;  // out's destructor releases the context
    }
    keep_driver_mapped_for_leak_reports();
    return out;
  }
  throw GlUnavailable("no GL 4.5 core context through EGL" +
                      (reasons.empty() ? std::string(": no EGL display") : ": " + reasons));
}

std::unique_ptr<Context> Context::window(int width, int height, const char* title, bool visible) {
  if (!glfwInit()) {
    const char* why = nullptr;
    glfwGetError(&why);
    throw GlUnavailable(std::string("no window system for GLFW: ") + (why ? why : "unknown"));
  }
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 4);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 5);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_VISIBLE, visible ? GLFW_TRUE : GLFW_FALSE);
  GLFWwindow* w = glfwCreateWindow(width, height, title, nullptr, nullptr);
  if (!w) {
    const char* why = nullptr;
    glfwGetError(&why);
    std::string msg =
        std::string("no GL 4.5 core context in a GLFW window: ") + (why ? why : "unknown");
    glfwTerminate();
    throw GlUnavailable(msg);
  }
  std::unique_ptr<Context> out(new Context);
  out->window_ = w;
  out->platform_ = "GLFW";
  glfwMakeContextCurrent(w);
  require_gl45();
  keep_driver_mapped_for_leak_reports();
  return out;
}

Context::~Context() {
  if (window_) {
    glfwDestroyWindow(window_);
    glfwTerminate();
  }
  if (egl_display_) {
    EGLDisplay d = static_cast<EGLDisplay>(egl_display_);
    eglMakeCurrent(d, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(d, static_cast<EGLContext>(egl_context_));
    eglTerminate(d);
  }
}

void Context::make_current() {
  if (window_) {
    glfwMakeContextCurrent(window_);
  } else {
    EGLDisplay d = static_cast<EGLDisplay>(egl_display_);
    if (!eglMakeCurrent(d, EGL_NO_SURFACE, EGL_NO_SURFACE, static_cast<EGLContext>(egl_context_)))
      throw GlError("eglMakeCurrent failed (" + hex(eglGetError()) + ")");
  }
}

void require_gl45() {
  const int version = epoxy_gl_version();
  GLint profile = 0;
  if (version >= 32) glGetIntegerv(GL_CONTEXT_PROFILE_MASK, &profile);
  if (version < 45 || epoxy_is_desktop_gl() == 0 || !(profile & GL_CONTEXT_CORE_PROFILE_BIT))
    throw GlUnavailable("GL 4.5 core needed; the context is " + gl_version() + " (" +
                        gl_renderer() + ")");
}

std::string gl_renderer() {
  const auto* s = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  return s ? s : "unknown renderer";
}

std::string gl_version() {
  const auto* s = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  return s ? s : "unknown version";
}

}  // namespace glpath
