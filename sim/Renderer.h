#pragma once
// Headless RGB-D rendering on EGL + OpenGL 3.3 core. No X server: Mesa's
// surfaceless platform (llvmpipe) on CPU machines, the EGL device platform on
// NVIDIA GPUs, chosen automatically. Each Renderer owns its own EGL context and
// must be used only from the thread that created it; many Renderers (one per
// thread) may draw the same const Scene.
#include "sim/Pose.h"
#include "core/Protocol.h"
#include "sim/Scene.h"

#include <opencv2/core.hpp>

#include <memory>
#include <string>

namespace navbench::sim {

/// Pinhole camera. Defaults: the protocol's (core/Protocol.h), 640x480 with a
/// 120 degree horizontal FOV.
struct CameraSpec {
  int width = kProtocol.width;
  int height = kProtocol.height;
  float hfov_deg = kProtocol.hfov_deg;
  float near_m = 0.01f;  ///< near clip plane, meters
  float far_m = 100.0f;  ///< far clip plane, meters; beyond it depth is 0
  /// Skip triangles seen from behind (faster on llvmpipe). Turn off for
  /// scanned meshes whose winding is inconsistent.
  bool cull_back_faces = true;
  /// Trilinear mipmapped textures (smoother far surfaces). Off by default:
  /// on llvmpipe the per-pixel LOD costs ~1.7x the frame time at 640x480,
  /// and bilinear sampling keeps the texture detail keypoint matchers use.
  bool mipmaps = false;
};

/// Per-frame figures of the last render.
struct RenderStats {
  size_t triangles_drawn = 0;  ///< after culling
  size_t meshes_drawn = 0;
  double render_ms = 0.0;      ///< draw + readback wall time
};

class Renderer {
 public:
  /// Creates an EGL context on the calling thread and uploads `scene`.
  /// Throws navbench::Error when no EGL display/context can be made.
  Renderer(const Scene& scene, CameraSpec camera = {});
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  const CameraSpec& camera() const;

  /// Renders from a camera at `eye` (meters, world) with heading `yaw` (pitch
  /// and roll 0) into `rgb` (CV_8UC3 RGB) and `depth` (CV_32FC1 meters along
  /// the optical axis, 0 where nothing is hit). The Mats are (re)allocated only
  /// when their size/type differs, so reusing them allocates nothing. Either
  /// may be skipped by passing nullptr. Throws navbench::Error for a
  /// non-finite eye or yaw.
  void render(const Eigen::Vector3f& eye, float yaw, cv::Mat* rgb, cv::Mat* depth);

  const RenderStats& lastStats() const;

  /// Tells the software rasterizer how many cores each concurrently drawing
  /// renderer may use (ThreadBudget::per_worker). Call before the first
  /// Renderer is made (later calls do nothing on a display already open); a
  /// user-set LP_NUM_THREADS always wins. No effect on GPUs.
  static void planThreads(int share, const CameraSpec& camera);

  /// Which EGL platform and GL renderer are in use, e.g.
  /// "EGL surfaceless / llvmpipe (LLVM 15.0.6, 256 bits)".
  std::string backendInfo() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace navbench::sim
