#pragma once
// Private to the renderer: a headless EGL + OpenGL 3.3 core context with no
// surface (rendering goes to an FBO). EGL displays are shared by the
// contexts in the process and reference-counted (on llvmpipe contexts are
// spread over two displays so two threads rasterize in parallel); each
// EglContext is its own GL context, current on the thread that created it.
//
// Platform choice, in order:
//  1. NAVBENCH_EGL_DEVICE=<index>: that EGL device (EGL_EXT_device_enumeration).
//  2. The first hardware EGL device (e.g. an NVIDIA GPU), skipping software
//     ones (EGL_MESA_device_software).
//  3. Mesa's surfaceless platform (llvmpipe on CPU machines).
//  4. eglGetDisplay(EGL_DEFAULT_DISPLAY) as a last resort.
#include <string>

namespace navbench::sim {

/// llvmpipe's rasterizer thread count for a renderer that may use `share`
/// cores, drawing `pixels` per frame (0 = unknown); see the figures in
/// EglContext.cpp.
std::string lpNumThreadsFor(int share, long pixels);
/// Sets LP_NUM_THREADS to lpNumThreadsFor() unless the user set it.
void planRendererThreads(int share, long pixels);

class EglContext {
 public:
  /// Opens (or reuses) the display and makes a new context current on the
  /// calling thread. Throws navbench::Error naming what failed.
  EglContext();
  ~EglContext();
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;

  /// Makes this context current on the calling thread if it is not already.
  void makeCurrent();

  /// E.g. "EGL surfaceless / llvmpipe (LLVM 15.0.6, 256 bits)"; valid after
  /// construction (queries GL_RENDERER once).
  const std::string& backendInfo() const { return info_; }

 private:
  void* context_ = nullptr;  // EGLContext
  int slot_ = 0;             // which shared display (see EglContext.cpp)
  std::string info_;
};

}  // namespace navbench::sim
