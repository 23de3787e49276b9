#include "demos/DemoSheet.h"

#include "core/Error.h"
#include "core/FileHash.h"
#include "demos/DemoGenerator.h"
#include "demos/Trajectory.h"
#include "demos/TrainHomes.h"
#include "scenes/MeshLoader.h"
#include "scenes/TopDown.h"
#include "sim/ImageIO.h"
#include "sim/Simulator.h"

#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <memory>

namespace navbench::demos {

namespace {

namespace fs = std::filesystem;

const cv::Scalar kPathColor{225, 40, 30};      // RGB: the walked path
const cv::Scalar kMarkerColor{255, 200, 0};    // shown frames on the map, clicks on the frames
const cv::Scalar kInk{20, 20, 20};
const cv::Scalar kPaper{255, 255, 255};
const cv::Scalar kPanel{235, 235, 235};

std::string actionsText(const Decision& d) {
  if (d.actions.count == 0) return "no action";
  std::string out;
  for (int i = 0; i < d.actions.count; ++i) {
    if (i) out += " + ";
    out += d.actions[i] == sim::Action::MoveForward ? "forward"
           : d.actions[i] == sim::Action::TurnLeft  ? "left"
           : d.actions[i] == sim::Action::TurnRight ? "right"
                                                    : sim::actionName(d.actions[i]);
    if (d.collided[static_cast<size_t>(i)]) out += " (bump)";
  }
  return out;
}

/// Text at `org` (baseline), shrunk to fit `max_width` pixels when longer.
void putLabel(cv::Mat& img, const std::string& text, cv::Point org, double scale, const cv::Scalar& ink,
              int max_width = 1 << 20) {
  int baseline = 0;
  const int width = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, scale, 1, &baseline).width;
  if (width > max_width) scale *= static_cast<double>(max_width) / width;
  cv::putText(img, text, org, cv::FONT_HERSHEY_SIMPLEX, scale, ink, 1, cv::LINE_AA);
}

/// One tile: the frame with the click marker and the Det rule's guide ticks,
/// and a caption "#i room: actions".
cv::Mat drawTile(const cv::Mat& frame, const Decision& d, int index, const cv::Point2d& click_scale) {
  cv::Mat tile(kSheetTileHeight, kSheetTileWidth, CV_8UC3, kPaper);
  frame.copyTo(tile(cv::Rect(0, 0, kSheetFrameWidth, kSheetFrameHeight)));
  cv::Mat f = tile(cv::Rect(0, 0, kSheetFrameWidth, kSheetFrameHeight));
  // Ticks at the edges where the Det rule changes its answer (turn band, forward line).
  const int w = kSheetFrameWidth, h = kSheetFrameHeight, band = w / 10, fwd = static_cast<int>(0.6 * h);
  for (int u : {w / 2 - band, w / 2 + band}) {
    cv::line(f, {u, 0}, {u, 8}, kPaper, 1);
    cv::line(f, {u, h - 9}, {u, h - 1}, kPaper, 1);
  }
  cv::line(f, {0, fwd}, {8, fwd}, kPaper, 1);
  cv::line(f, {w - 9, fwd}, {w - 1, fwd}, kPaper, 1);
  const cv::Point c(static_cast<int>(std::lround(d.click.u * click_scale.x)),
                    static_cast<int>(std::lround(d.click.v * click_scale.y)));
  cv::circle(f, c, 9, kInk, 3, cv::LINE_AA);
  cv::circle(f, c, 9, kMarkerColor, 2, cv::LINE_AA);
  cv::drawMarker(f, c, kMarkerColor, cv::MARKER_CROSS, 8, 1, cv::LINE_AA);
  std::string caption = fmt::format("#{} ", index);
  if (!d.room.empty()) caption += d.room + ": ";
  caption += actionsText(d);
  putLabel(tile, caption, {4, kSheetFrameHeight + 16}, 0.45, kInk, kSheetTileWidth - 8);
  return tile;
}

/// The map panel: the home from above scaled into a side x side square, the
/// path, and numbered markers at the shown decisions.
cv::Mat drawMapPanel(const sim::Scene& scene, const Trajectory& t, const std::vector<int>& shown, int side,
                     const std::string& title) {
  cv::Mat panel(side, side, CV_8UC3, kPanel);
  const int title_h = 28;
  putLabel(panel, title, {6, 19}, 0.5, kInk, side - 12);
  scenes::TopDownMap map = scenes::renderTopDown(scene);
  const double scale = std::min(static_cast<double>(side) / map.rgb.cols,
                                static_cast<double>(side - title_h) / map.rgb.rows);
  cv::Mat scaled;
  cv::resize(map.rgb, scaled, cv::Size(), scale, scale, scale < 1.0 ? cv::INTER_AREA : cv::INTER_LINEAR);
  // Draw after scaling so lines and labels keep their pixel size.
  map.rgb = scaled;
  map.transform.meters_per_pixel /= static_cast<float>(scale);
  map.transform.width = scaled.cols;
  map.transform.height = scaled.rows;
  std::vector<Eigen::Vector3f> path;
  for (const Decision& d : t.decisions) path.push_back(d.pose.position);
  if (path.size() >= 2) scenes::drawPolyline(map, path, kPathColor, 2);
  for (int i : shown) {
    const sim::Pose& p = t.decisions[static_cast<size_t>(i)].pose;
    scenes::drawHeading(map, p.position, p.yaw, kInk, 0.4f);
    scenes::drawPoint(map, p.position, kMarkerColor, 4);
    const cv::Point2f px = map.transform.toPixel(p.position);
    putLabel(map.rgb, std::to_string(i), {static_cast<int>(px.x) + 5, static_cast<int>(px.y) - 5}, 0.35, kInk);
  }
  const int x = (side - scaled.cols) / 2, y = title_h + (side - title_h - scaled.rows) / 2;
  map.rgb.copyTo(panel(cv::Rect(x, y, scaled.cols, scaled.rows)));
  return panel;
}

}  // namespace

