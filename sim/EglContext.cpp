#include "sim/EglContext.h"

#include "sim/Error.h"

#define GL_GLEXT_PROTOTYPES 1
#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/glcorearb.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace navbench::sim {

// LP_NUM_THREADS, measured with `navbench bench sim` on nav_test.obj on the
// 2-core CPU machine (interleaved A/B runs; the machine was shared, so the
// figures are noisy): one thread, 128x128: 0 -> 1,213-1,279 steps/s, 2 ->
// 1,439-2,160; 640x480: 0 -> 89-91, 2 -> 351-367; two simulators on two
// threads were no worse with 2. One rasterizer thread per core wins or ties
// everywhere measured, so that is the default; set LP_NUM_THREADS to override
// (0 rasterizes on the calling thread, which may suit many simulators).
std::string defaultLpNumThreads() {
  const unsigned cores = std::thread::hardware_concurrency();
  return std::to_string(std::clamp(cores, 1u, 16u));
}

namespace {

const char* eglErrorName(EGLint e) {
  switch (e) {
    case EGL_SUCCESS: return "EGL_SUCCESS";
    case EGL_NOT_INITIALIZED: return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS: return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC: return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE: return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONTEXT: return "EGL_BAD_CONTEXT";
    case EGL_BAD_CONFIG: return "EGL_BAD_CONFIG";
    case EGL_BAD_CURRENT_SURFACE: return "EGL_BAD_CURRENT_SURFACE";
    case EGL_BAD_DISPLAY: return "EGL_BAD_DISPLAY";
    case EGL_BAD_SURFACE: return "EGL_BAD_SURFACE";
    case EGL_BAD_MATCH: return "EGL_BAD_MATCH";
    case EGL_BAD_PARAMETER: return "EGL_BAD_PARAMETER";
    case EGL_BAD_NATIVE_PIXMAP: return "EGL_BAD_NATIVE_PIXMAP";
    case EGL_BAD_NATIVE_WINDOW: return "EGL_BAD_NATIVE_WINDOW";
    case EGL_CONTEXT_LOST: return "EGL_CONTEXT_LOST";
    default: return "unknown EGL error";
  }
}

bool hasExtension(const char* list, const char* name) {
  if (list == nullptr) return false;
  const size_t n = std::strlen(name);
  for (const char* p = list; (p = std::strstr(p, name)) != nullptr; p += n) {
    const bool starts = p == list || p[-1] == ' ';
    const bool ends = p[n] == '\0' || p[n] == ' ';
    if (starts && ends) return true;
  }
  return false;
}

template <typename Fn>
Fn eglProc(const char* name) {
  return reinterpret_cast<Fn>(eglGetProcAddress(name));
}

/// The process-wide EGL display, opened by the first context and terminated
/// when the last one goes.
struct SharedDisplay {
  std::mutex mutex;
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLConfig config = nullptr;
  bool no_config = false;  // EGL_KHR_no_config_context and no matching config
  int refs = 0;
  std::string platform;

  static SharedDisplay& get() {
    static SharedDisplay d;
    return d;
  }

  // Tries to initialize `dpy`; on success keeps it.
  bool tryInit(EGLDisplay dpy, const std::string& name, std::string& log) {
    if (dpy == EGL_NO_DISPLAY) {
      log += fmt::format("; {}: no display ({})", name, eglErrorName(eglGetError()));
      return false;
    }
    EGLint major = 0, minor = 0;
    if (eglInitialize(dpy, &major, &minor) != EGL_TRUE) {
      log += fmt::format("; {}: eglInitialize failed ({})", name, eglErrorName(eglGetError()));
      return false;
    }
    display = dpy;
    platform = name;
    return true;
  }

  void open() {
    // Only when the user has not chosen: llvmpipe reads it at eglInitialize.
    setenv("LP_NUM_THREADS", defaultLpNumThreads().c_str(), 0);

    const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    auto getPlatformDisplay =
        eglProc<PFNEGLGETPLATFORMDISPLAYEXTPROC>("eglGetPlatformDisplayEXT");
    auto queryDevices = eglProc<PFNEGLQUERYDEVICESEXTPROC>("eglQueryDevicesEXT");
    auto queryDeviceString = eglProc<PFNEGLQUERYDEVICESTRINGEXTPROC>("eglQueryDeviceStringEXT");
    std::string log;

    std::vector<EGLDeviceEXT> devices;
    const bool device_platform = getPlatformDisplay && queryDevices &&
                                 hasExtension(client, "EGL_EXT_platform_device");
    if (device_platform) {
      EGLint n = 0;
      if (queryDevices(0, nullptr, &n) == EGL_TRUE && n > 0) {
        devices.resize(static_cast<size_t>(n));
        queryDevices(n, devices.data(), &n);
        devices.resize(static_cast<size_t>(n));
      }
    }

    if (const char* forced = std::getenv("NAVBENCH_EGL_DEVICE"); forced && *forced) {
      char* end = nullptr;
      const long index = std::strtol(forced, &end, 10);
      if (*end != '\0' || index < 0) {
        fail("NAVBENCH_EGL_DEVICE='{}' is not a device index (0, 1, ...)", forced);
      }
      if (!device_platform) fail("NAVBENCH_EGL_DEVICE is set but EGL has no device platform");
      if (index >= static_cast<long>(devices.size())) {
        fail("NAVBENCH_EGL_DEVICE={} but EGL lists {} device(s)", index, devices.size());
      }
      const std::string name = fmt::format("EGL device {}", index);
      EGLDisplay dpy = getPlatformDisplay(EGL_PLATFORM_DEVICE_EXT, devices[index], nullptr);
      if (!tryInit(dpy, name, log)) fail("cannot open {}{}", name, log);
      return;
    }

    // A hardware device first (NVIDIA's EGL device platform needs no X).
    for (size_t i = 0; i < devices.size(); ++i) {
      const char* ext = queryDeviceString ? queryDeviceString(devices[i], EGL_EXTENSIONS) : nullptr;
      if (hasExtension(ext, "EGL_MESA_device_software")) continue;
      EGLDisplay dpy = getPlatformDisplay(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr);
      if (tryInit(dpy, fmt::format("EGL device {}", i), log)) return;
    }
    if (getPlatformDisplay && hasExtension(client, "EGL_MESA_platform_surfaceless")) {
      EGLDisplay dpy = getPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
      if (tryInit(dpy, "EGL surfaceless", log)) return;
    } else {
      log += "; no EGL_MESA_platform_surfaceless";
    }
    if (tryInit(eglGetDisplay(EGL_DEFAULT_DISPLAY), "EGL default display", log)) return;
    fail("no usable EGL display (is Mesa's libegl-mesa0 or an NVIDIA driver installed?){}", log);
  }

