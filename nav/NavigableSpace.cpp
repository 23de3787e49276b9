#include "nav/NavigableSpace.h"

#include "core/Error.h"
#include "core/ParallelFor.h"
#include "core/SeededRng.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <fstream>
#include <thread>

namespace navbench::nav {

namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr char kMagic[8] = {'N', 'B', 'N', 'A', 'V', 'M', '0', '2'};
constexpr int kMaxSurfacesPerColumn = 24;
constexpr double kMaxCells = 50e6;

void checkConfig(const NavigableConfig& c) {
  if (!std::isfinite(c.resolution) || c.resolution <= 0.0f)
    fail("navigable space: resolution must be finite and > 0, got {}", c.resolution);
  if (!std::isfinite(c.agent.height) || c.agent.height <= 0.0f || !std::isfinite(c.agent.radius) ||
      c.agent.radius < 0.0f || !std::isfinite(c.agent.max_climb) || c.agent.max_climb < 0.0f)
    fail("navigable space: bad agent shape (height {}, radius {}, max_climb {})", c.agent.height,
         c.agent.radius, c.agent.max_climb);
  if (!std::isfinite(c.vertical_tolerance) || c.vertical_tolerance < 0.0f)
    fail("navigable space: vertical_tolerance must be finite and >= 0, got {}", c.vertical_tolerance);
}

}  // namespace

/// Does the geometry work of NavigableSpace::build (friend of NavigableSpace).
class NavigableSpaceBuilder {
 public:
  static std::shared_ptr<NavigableSpace> build(const sim::Scene& scene, const NavigableConfig& config);
  static std::shared_ptr<NavigableSpace> make() {
    return std::shared_ptr<NavigableSpace>(new NavigableSpace());
  }
};

