#pragma once
// FeudalNav's memory proxy map (MPM): a top-down-like picture of where the
// agent has been, drawn in the isomap imitator's 2-D coordinates instead of
// metric space (no pose is known). Three variants (the paper's Table 2):
//  H (Heat): a Gaussian window added at every observation's predicted
//    location, a density map; M(p) += exp(-|p - q|^2 / 2 sigma^2) for pixels
//    p within truncate_sigmas * sigma of the location q.
//  C (Clusters): binary discs at the centres of the clusters found online
//    during the episode (by the keypoint matcher); a centre's disc has radius
//    r0 + r1 * visits (capped), so it grows linearly with every observation
//    assigned to it.
//  A (All): a binary disc of fixed radius at every observation.
//
// Canvas: width x height pixels, CV_32FC1, origin (0, 0) at pixel
// (width / 2, height / 2) (integer division), pixels_per_unit pixels per
// imitator unit, imitator
// x to the right and y up (rows grow downwards). Pixel centres sit at integer
// pixel coordinates.
//
// WayNet's view (crop) and the picture are rendered as 3 channels, RGB:
// the map value v in [0, 1] (H: v = 1 - exp(-M / saturation), so one
// observation's peak is 0.63 and the view's scale does not drift with
// episode length; C and A: v = M, 0 or 1) quantised to 256 levels and
// colour-mapped with INFERNO, level 0 black. Unvisited and off-canvas pixels
// are (0, 0, 0). The paper plots its maps "in RGB"; a colormap keeps that
// 3-channel input while carrying one value per pixel. The rendered canvas is
// kept beside M and re-rendered where an update drew (a window is half a
// crop's pixels), so a crop is a copy.
//
// Sizes (sigma, radii) are in canvas pixels. The paper's "sigma = 1" gives no
// unit; read here as one map unit of sigma_px pixels [unverified].
#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace navbench::feudalnav {

/// The paper's H, C and A maps.
enum class MpmVariant { Heat, Clusters, All };

/// "H", "C", "A".
const char* mpmVariantName(MpmVariant variant);
/// Parses "H", "C" or "A"; throws navbench::Error naming the value otherwise.
MpmVariant parseMpmVariant(const std::string& name);

/// The map's constants; they belong to a trained model's config (WayNet
/// learns on maps drawn with them).
struct MemoryProxyMapConfig {
  MpmVariant variant = MpmVariant::Heat;
  int width = 1024;                     ///< canvas pixels
  int height = 1024;                    ///< canvas pixels
  double pixels_per_unit = 100.0;       ///< canvas pixels per imitator unit (the imitator's output is standardised: 1 unit = 1 SD)
  double sigma_px = 8.0;                ///< H: Gaussian sigma, pixels
  double truncate_sigmas = 3.0;         ///< H: the window's radius in sigmas
  double saturation = 1.0;              ///< H rendering: v = 1 - exp(-M / saturation)
  double disc_radius_px = 8.0;          ///< A: every observation's disc radius, pixels
  double cluster_radius_px = 6.0;       ///< C: r0, pixels
  double cluster_growth_px = 2.0;       ///< C: r1, pixels per visit
  double cluster_max_radius_px = 48.0;  ///< C: radius cap, pixels (keeps an update's cost bounded)
};

/// The config as a trained model's JSON ("mpm" in model.json), and back
/// (fields missing from `j` keep their defaults; a mistyped one or a bad
/// value is a navbench::Error naming it).
nlohmann::json mpmConfigJson(const MemoryProxyMapConfig& config);
MemoryProxyMapConfig mpmConfigFromJson(const nlohmann::json& j);

class MemoryProxyMap {
 public:
  /// Validates the config (throws navbench::Error naming the field) and
  /// allocates the canvas.
  explicit MemoryProxyMap(const MemoryProxyMapConfig& config = {});

  /// Clears the map for a new episode; allocates nothing.
  void reset();

