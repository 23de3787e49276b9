#include "agents/feudalnav/MemoryProxyMap.h"

#include "core/Json.h"
#include "core/Error.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

namespace navbench::feudalnav {
namespace {

constexpr int kMaxSide = 16384;
constexpr int kLutShift = 15;  // H: colour() buckets floats by their top 16 bits (sign 0, exponent, 7 of mantissa)

uint32_t floatBits(float f) {
  uint32_t u;
  std::memcpy(&u, &f, sizeof u);
  return u;
}

void requirePositive(double v, const char* field) {
  if (!(std::isfinite(v) && v > 0.0)) fail("MemoryProxyMap: {} = {} must be a finite number > 0", field, v);
}

void validate(const MemoryProxyMapConfig& c) {
  if (c.width < 1 || c.width > kMaxSide) fail("MemoryProxyMap: width = {} is outside [1, {}]", c.width, kMaxSide);
  if (c.height < 1 || c.height > kMaxSide) fail("MemoryProxyMap: height = {} is outside [1, {}]", c.height, kMaxSide);
  requirePositive(c.pixels_per_unit, "pixels_per_unit");
  requirePositive(c.sigma_px, "sigma_px");
  requirePositive(c.truncate_sigmas, "truncate_sigmas");
  requirePositive(c.saturation, "saturation");
  requirePositive(c.disc_radius_px, "disc_radius_px");
  requirePositive(c.cluster_radius_px, "cluster_radius_px");
  if (!(std::isfinite(c.cluster_growth_px) && c.cluster_growth_px >= 0.0))
    fail("MemoryProxyMap: cluster_growth_px = {} must be a finite number >= 0", c.cluster_growth_px);
  if (!(std::isfinite(c.cluster_max_radius_px) && c.cluster_max_radius_px >= c.cluster_radius_px))
    fail("MemoryProxyMap: cluster_max_radius_px = {} must be finite and >= cluster_radius_px = {}",
         c.cluster_max_radius_px, c.cluster_radius_px);
}

// Pixel range [lo, hi] within `reach` of centre, clipped to [0, size - 1];
// empty (lo > hi) when it misses the canvas. Doubles first: the centre may be
// far off the canvas.
void span(double centre, double reach, int size, int& lo, int& hi) {
  const double a = std::max(0.0, std::ceil(centre - reach)), b = std::min(size - 1.0, std::floor(centre + reach));
  if (!(a <= b)) {
    lo = 1, hi = 0;
    return;
  }
  lo = static_cast<int>(a), hi = static_cast<int>(b);
}

// Columns [a, b] of [c0, c1] with (c - u)^2 + dy2 <= reach2: a round
// window's row. The square root only guesses the ends; the predicate itself
// settles them, so the row holds exactly the pixels the test admits. False
// when the row holds none.
bool roundRow(double u, double dy2, double reach2, int c0, int c1, int& a, int& b) {
  const auto in = [&](int c) { return (c - u) * (c - u) + dy2 <= reach2; };
  if (!(dy2 <= reach2)) return false;
  const double half = std::sqrt(reach2 - dy2);
  a = static_cast<int>(std::clamp(std::ceil(u - half), static_cast<double>(c0), static_cast<double>(c1)));
  b = static_cast<int>(std::clamp(std::floor(u + half), static_cast<double>(c0), static_cast<double>(c1)));
  while (a > c0 && in(a - 1)) --a;
  while (a <= b && !in(a)) ++a;
  while (b < c1 && in(b + 1)) ++b;
  while (b >= a && !in(b)) --b;
  return a <= b;
}

}  // namespace

const char* mpmVariantName(MpmVariant variant) {
  switch (variant) {
    case MpmVariant::Heat: return "H";
    case MpmVariant::Clusters: return "C";
    case MpmVariant::All: return "A";
  }
  return "?";
}

MpmVariant parseMpmVariant(const std::string& name) {
  for (MpmVariant v : {MpmVariant::Heat, MpmVariant::Clusters, MpmVariant::All})
    if (name == mpmVariantName(v)) return v;
  fail("unknown memory proxy map variant \"{}\" (expected H, C or A)", name);
}

nlohmann::json mpmConfigJson(const MemoryProxyMapConfig& c) {
  return {{"variant", mpmVariantName(c.variant)},
          {"width", c.width},
          {"height", c.height},
          {"pixels_per_unit", c.pixels_per_unit},
          {"sigma_px", c.sigma_px},
          {"truncate_sigmas", c.truncate_sigmas},
          {"saturation", c.saturation},
          {"disc_radius_px", c.disc_radius_px},
          {"cluster_radius_px", c.cluster_radius_px},
          {"cluster_growth_px", c.cluster_growth_px},
          {"cluster_max_radius_px", c.cluster_max_radius_px}};
}

MemoryProxyMapConfig mpmConfigFromJson(const nlohmann::json& j) {
  MemoryProxyMapConfig c;
  const JsonField config(j, "memory proxy map config");
  auto get = [&config](const char* key, auto& field) {
    if (const auto f = config.find(key)) field = jsonValue<std::decay_t<decltype(field)>>(*f);
  };
  std::string variant = mpmVariantName(c.variant);
  get("variant", variant);
  c.variant = parseMpmVariant(variant);
  get("width", c.width);
  get("height", c.height);
  get("pixels_per_unit", c.pixels_per_unit);
  get("sigma_px", c.sigma_px);
  get("truncate_sigmas", c.truncate_sigmas);
  get("saturation", c.saturation);
  get("disc_radius_px", c.disc_radius_px);
  get("cluster_radius_px", c.cluster_radius_px);
  get("cluster_growth_px", c.cluster_growth_px);
  get("cluster_max_radius_px", c.cluster_max_radius_px);
  validate(c);
  return c;
}

MemoryProxyMap::MemoryProxyMap(const MemoryProxyMapConfig& config) : config_(config) {
  validate(config_);
  canvas_ = cv::Mat::zeros(config_.height, config_.width, CV_32FC1);
  rendered_ = cv::Mat::zeros(config_.height, config_.width, CV_8UC3);  // M = 0 renders black
  cv::Mat levels(1, 256, CV_8UC1), bgr;
  for (int i = 0; i < 256; ++i) levels.at<uchar>(0, i) = static_cast<uchar>(i);
  cv::applyColorMap(levels, bgr, cv::COLORMAP_INFERNO);
  palette_.resize(256);
  for (int i = 0; i < 256; ++i) {
    const cv::Vec3b c = bgr.at<cv::Vec3b>(0, i);
    palette_[static_cast<size_t>(i)] = {c[2], c[1], c[0]};
  }
  palette_[0] = {0, 0, 0};
  // H: the smallest float reaching each level 1..255 (heatLevel is
  // monotonic), nudged to the exact float boundary of the formula.
  if (config_.variant == MpmVariant::Heat) {
    level_from_.resize(255);
    for (int k = 1; k <= 255; ++k) {
      float t = static_cast<float>(-config_.saturation * std::log(1.0 - (k - 0.5) / 255.0));
      if (!std::isfinite(t)) t = std::numeric_limits<float>::max();
      while (heatLevel(t) < k && t < std::numeric_limits<float>::max()) t = std::nextafter(t, std::numeric_limits<float>::infinity());
      while (t > 0.0f && heatLevel(std::nextafter(t, 0.0f)) >= k) t = std::nextafter(t, 0.0f);
      level_from_[static_cast<size_t>(k - 1)] = t;
    }
    // Positive floats order as their bit patterns, so a bucket of them is a
    // value range; its least member's level starts colour()'s search.
    level_lut_.resize(size_t{1} << (31 - kLutShift));
    for (size_t b = 0; b < level_lut_.size(); ++b) {
      const auto bits = static_cast<uint32_t>(b << kLutShift);
      float least;
      std::memcpy(&least, &bits, sizeof least);
      level_lut_[b] = static_cast<uint8_t>(std::upper_bound(level_from_.begin(), level_from_.end(), least) - level_from_.begin());
    }
  }
  const size_t window = static_cast<size_t>(2.0 * std::ceil(config_.truncate_sigmas * config_.sigma_px)) + 3;
  weights_x_.resize(window);
  weights_y_.resize(window);
}

void MemoryProxyMap::reset() {
  canvas_.setTo(0.0f);
  rendered_.setTo(cv::Scalar::all(0));
  centres_.clear();
  last_ = {0.0f, 0.0f};
  observations_ = 0;
  outside_ = 0;
}

Eigen::Vector2f MemoryProxyMap::toPixel(const Eigen::Vector2f& location) const {
  const float s = static_cast<float>(config_.pixels_per_unit);
  return {static_cast<float>(config_.width / 2) + location.x() * s, static_cast<float>(config_.height / 2) - location.y() * s};
}

bool MemoryProxyMap::onCanvas(const Eigen::Vector2f& pixel) const {
  const double u = std::floor(static_cast<double>(pixel.x()) + 0.5), v = std::floor(static_cast<double>(pixel.y()) + 0.5);
  return u >= 0.0 && u < config_.width && v >= 0.0 && v < config_.height;
}

int MemoryProxyMap::heatLevel(float m) const {
  const int level = static_cast<int>(std::lround(255.0 * (1.0 - std::exp(-static_cast<double>(m) / config_.saturation))));
  return std::clamp(level, 0, 255);
}

cv::Vec3b MemoryProxyMap::colour(float m) const {
  if (!(m > 0.0f)) return {0, 0, 0};  // unvisited (M >= 0): level 0
  if (config_.variant != MpmVariant::Heat) return palette_[m > 0.5f ? 255 : 0];
  // heatLevel(m) without exp: the number of level thresholds at or below m,
  // counted on from the level of m's bucket (a bucket spans 1/128 of its
  // value, less than the gap between levels, so a step at most).
  size_t level = level_lut_[floatBits(m) >> kLutShift];
  while (level < level_from_.size() && m >= level_from_[level]) ++level;
  return palette_[level];
}

void MemoryProxyMap::render(const cv::Rect& from, cv::Mat& to) const {
  for (int r = 0; r < from.height; ++r) {
    const float* src = canvas_.ptr<float>(from.y + r) + from.x;
    cv::Vec3b* dst = to.ptr<cv::Vec3b>(r);
    for (int c = 0; c < from.width; ++c) dst[c] = colour(src[c]);
  }
}

cv::Rect MemoryProxyMap::addGaussian(const Eigen::Vector2f& pixel) {
  const double reach = config_.truncate_sigmas * config_.sigma_px, u = pixel.x(), v = pixel.y();
  int c0, c1, r0, r1;
  span(u, reach, config_.width, c0, c1);
  span(v, reach, config_.height, r0, r1);
  if (c0 > c1 || r0 > r1) return {};
  // exp(-(dx^2 + dy^2) / 2 sigma^2) = exp(-dx^2 / 2 sigma^2) exp(-dy^2 / 2 sigma^2).
  const double k = -0.5 / (config_.sigma_px * config_.sigma_px);
  for (int c = c0; c <= c1; ++c) weights_x_[static_cast<size_t>(c - c0)] = static_cast<float>(std::exp(k * (c - u) * (c - u)));
  for (int r = r0; r <= r1; ++r) weights_y_[static_cast<size_t>(r - r0)] = static_cast<float>(std::exp(k * (r - v) * (r - v)));
  const double reach2 = reach * reach;
  for (int r = r0; r <= r1; ++r) {
    const double dy2 = (r - v) * (r - v);
    int a, b;
    if (!roundRow(u, dy2, reach2, c0, c1, a, b)) continue;
    float* row = canvas_.ptr<float>(r);
    const float wy = weights_y_[static_cast<size_t>(r - r0)];
    const float* wx = weights_x_.data() - c0;
    for (int c = a; c <= b; ++c) row[c] += wy * wx[c];  // a branch-free row: vectorised
  }
  return {c0, r0, c1 - c0 + 1, r1 - r0 + 1};
}

cv::Rect MemoryProxyMap::addDisc(const Eigen::Vector2f& pixel, double radius) {
  const double u = pixel.x(), v = pixel.y();
  int c0, c1, r0, r1;
  span(u, radius, config_.width, c0, c1);
  span(v, radius, config_.height, r0, r1);
  if (c0 > c1 || r0 > r1) return {};
  const double radius2 = radius * radius;
  for (int r = r0; r <= r1; ++r) {
    const double dy2 = (r - v) * (r - v);
    int a, b;
    if (!roundRow(u, dy2, radius2, c0, c1, a, b)) continue;
    float* row = canvas_.ptr<float>(r);
    std::fill(row + a, row + b + 1, 1.0f);
  }
  return {c0, r0, c1 - c0 + 1, r1 - r0 + 1};
}

bool MemoryProxyMap::add(const Eigen::Vector2f& location, int cluster) {
  if (!location.allFinite()) fail("MemoryProxyMap::add: location ({}, {}) is not finite", location.x(), location.y());
  Eigen::Vector2f drawn = location;
  cv::Rect changed;
  switch (config_.variant) {
    case MpmVariant::Heat:
      changed = addGaussian(toPixel(location));
      break;
    case MpmVariant::All:
      changed = addDisc(toPixel(location), config_.disc_radius_px);
      break;
    case MpmVariant::Clusters: {
      if (cluster < 0 || cluster > clusters())
        fail("MemoryProxyMap::add: cluster id {} is outside [0, {}] (existing centres, or the next id for a new one)",
             cluster, clusters());
      if (cluster == clusters()) centres_.push_back({location, 0});
      Centre& centre = centres_[static_cast<size_t>(cluster)];
      ++centre.visits;
      drawn = centre.location;
      // The disc only grows, so drawing the larger one over the old suffices.
      const double radius = std::min(config_.cluster_max_radius_px,
                                     config_.cluster_radius_px + config_.cluster_growth_px * centre.visits);
      changed = addDisc(toPixel(drawn), radius);
      break;
    }
  }
  if (!changed.empty()) {
    cv::Mat to = rendered_(changed);
    render(changed, to);
  }
  last_ = location;
  ++observations_;
  const bool inside = onCanvas(toPixel(drawn));
  if (!inside) ++outside_;
  return inside;
}

float MemoryProxyMap::value(const Eigen::Vector2f& location) const {
  const Eigen::Vector2f p = toPixel(location);
  const double u = p.x(), v = p.y();
  if (!(u > -1.0 && u < config_.width && v > -1.0 && v < config_.height)) return 0.0f;  // also NaN
  const int c = static_cast<int>(std::floor(u)), r = static_cast<int>(std::floor(v));
  const double fx = u - c, fy = v - r;
  auto at = [&](int row, int col) {
    return row >= 0 && row < config_.height && col >= 0 && col < config_.width ? canvas_.at<float>(row, col) : 0.0f;
  };
  return static_cast<float>((1 - fy) * ((1 - fx) * at(r, c) + fx * at(r, c + 1)) +
                            fy * ((1 - fx) * at(r + 1, c) + fx * at(r + 1, c + 1)));
}

void MemoryProxyMap::crop(const Eigen::Vector2f& centre, int width, int height, cv::Mat& out) const {
  if (width < 1 || height < 1) fail("MemoryProxyMap::crop: size {}x{} must be positive", width, height);
  if (!centre.allFinite()) fail("MemoryProxyMap::crop: centre ({}, {}) is not finite", centre.x(), centre.y());
  out.create(height, width, CV_8UC3);
  out.setTo(cv::Scalar::all(0));
  const Eigen::Vector2f p = toPixel(centre);
  // The view's top-left corner on the canvas, and the overlap (doubles: the
  // centre may be far off the canvas).
  const double x0 = std::floor(static_cast<double>(p.x()) + 0.5) - width / 2;
  const double y0 = std::floor(static_cast<double>(p.y()) + 0.5) - height / 2;
  const double ax = std::max(0.0, x0), bx = std::min<double>(config_.width, x0 + width);
  const double ay = std::max(0.0, y0), by = std::min<double>(config_.height, y0 + height);
  if (!(ax < bx && ay < by)) return;
  const cv::Rect from(static_cast<int>(ax), static_cast<int>(ay), static_cast<int>(bx - ax), static_cast<int>(by - ay));
  rendered_(from).copyTo(out(cv::Rect(static_cast<int>(ax - x0), static_cast<int>(ay - y0), from.width, from.height)));
}

cv::Mat MemoryProxyMap::cropView(const Eigen::Vector2f& centre, int width, int height, cv::Mat& scratch) const {
  if (width >= 1 && height >= 1 && centre.allFinite()) {
    const Eigen::Vector2f p = toPixel(centre);
    const double x0 = std::floor(static_cast<double>(p.x()) + 0.5) - width / 2;  // as crop() places it
    const double y0 = std::floor(static_cast<double>(p.y()) + 0.5) - height / 2;
    if (x0 >= 0.0 && y0 >= 0.0 && x0 + width <= config_.width && y0 + height <= config_.height)
      return rendered_(cv::Rect(static_cast<int>(x0), static_cast<int>(y0), width, height));
  }
  crop(centre, width, height, scratch);  // off the canvas in part, or bad arguments (named there)
  return scratch;
}

cv::Mat MemoryProxyMap::crop(const Eigen::Vector2f& centre, int width, int height) const {
  cv::Mat out;
  crop(centre, width, height, out);
  return out;
}

cv::Mat MemoryProxyMap::picture() const {
  cv::Mat out = rendered_.clone();
  const Eigen::Vector2f p = toPixel(last_);
  if (observations_ > 0 && onCanvas(p)) {
    const int radius = std::max(4, static_cast<int>(std::lround(config_.variant == MpmVariant::Heat ? config_.sigma_px : config_.disc_radius_px)));
    cv::circle(out, {static_cast<int>(std::lround(p.x())), static_cast<int>(std::lround(p.y()))}, radius,
               cv::Scalar(0, 255, 255), 1, cv::LINE_AA);
  }
  return out;
}

int MemoryProxyMap::visits(int cluster) const {
  if (cluster < 0 || cluster >= clusters()) fail("MemoryProxyMap::visits: no cluster {} ({} so far)", cluster, clusters());
  return centres_[static_cast<size_t>(cluster)].visits;
}

}  // namespace navbench::feudalnav