std::shared_ptr<NavigableSpace> NavigableSpaceBuilder::build(const sim::Scene& scene,
                                                             const NavigableConfig& config) {
  checkConfig(config);
  if (scene.triangleCount() == 0) fail("navigable space: scene '{}' has no triangles", scene.source);
  const sim::Aabb bounds = scene.bounds();
  const float res = config.resolution;
  const double cells_x = std::ceil((bounds.max.x() - bounds.min.x()) / res) + 2;
  const double cells_z = std::ceil((bounds.max.z() - bounds.min.z()) / res) + 2;
  if (cells_x * cells_z > kMaxCells)
    fail("navigable space: scene '{}' is {:.1f} x {:.1f} m; resolution {} m needs {:.0f} cells (max {:.0f})",
         scene.source, bounds.size().x(), bounds.size().z(), res, cells_x * cells_z, kMaxCells);

  auto space = make();
  NavigableSpace& s = *space;
  s.config_ = config;
  s.cols_ = static_cast<int>(cells_x);
  s.rows_ = static_cast<int>(cells_z);
  s.origin_x_ = bounds.min.x() - res;
  s.origin_z_ = bounds.min.z() - res;
  s.scene_triangles_ = scene.triangleCount();
  s.scene_min_ = bounds.min;
  s.scene_max_ = bounds.max;

  // Inflating the radius by half a cell diagonal makes every point of a
  // navigable cell free, not only its centre.
  sim::AgentShape inflated = config.agent;
  inflated.radius += res * 0.5f * std::sqrt(2.0f);
  const sim::CollisionWorld world(scene, inflated);

  const float top = bounds.max.y() + 0.5f;
  const float bottom = bounds.min.y() - 0.5f;
  const float roof = bounds.max.y() - 0.05f;
  const float height = config.agent.height;
  const size_t n_cells = static_cast<size_t>(s.cols_) * s.rows_;
  // Per column, the floors found (ascending), flattened: offsets into `floors`.
  std::vector<std::vector<float>> row_floors(s.rows_);
  std::vector<std::vector<uint8_t>> row_counts(s.rows_);

  auto scanRow = [&](int r) {
    std::vector<float>& out = row_floors[r];
    std::vector<uint8_t>& counts = row_counts[r];
    counts.assign(s.cols_, 0);
    const float z = s.origin_z_ + (r + 0.5f) * res;
    float hits[kMaxSurfacesPerColumn];
    for (int c = 0; c < s.cols_; ++c) {
      const float x = s.origin_x_ + (c + 0.5f) * res;
      int n_hits = 0;
      float y = top;
      // Every surface crossing this column, top down.
      while (n_hits < kMaxSurfacesPerColumn) {
        const float d = world.raycast(Eigen::Vector3f(x, y, z), Eigen::Vector3f(0, -1, 0), y - bottom);
        if (!std::isfinite(d)) break;
        const float hit = y - d;
        hits[n_hits++] = hit;
        y = hit - 0.005f;
        if (y <= bottom) break;
      }
      // A floor needs agent.height of open room up to the next surface above
      // (this also rejects the inside of closed solids: slab undersides, the
      // floor under a bed), then a collision-free body.
      int found = 0;
      for (int i = n_hits - 1; i >= 0; --i) {
        const float hit = hits[i];
        const float above = i > 0 ? hits[i - 1] : kInf;
        if (above - hit < height - 1e-3f) continue;
        if (config.skip_roof && hit > roof) continue;
        if (!world.isFree(Eigen::Vector3f(x, hit, z))) continue;
        out.push_back(hit);
        ++found;
      }
      counts[c] = static_cast<uint8_t>(found);
    }
  };

  parallelFor(static_cast<size_t>(s.rows_), std::min(config.threads, 64),
              [&](size_t r) { scanRow(static_cast<int>(r)); });

  // Height bands: sorted floor heights split where consecutive heights differ
  // by more than max_climb (a ramp or staircase stays one band).
  std::vector<float> all;
  for (const auto& v : row_floors) all.insert(all.end(), v.begin(), v.end());
  std::sort(all.begin(), all.end());
  std::vector<float> band_lo;
  for (size_t i = 0; i < all.size(); ++i)
    if (i == 0 || all[i] - all[i - 1] > config.agent.max_climb) band_lo.push_back(all[i]);
  auto bandOf = [&](float y) {
    return static_cast<int>(std::upper_bound(band_lo.begin(), band_lo.end(), y) - band_lo.begin()) - 1;
  };

  // Level = (band, layer): a column with two floors in one band (a ramp up to
  // a gallery above a lower floor) puts the higher one on the next layer.
  std::vector<std::pair<int, int>> level_keys;  // (band, layer), sorted
  std::vector<std::vector<float>> level_floor;
  auto levelIndex = [&](int band, int layer) {
    auto key = std::make_pair(band, layer);
    auto it = std::lower_bound(level_keys.begin(), level_keys.end(), key);
    if (it != level_keys.end() && *it == key) return static_cast<int>(it - level_keys.begin());
    const int at = static_cast<int>(it - level_keys.begin());
    level_keys.insert(it, key);
    level_floor.insert(level_floor.begin() + at, std::vector<float>(n_cells, kNaN));
    return at;
  };
  for (int r = 0; r < s.rows_; ++r) {
    size_t k = 0;
    for (int c = 0; c < s.cols_; ++c) {
      const int n = row_counts[r][c];
      int prev_band = -1, layer = 0;
      for (int i = 0; i < n; ++i, ++k) {
        const float y = row_floors[r][k];
        const int band = bandOf(y);
        layer = band == prev_band ? layer + 1 : 0;
        prev_band = band;
        const int li = levelIndex(band, layer);
        level_floor[li][static_cast<size_t>(r) * s.cols_ + c] = y;
      }
    }
  }
  s.levels_.resize(level_floor.size());
  for (size_t i = 0; i < level_floor.size(); ++i) s.levels_[i].floor = std::move(level_floor[i]);
  s.finalize();
  s.free_ = buildFreeSpace(&scene, s);
  return space;
}

std::shared_ptr<const NavigableSpace> NavigableSpace::build(const sim::Scene& scene,
                                                            const NavigableConfig& config) {
  return NavigableSpaceBuilder::build(scene, config);
}

