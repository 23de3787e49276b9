#include "sim/EglContext.h"

#include "core/Error.h"
#include "core/ParallelFor.h"

#define GL_GLEXT_PROTOTYPES 1
#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/glcorearb.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <string>
#include <vector>

namespace navbench::sim {

// LP_NUM_THREADS (llvmpipe rasterizer threads, read when a display opens),
// measured with `navbench bench sim` on generated home test_03 (1,024
// triangles) on the quiet 2-core CPU machine, steps/s:
//   one simulator,  128x128:  0 -> 2,890-3,030   1 -> 1,950   2 -> 2,140-2,630
//   one simulator,  640x480:  0 ->   250-280     1 ->   212   2 ->   320-360
//   two simulators, 128x128:  0 -> 5,175 (two displays)         2 -> 3,920
//   two simulators, 640x480:  0 ->   489 (two displays)         2 ->   382
// So each concurrently drawing simulator gets its share of the cores
// (ThreadBudget::per_worker, core/ThreadBudget.h) as rasterizer threads,
// except that small frames (<= 256x256) and shares of one core or less
// rasterize on the calling thread (0: no hand-off, which costs more than it
// gains there). planRendererThreads() applies this before the first display
// opens; the user's own LP_NUM_THREADS always wins.
std::string lpNumThreadsFor(int share, long pixels) {
  const bool small = pixels > 0 && pixels <= 256L * 256L;
  return std::to_string(share <= 1 || small ? 0 : std::min(share, 16));
}

namespace {
// Whether LP_NUM_THREADS came from the user (then navbench never touches it).
const bool kUserLpNumThreads = std::getenv("LP_NUM_THREADS") != nullptr;
}  // namespace

void planRendererThreads(int share, long pixels) {
  if (!kUserLpNumThreads) setenv("LP_NUM_THREADS", lpNumThreadsFor(share, pixels).c_str(), 1);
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

/// A process-wide EGL display, opened by the first context on it and
/// terminated when the last one goes.
struct SharedDisplay {
  std::mutex mutex;
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLConfig config = nullptr;
  bool no_config = false;  // EGL_KHR_no_config_context and no matching config
  int refs = 0;
  std::string platform;

  /// Slot 0 is the display chosen below. Slot 1 exists only on Mesa's
  /// software renderer: the software EGL device, a second display with its
  /// own llvmpipe screen. llvmpipe serialises rasterization per screen, so
  /// two simulators on one display run no faster than one; spreading
  /// contexts over both displays lets two threads render in parallel.
  static SharedDisplay& get(int slot) {
    static SharedDisplay primary(false), second(true);
    return slot == 0 ? primary : second;
  }
  explicit SharedDisplay(bool is_alternate) : alternate(is_alternate) {}
  const bool alternate;
  bool unavailable = false;  // slot 1: no software device to open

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
    // One simulator unless planRendererThreads() said otherwise; never
    // overrides a value already set (by the user or by the plan).
    if (!kUserLpNumThreads) setenv("LP_NUM_THREADS", lpNumThreadsFor(hardwareThreads(), 0).c_str(), 0);

    const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    auto getPlatformDisplay =
        eglProc<PFNEGLGETPLATFORMDISPLAYEXTPROC>("eglGetPlatformDisplayEXT");
    auto queryDevices = eglProc<PFNEGLQUERYDEVICESEXTPROC>("eglQueryDevicesEXT");
    auto queryDeviceString = eglProc<PFNEGLQUERYDEVICESTRINGEXTPROC>("eglQueryDeviceStringEXT");
    std::string log;
    if (alternate) {
      openSoftwareDevice(getPlatformDisplay, queryDevices, queryDeviceString);
      return;
    }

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

  void openSoftwareDevice(PFNEGLGETPLATFORMDISPLAYEXTPROC getPlatformDisplay,
                          PFNEGLQUERYDEVICESEXTPROC queryDevices,
                          PFNEGLQUERYDEVICESTRINGEXTPROC queryDeviceString) {
    EGLint n = 0;
    std::vector<EGLDeviceEXT> devices;
    if (getPlatformDisplay && queryDevices && queryDeviceString &&
        queryDevices(0, nullptr, &n) == EGL_TRUE && n > 0) {
      devices.resize(static_cast<size_t>(n));
      queryDevices(n, devices.data(), &n);
      devices.resize(static_cast<size_t>(n));
    }
    std::string log;
    for (size_t i = 0; i < devices.size(); ++i) {
      if (!hasExtension(queryDeviceString(devices[i], EGL_EXTENSIONS), "EGL_MESA_device_software")) continue;
      EGLDisplay dpy = getPlatformDisplay(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr);
      if (tryInit(dpy, "EGL software device", log)) return;
    }
    fail("no second software EGL display{}", log);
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
    if (display == EGL_NO_DISPLAY) {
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

  // The display stays initialized once opened, for the life of the process:
  // initializing it again for the next renderer would load the driver again,
  // and a driver unloaded by eglTerminate takes with it the globals that
  // referenced its allocations (LeakSanitizer then reports them as leaked).
  void release() {
    std::lock_guard<std::mutex> lock(mutex);
    --refs;
  }
};

}  // namespace

namespace {

// Picks the display for a new context: slot 1 only when slot 0 is Mesa's
// surfaceless llvmpipe, already in use, and busier than slot 1.
int chooseSlot() {
  static std::mutex mutex;
  std::lock_guard<std::mutex> lock(mutex);
  SharedDisplay& primary = SharedDisplay::get(0);
  SharedDisplay& second = SharedDisplay::get(1);
  std::lock_guard<std::mutex> l0(primary.mutex);
  if (primary.refs == 0 || primary.platform != "EGL surfaceless") return 0;
  std::lock_guard<std::mutex> l1(second.mutex);
  if (second.unavailable || second.refs >= primary.refs) return 0;
  return 1;
}

}  // namespace

EglContext::EglContext() {
  slot_ = chooseSlot();
  if (slot_ == 1) {
    try {
      SharedDisplay::get(1).acquire();
    } catch (const Error&) {
      SharedDisplay& second = SharedDisplay::get(1);
      {
        std::lock_guard<std::mutex> lock(second.mutex);
        second.unavailable = true;  // fall back to the primary display
      }
      slot_ = 0;
      SharedDisplay::get(0).acquire();
    }
  } else {
    SharedDisplay::get(0).acquire();
  }
  SharedDisplay& shared = SharedDisplay::get(slot_);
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
  SharedDisplay& shared = SharedDisplay::get(slot_);
  if (eglGetCurrentContext() == static_cast<EGLContext>(context_)) {
    eglMakeCurrent(shared.display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  }
  eglDestroyContext(shared.display, static_cast<EGLContext>(context_));
  shared.release();
}

void EglContext::makeCurrent() {
  if (eglGetCurrentContext() == static_cast<EGLContext>(context_)) return;
  SharedDisplay& shared = SharedDisplay::get(slot_);
  if (eglMakeCurrent(shared.display, EGL_NO_SURFACE, EGL_NO_SURFACE,
                     static_cast<EGLContext>(context_)) != EGL_TRUE) {
    // Most likely the context is current on another thread: a usage bug.
    fail("{}: cannot make the renderer's OpenGL context current on this thread ({}); "
         "use each Renderer from one thread at a time",
         shared.platform, eglErrorName(eglGetError()));
  }
}

}  // namespace navbench::sim