int defaultSheetEvery(int decisions) { return std::max(1, (decisions + kSheetFrames - 1) / kSheetFrames); }

int writeDemoSheet(const DemoSheetRequest& r) {
  const std::vector<std::string> files = demoFiles(r.set_dir);
  if (r.trajectory < 0 || r.trajectory >= static_cast<int>(files.size()))
    fail("--trajectory {}: set '{}' has {} trajectories (0-{})", r.trajectory, r.set_dir, files.size(),
         static_cast<int>(files.size()) - 1);
  if (r.every < 0) fail("--every {}: must be >= 1 (or 0 for about {} frames)", r.every, kSheetFrames);
  const std::string& file = files[static_cast<size_t>(r.trajectory)];
  const Trajectory t = readTrajectory(file);
  if (t.decisions.empty()) fail("'{}' has no decisions to show", file);
  const fs::path scene_path = fs::path(r.scenes) / t.scene_id;
  if (!fs::is_regular_file(scene_path))
    fail("'{}' was made in '{}', which is not in --scenes '{}'", file, t.scene_id, r.scenes);
  const std::string hash = fileFnv1aHex(scene_path.string());
  if (hash != t.scene_hash)
    fail("'{}' has hash {}, but '{}' was made in a file with hash {} (a different or regenerated home)",
         scene_path.string(), hash, file, t.scene_hash);

  const int every = r.every > 0 ? r.every : defaultSheetEvery(static_cast<int>(t.decisions.size()));
  std::vector<int> shown;
  for (int i = 0; i < static_cast<int>(t.decisions.size()); i += every) shown.push_back(i);
  const int n = static_cast<int>(shown.size());
  const int cols = std::min(n, kSheetColumns), rows = (n + cols - 1) / cols;
  const int height = std::max(rows * kSheetTileHeight, 480);

  auto scene = std::make_shared<const sim::Scene>(scenes::loadScene(scene_path.string()));
  auto collision = std::make_shared<const sim::CollisionWorld>(*scene);
  sim::SimulatorConfig config;
  config.camera.width = kSheetFrameWidth;
  config.camera.height = kSheetFrameHeight;
  config.depth = false;
  sim::Simulator simulator(scene, collision, config);
  const std::array<int, 2> click_size = demoClickSize(r.set_dir);
  const cv::Point2d click_scale(static_cast<double>(kSheetFrameWidth) / click_size[0],
                                static_cast<double>(kSheetFrameHeight) / click_size[1]);

  cv::Mat sheet(height, height + cols * kSheetTileWidth, CV_8UC3, kPaper);
  const std::string title = fmt::format("{} in {}: {} decisions, coverage {:.2f}, every {}",
                                        fs::path(file).filename().string(), t.scene_id, t.decisions.size(),
                                        t.coverage, every);
  drawMapPanel(*scene, t, shown, height, title).copyTo(sheet(cv::Rect(0, 0, height, height)));
  for (int k = 0; k < n; ++k) {
    const Decision& d = t.decisions[static_cast<size_t>(shown[static_cast<size_t>(k)])];
    const cv::Mat tile = drawTile(simulator.reset(d.pose).rgb, d, shown[static_cast<size_t>(k)], click_scale);
    tile.copyTo(sheet(cv::Rect(height + (k % cols) * kSheetTileWidth, (k / cols) * kSheetTileHeight,
                               kSheetTileWidth, kSheetTileHeight)));
  }
  const fs::path parent = fs::path(r.out).parent_path();
  if (!parent.empty()) fs::create_directories(parent);
  sim::writePng(r.out, sheet);
  return n;
}

}  // namespace navbench::demos