std::shared_ptr<const NavigableSpace> NavigableSpace::fromMask(const std::vector<uint8_t>& mask, int cols,
                                                               int rows, float origin_x, float origin_z,
                                                               float resolution, float floor_y,
                                                               const sim::AgentShape& agent, bool with_free_space) {
  NavigableConfig config;
  config.agent = agent;
  config.resolution = resolution;
  checkConfig(config);
  if (cols <= 0 || rows <= 0 || mask.size() != static_cast<size_t>(cols) * rows)
    fail("navigable mask: {} values for a {} x {} grid", mask.size(), cols, rows);
  if (!std::isfinite(origin_x) || !std::isfinite(origin_z) || !std::isfinite(floor_y))
    fail("navigable mask: non-finite origin ({}, {}) or floor {}", origin_x, origin_z, floor_y);
  auto space = NavigableSpaceBuilder::make();
  space->config_ = config;
  space->cols_ = cols;
  space->rows_ = rows;
  space->origin_x_ = origin_x;
  space->origin_z_ = origin_z;
  Level level;
  level.floor.assign(mask.size(), kNaN);
  for (size_t i = 0; i < mask.size(); ++i)
    if (mask[i]) level.floor[i] = floor_y;
  space->levels_.push_back(std::move(level));
  space->finalize();
  if (with_free_space) space->free_ = buildFreeSpace(nullptr, *space);
  return space;
}

void NavigableSpace::finalize() {
  const size_t n_cells = static_cast<size_t>(cols_) * rows_;
  islands_.clear();
  island_cells_.clear();
  // Drop empty levels; order by height.
  levels_.erase(std::remove_if(levels_.begin(), levels_.end(),
                               [](const Level& l) {
                                 return std::none_of(l.floor.begin(), l.floor.end(),
                                                     [](float y) { return std::isfinite(y); });
                               }),
                levels_.end());
  for (Level& l : levels_) {
    std::vector<float> ys;
    for (float y : l.floor)
      if (std::isfinite(y)) ys.push_back(y);
    std::sort(ys.begin(), ys.end());
    l.height = ys[ys.size() / 2];
    l.min_height = ys.front();
    l.max_height = ys.back();
    l.cell_count = static_cast<int>(ys.size());
  }
  std::stable_sort(levels_.begin(), levels_.end(),
                   [](const Level& a, const Level& b) { return a.height < b.height; });

  const float climb = config_.agent.max_climb + 1e-4f;
  const float res = config_.resolution;
  std::vector<int32_t> stack;
  for (size_t li = 0; li < levels_.size(); ++li) {
    Level& l = levels_[li];
    l.island.assign(n_cells, -1);
    for (size_t start = 0; start < n_cells; ++start) {
      if (!std::isfinite(l.floor[start]) || l.island[start] >= 0) continue;
      const int id = static_cast<int>(islands_.size());
      std::vector<int32_t> cells;
      l.island[start] = id;
      stack.assign(1, static_cast<int32_t>(start));
      while (!stack.empty()) {
        const int32_t cur = stack.back();
        stack.pop_back();
        cells.push_back(cur);
        const int c = cur % cols_, r = cur / cols_;
        const float y = l.floor[cur];
        for (int dr = -1; dr <= 1; ++dr) {
          for (int dc = -1; dc <= 1; ++dc) {
            if (!dr && !dc) continue;
            const int nc = c + dc, nr = r + dr;
            if (!inGrid(nc, nr)) continue;
            const int32_t ni = nr * cols_ + nc;
            if (l.island[ni] >= 0 || !std::isfinite(l.floor[ni]) || std::fabs(l.floor[ni] - y) > climb) continue;
            l.island[ni] = id;
            stack.push_back(ni);
          }
        }
      }
      std::sort(cells.begin(), cells.end());
      Island is;
      is.id = id;
      is.level = static_cast<int>(li);
      is.cell_count = static_cast<int>(cells.size());
      is.area = static_cast<float>(cells.size()) * res * res;
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      for (int32_t ci : cells) sum += cellCenter(static_cast<int>(li), ci % cols_, ci / cols_).cast<double>();
      is.centroid = (sum / static_cast<double>(cells.size())).cast<float>();
      double r2 = 0.0;
      for (int32_t ci : cells) {
        const Eigen::Vector3f p = cellCenter(static_cast<int>(li), ci % cols_, ci / cols_);
        const double dx = p.x() - is.centroid.x(), dz = p.z() - is.centroid.z();
        r2 = std::max(r2, dx * dx + dz * dz);
      }
      is.radius = static_cast<float>(std::sqrt(r2)) + res * 0.5f * std::sqrt(2.0f);
      islands_.push_back(is);
      island_cells_.push_back(std::move(cells));
    }
  }
}