  /// Adds one observation predicted at `location` (imitator coordinates).
  /// C only: `cluster` is the observation's cluster id from the online
  /// clustering: clusters() (the next id) opens a new centre at `location`
  /// with one visit; an existing id adds a visit to that centre and grows its
  /// disc there (`location` is then not drawn). H and A ignore `cluster`.
  /// Returns false when the drawn point (location, or the centre for C) lies
  /// off the canvas: the part of its window on the canvas is drawn and the
  /// observation is counted in outside(). Throws navbench::Error for a
  /// non-finite location or, for C, a cluster id outside [0, clusters()].
  bool add(const Eigen::Vector2f& location, int cluster = -1);

  /// The map value M at `location`, bilinear between pixel centres (so exact
  /// at a pixel centre); pixels off the canvas count as 0.
  float value(const Eigen::Vector2f& location) const;

  /// WayNet's view: `width` x `height` pixels (CV_8UC3, RGB, rendered as in
  /// the file comment) centred on `centre`: pixel (height / 2, width / 2) of
  /// the view is the canvas pixel nearest to centre; off-canvas parts are
  /// zero. Reuses `out` when it already has that size. Throws navbench::Error
  /// for a non-positive size or a non-finite centre.
  void crop(const Eigen::Vector2f& centre, int width, int height, cv::Mat& out) const;
  cv::Mat crop(const Eigen::Vector2f& centre, int width, int height) const;
  /// The same view without a copy where it lies wholly on the canvas (a
  /// header into the map's rendered canvas, valid until the next add() or
  /// reset()); elsewhere crop() into `scratch`, which is returned.
  cv::Mat cropView(const Eigen::Vector2f& centre, int width, int height, cv::Mat& scratch) const;

  /// The whole canvas rendered (CV_8UC3, RGB) with the last observation's
  /// location ringed in cyan, for people.
  cv::Mat picture() const;

  /// Continuous pixel coordinates (column, row) of a location.
  Eigen::Vector2f toPixel(const Eigen::Vector2f& location) const;

  const cv::Mat& canvas() const { return canvas_; }  ///< M, CV_32FC1
  const MemoryProxyMapConfig& config() const { return config_; }
  int observations() const { return observations_; }  ///< add() calls since reset
  int outside() const { return outside_; }            ///< of them, off the canvas
  int clusters() const { return static_cast<int>(centres_.size()); }  ///< C: centres so far
  int visits(int cluster) const;  ///< C: observations assigned to a centre; throws for an unknown id

 private:
  struct Centre {
    Eigen::Vector2f location;
    int visits = 0;
  };
  // Each returns the canvas rectangle it drew in (empty when off the canvas).
  cv::Rect addGaussian(const Eigen::Vector2f& pixel);
  cv::Rect addDisc(const Eigen::Vector2f& pixel, double radius);
  cv::Vec3b colour(float m) const;                    // a value's RGB
  int heatLevel(float m) const;                       // H: the value's level, 0..255
  void render(const cv::Rect& from, cv::Mat& to) const;  // canvas ROI -> CV_8UC3 of its size
  bool onCanvas(const Eigen::Vector2f& pixel) const;

  MemoryProxyMapConfig config_;
  cv::Mat canvas_;    // CV_32FC1, M
  cv::Mat rendered_;  // CV_8UC3, M rendered, kept current by add()
  std::vector<cv::Vec3b> palette_;  // 256 colours, level 0 black
  std::vector<float> level_from_;   // H: level_from_[k - 1] is the least value of level k
  std::vector<uint8_t> level_lut_;  // H: the level of the least float of each (bits >> 15) bucket
  std::vector<float> weights_x_, weights_y_;  // H: separable Gaussian scratch
  std::vector<Centre> centres_;
  Eigen::Vector2f last_{0.0f, 0.0f};
  int observations_ = 0;
  int outside_ = 0;
};

}  // namespace navbench::feudalnav