  void chooseConfig() {
    const char* ext = eglQueryString(display, EGL_EXTENSIONS);
    if (!hasExtension(ext, "EGL_KHR_surfaceless_context")) {
      fail("{} lacks EGL_KHR_surfaceless_context (needed to render without a surface)", platform);
    }
    const EGLint with_pbuffer[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE,
                                   EGL_OPENGL_BIT, EGL_NONE};
    const EGLint any_surface[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
    for (const EGLint* attribs : {with_pbuffer, any_surface}) {
      EGLint count = 0;
      if (eglChooseConfig(display, attribs, &config, 1, &count) == EGL_TRUE && count > 0) return;
    }
    if (hasExtension(ext, "EGL_KHR_no_config_context")) {
      no_config = true;
      config = nullptr;
      return;
    }
    fail("{}: no EGL config supports desktop OpenGL", platform);
  }

  void acquire() {
    std::lock_guard<std::mutex> lock(mutex);
    if (refs == 0) {
      open();
      try {
        chooseConfig();
      } catch (...) {
        eglTerminate(display);
        display = EGL_NO_DISPLAY;
        throw;
      }
    }
    ++refs;
  }

  void release() {
    std::lock_guard<std::mutex> lock(mutex);
    if (--refs == 0) {
      eglTerminate(display);
      display = EGL_NO_DISPLAY;
      config = nullptr;
      no_config = false;
    }
  }
};

}  // namespace

EglContext::EglContext() {
  SharedDisplay& shared = SharedDisplay::get();
  shared.acquire();
  try {
    // The bound API is per thread.
    if (eglBindAPI(EGL_OPENGL_API) != EGL_TRUE) {
      fail("{}: desktop OpenGL is not available ({})", shared.platform, eglErrorName(eglGetError()));
    }
    const EGLint attribs[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 3,
                              EGL_CONTEXT_OPENGL_PROFILE_MASK,
                              EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
    EGLContext ctx = eglCreateContext(shared.display, shared.no_config ? EGL_NO_CONFIG_KHR : shared.config,
                                      EGL_NO_CONTEXT, attribs);
    if (ctx == EGL_NO_CONTEXT) {
      fail("{}: cannot create an OpenGL 3.3 core context ({})", shared.platform,
           eglErrorName(eglGetError()));
    }
    context_ = ctx;
    if (eglMakeCurrent(shared.display, EGL_NO_SURFACE, EGL_NO_SURFACE, ctx) != EGL_TRUE) {
      const EGLint err = eglGetError();
      eglDestroyContext(shared.display, ctx);
      context_ = nullptr;
      fail("{}: cannot make the OpenGL context current ({})", shared.platform, eglErrorName(err));
    }
  } catch (...) {
    shared.release();
    throw;
  }
  const auto* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  info_ = fmt::format("{} / {}", shared.platform, renderer ? renderer : "unknown GL renderer");
}

EglContext::~EglContext() {
  SharedDisplay& shared = SharedDisplay::get();
  if (eglGetCurrentContext() == static_cast<EGLContext>(context_)) {
    eglMakeCurrent(shared.display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  }
  eglDestroyContext(shared.display, static_cast<EGLContext>(context_));
  shared.release();
}

void EglContext::makeCurrent() {
  if (eglGetCurrentContext() == static_cast<EGLContext>(context_)) return;
  SharedDisplay& shared = SharedDisplay::get();
  if (eglMakeCurrent(shared.display, EGL_NO_SURFACE, EGL_NO_SURFACE,
                     static_cast<EGLContext>(context_)) != EGL_TRUE) {
    // Most likely the context is current on another thread: a usage bug.
    fail("{}: cannot make the renderer's OpenGL context current on this thread ({}); "
         "use each Renderer from one thread at a time",
         shared.platform, eglErrorName(eglGetError()));
  }
}

}  // namespace navbench::sim