float NavigableSpace::navigableArea() const {
  double a = 0.0;
  for (const Island& i : islands_) a += i.area;
  return static_cast<float>(a);
}

int NavigableSpace::largestIsland() const {
  int best = -1;
  for (const Island& i : islands_)
    if (best < 0 || i.cell_count > islands_[best].cell_count) best = i.id;
  return best;
}

int NavigableSpace::colOf(float x) const {
  return static_cast<int>(std::floor((x - origin_x_) / config_.resolution));
}
int NavigableSpace::rowOf(float z) const {
  return static_cast<int>(std::floor((z - origin_z_) / config_.resolution));
}

Eigen::Vector3f NavigableSpace::cellCenter(int level, int col, int row) const {
  float y = kNaN;
  if (level >= 0 && level < static_cast<int>(levels_.size()) && inGrid(col, row))
    y = levels_[level].floor[static_cast<size_t>(row) * cols_ + col];
  return Eigen::Vector3f(origin_x_ + (col + 0.5f) * config_.resolution, y,
                         origin_z_ + (row + 0.5f) * config_.resolution);
}

int NavigableSpace::islandAt(int level, int col, int row) const {
  if (level < 0 || level >= static_cast<int>(levels_.size()) || !inGrid(col, row)) return -1;
  return levels_[level].island[static_cast<size_t>(row) * cols_ + col];
}

GridLocation NavigableSpace::locate(const Eigen::Vector3f& p) const {
  GridLocation loc;
  if (!p.allFinite()) return loc;
  loc.col = colOf(p.x());
  loc.row = rowOf(p.z());
  if (!inGrid(loc.col, loc.row)) return loc;
  const size_t ci = static_cast<size_t>(loc.row) * cols_ + loc.col;
  float best = kInf;
  for (size_t li = 0; li < levels_.size(); ++li) {
    const float y = levels_[li].floor[ci];
    if (!std::isfinite(y)) continue;
    const float dy = std::fabs(y - p.y());
    if (dy <= config_.vertical_tolerance && dy < best) {
      best = dy;
      loc.level = static_cast<int>(li);
      loc.island = levels_[li].island[ci];
    }
  }
  return loc;
}

bool NavigableSpace::isNavigable(const Eigen::Vector3f& p) const { return locate(p).island >= 0; }
int NavigableSpace::islandOf(const Eigen::Vector3f& p) const { return locate(p).island; }
int NavigableSpace::levelOf(const Eigen::Vector3f& p) const {
  const GridLocation l = locate(p);
  return l.island >= 0 ? l.level : -1;
}
float NavigableSpace::islandRadius(const Eigen::Vector3f& p) const {
  const int i = islandOf(p);
  return i >= 0 ? islands_[i].radius : 0.0f;
}
float NavigableSpace::floorHeight(const Eigen::Vector3f& p) const {
  const GridLocation l = locate(p);
  return l.island >= 0 ? levels_[l.level].floor[static_cast<size_t>(l.row) * cols_ + l.col] : kNaN;
}

