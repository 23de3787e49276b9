// `navbench render --scene FILE [--up y|z] --position X,Y,Z --yaw DEG
//  [--width W --height H] --out RGB.png [--depth-out DEPTH.png]
//  [--rgb-npy RGB.npy] [--depth-npy DEPTH.npy] [--json]`:
// one RGB(-D) frame from an arbitrary pose, for people and for goal images.
#include "apps/Commands.h"
#include "scenes/MeshLoader.h"
#include "core/Error.h"
#include "sim/ImageIO.h"
#include "sim/Renderer.h"
#include "sim/Simulator.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

namespace navbench::app {

namespace {

struct RenderOptions {
  std::string scene;
  std::string up = "y";
  std::string position;
  std::string yaw_text;
  int width = 640;
  int height = 480;
  std::string out;
  std::string depth_out;
  std::string rgb_npy, depth_npy;
  bool json = false;
};

/// Parses a finite float; throws navbench::Error naming `what` otherwise.
float parseFinite(const std::string& text, const std::string& what) {
  const char* begin = text.c_str();
  char* end = nullptr;
  const float v = std::strtof(begin, &end);
  if (end == begin || *end != '\0' || !std::isfinite(v)) {
    fail("{}: '{}' is not a finite number", what, text);
  }
  return v;
}

/// Parses "X,Y,Z" (three finite numbers); throws navbench::Error naming `what`.
Eigen::Vector3f parseVector3(const std::string& text, const std::string& what) {
  Eigen::Vector3f v;
  size_t start = 0;
  for (int i = 0; i < 3; ++i) {
    const size_t comma = text.find(',', start);
    const bool last = i == 2;
    if (last != (comma == std::string::npos)) {
      fail("{}: '{}' is not three comma-separated numbers X,Y,Z", what, text);
    }
    const std::string part = text.substr(start, last ? std::string::npos : comma - start);
    v[i] = parseFinite(part, what);
    start = comma + 1;
  }
  return v;
}

void runRender(const RenderOptions& o) {
  const Eigen::Vector3f feet = parseVector3(o.position, "--position");
  const float yaw_deg = parseFinite(o.yaw_text, "--yaw");
  if (o.width <= 0 || o.height <= 0) fail("--width/--height {}x{} must be positive", o.width, o.height);

  const sim::Scene scene = scenes::loadScene(o.scene, scenes::parseUpAxis(o.up));
  sim::CameraSpec camera;
  camera.width = o.width;
  camera.height = o.height;
  sim::Renderer renderer(scene, camera);
  const Eigen::Vector3f eye = feet + Eigen::Vector3f(0.0f, sim::SimulatorConfig{}.camera_height, 0.0f);
  cv::Mat rgb, depth;
  const bool want_depth = !o.depth_out.empty() || !o.depth_npy.empty();
  renderer.render(eye, sim::degToRad(yaw_deg), &rgb, want_depth ? &depth : nullptr);
  sim::writePng(o.out, rgb);
  if (!o.depth_out.empty()) sim::writePng(o.depth_out, sim::colorizeDepth(depth));
  if (!o.rgb_npy.empty()) sim::writeNpy(o.rgb_npy, rgb);
  if (!o.depth_npy.empty()) sim::writeNpy(o.depth_npy, depth);

  const sim::RenderStats& stats = renderer.lastStats();
  if (o.json) {
    nlohmann::json j = {{"out", o.out},
                        {"width", o.width},
                        {"height", o.height},
                        {"triangles", scene.triangleCount()},
                        {"triangles_drawn", stats.triangles_drawn},
                        {"render_ms", stats.render_ms},
                        {"backend", renderer.backendInfo()}};
    if (!o.depth_out.empty()) j["depth_out"] = o.depth_out;
    std::printf("%s\n", j.dump().c_str());
  } else {
    std::printf("wrote %s%s%s (%dx%d, %zu of %zu triangles drawn, %s)\n", o.out.c_str(),
                o.depth_out.empty() ? "" : " and ", o.depth_out.c_str(), o.width, o.height,
                stats.triangles_drawn, scene.triangleCount(), renderer.backendInfo().c_str());
  }
}

}  // namespace

void registerRenderCommand(CLI::App& app) {
  auto opts = std::make_shared<RenderOptions>();
  CLI::App* cmd = app.add_subcommand(
      "render", "render one RGB (and depth) frame; the camera is 1.25 m above --position");
  cmd->add_option("--scene", opts->scene, "mesh file (.glb, .gltf, .obj, .ply)")->required();
  cmd->add_option("--up", opts->up, "up axis of the file: y or z")->capture_default_str();
  cmd->add_option("--position", opts->position, "where the agent stands, meters: X,Y,Z")->required();
  cmd->add_option("--yaw", opts->yaw_text, "heading in degrees; 0 looks along -Z, positive turns left")
      ->required();
  cmd->add_option("--width", opts->width, "image width in pixels")->capture_default_str();
  cmd->add_option("--height", opts->height, "image height in pixels")->capture_default_str();
  cmd->add_option("--out", opts->out, "RGB PNG to write")->required();
  cmd->add_option("--depth-out", opts->depth_out, "colour-mapped depth PNG to write");
  cmd->add_option("--rgb-npy", opts->rgb_npy, "the RGB frame as a NumPy .npy file (H x W x 3 uint8)");
  cmd->add_option("--depth-npy", opts->depth_npy, "depth in meters as a NumPy .npy file (H x W float32, exact)");
  cmd->add_flag("--json", opts->json, "print a JSON summary");
  cmd->callback([opts] { runRender(*opts); });
}

}  // namespace navbench::app