std::optional<Eigen::Vector3f> NavigableSpace::snap(const Eigen::Vector3f& p, float max_distance) const {
  if (!p.allFinite() || levels_.empty()) return std::nullopt;
  GridLocation loc = locate(p);
  if (loc.island >= 0)
    return Eigen::Vector3f(p.x(), levels_[loc.level].floor[static_cast<size_t>(loc.row) * cols_ + loc.col], p.z());
  // Level: the one whose height band is nearest to p.y.
  int level = 0;
  float best_dy = kInf;
  for (size_t li = 0; li < levels_.size(); ++li) {
    const Level& l = levels_[li];
    const float dy = p.y() < l.min_height ? l.min_height - p.y() : (p.y() > l.max_height ? p.y() - l.max_height : 0.0f);
    if (dy < best_dy) {
      best_dy = dy;
      level = static_cast<int>(li);
    }
  }
  const Level& l = levels_[level];
  const float res = config_.resolution;
  const double u = (p.x() - origin_x_) / res, v = (p.z() - origin_z_) / res;
  const int c0 = static_cast<int>(std::floor(u)), r0 = static_cast<int>(std::floor(v));
  // Distance from the point to the grid (0 when inside it), to start the ring search there.
  const int max_ring = std::max(cols_, rows_) + std::abs(c0) + std::abs(r0) + 2;
  double best = kInf;
  int best_c = -1, best_r = -1;
  for (int ring = 0; ring <= max_ring; ++ring) {
    // Cells on this ring are at least (ring - 1) cells away.
    if ((ring - 1) * static_cast<double>(res) > std::min<double>(best, max_distance)) break;
    const int rlo = r0 - ring, rhi = r0 + ring;
    for (int r = rlo; r <= rhi; ++r) {
      if (r < 0 || r >= rows_) continue;
      const bool edge_row = r == rlo || r == rhi;
      const int step = edge_row ? 1 : 2 * ring;
      for (int c = c0 - ring; c <= c0 + ring; c += std::max(step, 1)) {
        if (c < 0 || c >= cols_) continue;
        if (!std::isfinite(l.floor[static_cast<size_t>(r) * cols_ + c])) continue;
        const double dx = u < c ? c - u : (u > c + 1 ? u - (c + 1) : 0.0);
        const double dz = v < r ? r - v : (v > r + 1 ? v - (r + 1) : 0.0);
        const double d = std::sqrt(dx * dx + dz * dz) * res;
        if (d < best) {
          best = d;
          best_c = c;
          best_r = r;
        }
      }
    }
  }
  // Height beyond the tolerance counts as distance too (a point 3 m above
  // the only floor is not "near" it).
  const double dy = std::max(0.0f, best_dy - config_.vertical_tolerance);
  if (best_c < 0 || std::hypot(best, dy) > max_distance) return std::nullopt;
  // Closest point of that cell, kept just inside it.
  const double eps = 1e-3;
  const double su = std::clamp(u, best_c + eps, best_c + 1 - eps);
  const double sv = std::clamp(v, best_r + eps, best_r + 1 - eps);
  return Eigen::Vector3f(static_cast<float>(origin_x_ + su * res),
                         l.floor[static_cast<size_t>(best_r) * cols_ + best_c],
                         static_cast<float>(origin_z_ + sv * res));
}

Eigen::Vector3f NavigableSpace::sample(std::mt19937_64& rng, float min_island_radius) const {
  uint64_t total = 0;
  for (const Island& i : islands_)
    if (i.radius >= min_island_radius) total += static_cast<uint64_t>(i.cell_count);
  if (total == 0)
    fail("navigable space: no island with radius >= {} m (largest radius {} m)", min_island_radius,
         islands_.empty() ? 0.0f : std::max_element(islands_.begin(), islands_.end(), [](const Island& a, const Island& b) {
           return a.radius < b.radius;
         })->radius);
  uint64_t k = uniformIndex(rng, total);
  for (const Island& i : islands_) {
    if (i.radius < min_island_radius) continue;
    if (k < static_cast<uint64_t>(i.cell_count)) {
      const int32_t ci = island_cells_[i.id][k];
      const int c = ci % cols_, r = ci / cols_;
      const float res = config_.resolution;
      const double ju = uniform01(rng), jv = uniform01(rng);
      return Eigen::Vector3f(static_cast<float>(origin_x_ + (c + ju) * res),
                             levels_[i.level].floor[ci], static_cast<float>(origin_z_ + (r + jv) * res));
    }
    k -= static_cast<uint64_t>(i.cell_count);
  }
  NAVBENCH_ASSERT(false);
  return {};
}

Eigen::Vector3f NavigableSpace::sampleOnIsland(std::mt19937_64& rng, int island) const {
  if (island < 0 || island >= static_cast<int>(islands_.size()))
    fail("navigable space: no island {} (have {})", island, islands_.size());
  const Island& i = islands_[island];
  const int32_t ci = island_cells_[island][uniformIndex(rng, static_cast<uint64_t>(i.cell_count))];
  const int c = ci % cols_, r = ci / cols_;
  const float res = config_.resolution;
  const double ju = uniform01(rng), jv = uniform01(rng);
  return Eigen::Vector3f(static_cast<float>(origin_x_ + (c + ju) * res), levels_[i.level].floor[ci],
                         static_cast<float>(origin_z_ + (r + jv) * res));
}

// ---- persistence ----

namespace {

template <typename T>
void put(std::ofstream& out, const T& v) {
  out.write(reinterpret_cast<const char*>(&v), sizeof(T));
}
template <typename T>
void get(std::ifstream& in, T& v, const std::string& path) {
  in.read(reinterpret_cast<char*>(&v), sizeof(T));
  if (!in) fail("navigable map '{}': truncated file", path);
}

}  // namespace

void NavigableSpace::save(const std::string& path) const {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) fail("navigable map '{}': cannot open for writing", path);
  out.write(kMagic, sizeof(kMagic));
  put(out, config_.agent.height);
  put(out, config_.agent.radius);
  put(out, config_.agent.max_climb);
  put(out, config_.resolution);
  put(out, config_.vertical_tolerance);
  put(out, static_cast<uint8_t>(config_.skip_roof));
  put(out, origin_x_);
  put(out, origin_z_);
  put(out, static_cast<int32_t>(cols_));
  put(out, static_cast<int32_t>(rows_));
  put(out, scene_triangles_);
  for (int i = 0; i < 3; ++i) put(out, scene_min_[i]);
  for (int i = 0; i < 3; ++i) put(out, scene_max_[i]);
  put(out, static_cast<int32_t>(levels_.size()));
  for (const Level& l : levels_)
    out.write(reinterpret_cast<const char*>(l.floor.data()), static_cast<std::streamsize>(l.floor.size() * sizeof(float)));
  put(out, static_cast<int32_t>(free_.regions.size()));
  for (const FreeRegion& r : free_.regions) {
    put(out, static_cast<int32_t>(r.level));
    put(out, static_cast<uint8_t>(r.exact));
    put(out, r.floor_y);
    put(out, static_cast<int32_t>(r.rings.size()));
    for (const Ring& ring : r.rings) {
      put(out, static_cast<int32_t>(ring.size()));
      out.write(reinterpret_cast<const char*>(ring.data()), static_cast<std::streamsize>(ring.size() * sizeof(ring[0])));
    }
  }
  for (int id : free_.island_region) put(out, static_cast<int32_t>(id));
  if (!out) fail("navigable map '{}': write failed", path);
}

std::shared_ptr<const NavigableSpace> NavigableSpace::load(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail("navigable map '{}': cannot open", path);
  char magic[8];
  in.read(magic, sizeof(magic));
  if (!in || std::memcmp(magic, kMagic, sizeof(kMagic)) != 0)
    fail("navigable map '{}': not a navbench navigable map", path);
  auto space = NavigableSpaceBuilder::make();
  NavigableSpace& s = *space;
  uint8_t skip_roof = 0;
  int32_t cols = 0, rows = 0, n_levels = 0;
  get(in, s.config_.agent.height, path);
  get(in, s.config_.agent.radius, path);
  get(in, s.config_.agent.max_climb, path);
  get(in, s.config_.resolution, path);
  get(in, s.config_.vertical_tolerance, path);
  get(in, skip_roof, path);
  get(in, s.origin_x_, path);
  get(in, s.origin_z_, path);
  get(in, cols, path);
  get(in, rows, path);
  get(in, s.scene_triangles_, path);
  for (int i = 0; i < 3; ++i) get(in, s.scene_min_[i], path);
  for (int i = 0; i < 3; ++i) get(in, s.scene_max_[i], path);
  get(in, n_levels, path);
  s.config_.skip_roof = skip_roof != 0;
  try {
    checkConfig(s.config_);
  } catch (const Error& e) {
    fail("navigable map '{}': {}", path, e.what());
  }
  if (cols <= 0 || rows <= 0 || static_cast<double>(cols) * rows > kMaxCells || n_levels < 0 || n_levels > 4096 ||
      !std::isfinite(s.origin_x_) || !std::isfinite(s.origin_z_))
    fail("navigable map '{}': corrupt header ({} x {} cells, {} levels)", path, cols, rows, n_levels);
  s.cols_ = cols;
  s.rows_ = rows;
  s.levels_.resize(n_levels);
  for (Level& l : s.levels_) {
    l.floor.resize(static_cast<size_t>(cols) * rows);
    in.read(reinterpret_cast<char*>(l.floor.data()), static_cast<std::streamsize>(l.floor.size() * sizeof(float)));
    if (!in) fail("navigable map '{}': truncated file", path);
  }
  s.finalize();
  int32_t n_regions = 0;
  get(in, n_regions, path);
  if (n_regions < 0 || n_regions > 1 << 20) fail("navigable map '{}': corrupt region count {}", path, n_regions);
  s.free_.regions.resize(static_cast<size_t>(n_regions));
  for (FreeRegion& r : s.free_.regions) {
    int32_t level = 0, n_rings = 0;
    uint8_t exact = 0;
    get(in, level, path);
    get(in, exact, path);
    get(in, r.floor_y, path);
    get(in, n_rings, path);
    if (level < 0 || level >= n_levels || n_rings < 1 || n_rings > 1 << 20)
      fail("navigable map '{}': corrupt region (level {}, {} rings)", path, level, n_rings);
    r.level = level;
    r.exact = exact != 0;
    r.rings.resize(static_cast<size_t>(n_rings));
    for (Ring& ring : r.rings) {
      int32_t n = 0;
      get(in, n, path);
      if (n < 3 || n > 1 << 24) fail("navigable map '{}': corrupt ring of {} vertices", path, n);
      ring.resize(static_cast<size_t>(n));
      in.read(reinterpret_cast<char*>(ring.data()), static_cast<std::streamsize>(ring.size() * sizeof(ring[0])));
      if (!in) fail("navigable map '{}': truncated file", path);
      for (const auto& v : ring)
        if (!v.allFinite()) fail("navigable map '{}': non-finite region vertex", path);
    }
  }
  s.free_.island_region.resize(s.islands_.size());
  for (int& id : s.free_.island_region) {
    int32_t v = 0;
    get(in, v, path);
    if (v < 0 || v >= n_regions) fail("navigable map '{}': island refers to region {} of {}", path, v, n_regions);
    id = v;
  }
  return space;
}

std::shared_ptr<const NavigableSpace> NavigableSpace::loadOrBuild(const sim::Scene& scene,
                                                                  const std::string& cache_path,
                                                                  const NavigableConfig& config) {
  std::ifstream probe(cache_path, std::ios::binary);
  if (probe) {
    probe.close();
    try {
      auto cached = load(cache_path);
      const NavigableConfig& c = cached->config_;
      const sim::Aabb b = scene.bounds();
      if (c.resolution == config.resolution && c.agent.height == config.agent.height &&
          c.agent.radius == config.agent.radius && c.agent.max_climb == config.agent.max_climb &&
          c.vertical_tolerance == config.vertical_tolerance && c.skip_roof == config.skip_roof &&
          cached->scene_triangles_ == scene.triangleCount() && cached->scene_min_ == b.min &&
          cached->scene_max_ == b.max)
        return cached;
    } catch (const Error&) {
      // A stale or broken cache is rebuilt.
    }
  }
  auto built = build(scene, config);
  try {
    built->save(cache_path);
  } catch (const Error&) {
  }
  return built;
}

}  // namespace navbench::nav
