#pragma once
// Where the agent can stand and walk in a scene: a 2-D grid per floor level,
// derived from any scene geometry through the Bullet collision world, with
// 8-connected islands. Built once, then immutable: every const method is safe
// to call from many threads at once.
//
// Frame: Habitat's (Y up, meters). The grid lies in the x/z plane: column c
// spans x in [origin_x + c*res, origin_x + (c+1)*res), row r spans z in
// [origin_z + r*res, origin_z + (r+1)*res). All levels share one grid frame,
// so a (col, row) means the same x/z square on every level.
//
// Guarantee: every point inside a navigable cell (not only its centre) is a
// pose where sim::CollisionWorld::isFree() is true for the agent shape the
// space was built with: cells are tested with the agent radius inflated by
// half a cell diagonal. The cells are conservative (for sampling and
// validity); distances use the exact free space (FreeSpace.h) built with
// them, where every island lies in one FreeRegion.
#include "nav/FreeSpace.h"
#include "sim/CollisionWorld.h"
#include "sim/Scene.h"

#include <Eigen/Core>

#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

namespace navbench::nav {

/// How a NavigableSpace is derived from geometry.
struct NavigableConfig {
  sim::AgentShape agent;              ///< height 1.5 m, radius 0.1 m, max_climb 0.2 m by default
  float resolution = 0.05f;           ///< meters per grid cell (<= 0.05 for the benchmark)
  float vertical_tolerance = 0.3f;    ///< meters: a 3-D point belongs to a cell's floor when |y - floor| <= this
  bool skip_roof = true;              ///< surfaces within 5 cm of the scene's top (roofs, ceiling tops) are never navigable
  int threads = 0;                    ///< worker threads for build(); 0 = hardware concurrency (result is identical)
};

/// One floor level: the navigable cells whose floor lies in one height band.
struct Level {
  float height = 0.0f;                ///< meters: median floor height of its cells
  float min_height = 0.0f;            ///< meters: lowest floor height of its cells
  float max_height = 0.0f;            ///< meters: highest floor height of its cells
  int cell_count = 0;                 ///< navigable cells on this level
  std::vector<float> floor;           ///< per cell (row-major, rows*cols): floor height in meters, NaN = not navigable
  std::vector<int32_t> island;        ///< per cell: global island id, -1 = not navigable
};

/// A connected component of navigable cells (8-connected, neighbouring floor
/// heights differ by at most agent.max_climb). Islands never span levels.
struct Island {
  int id = -1;                        ///< index into NavigableSpace::islands()
  int level = -1;                     ///< index into NavigableSpace::levels()
  int cell_count = 0;
  float area = 0.0f;                  ///< m^2
  Eigen::Vector3f centroid = Eigen::Vector3f::Zero();  ///< mean of its cell centres (meters)
  float radius = 0.0f;                ///< meters: max distance (x/z) from centroid to a cell centre, plus half a cell diagonal
};

/// Where a 3-D point falls in the grid.
struct GridLocation {
  int level = -1;
  int col = -1;
  int row = -1;
  int island = -1;                    ///< -1 when the cell is not navigable
};

class NavigableSpace {
 public:
  /// Derives the space from scene geometry: per grid column, repeated
  /// downward rays find every surface; a surface is a floor when there is at
  /// least agent.height of room above it and an agent (radius inflated by half
  /// a cell diagonal) standing there collides with nothing. Floors are grouped
  /// into levels by height, then into islands. Throws navbench::Error for an
  /// empty scene or a resolution that is not finite and positive or would need
  /// more than 50 million cells.
  static std::shared_ptr<const NavigableSpace> build(const sim::Scene& scene,
                                                     const NavigableConfig& config = {});

  /// A single-level space straight from a mask (tests, hand-built maps):
  /// `mask[row * cols + col] != 0` marks a navigable cell; every cell's floor
  /// is at `floor_y`. Throws navbench::Error for a mask of the wrong size or a
  /// bad resolution. Its free regions are the closures of its islands'
  /// cells; `with_free_space` = false skips them (a raster reference that
  /// only uses the cells).
  static std::shared_ptr<const NavigableSpace> fromMask(const std::vector<uint8_t>& mask, int cols,
                                                        int rows, float origin_x, float origin_z,
                                                        float resolution, float floor_y = 0.0f,
                                                        const sim::AgentShape& agent = {},
                                                        bool with_free_space = true);

  /// Reads a space written by save(). Throws navbench::Error naming `path`
  /// when the file is missing, truncated or not a navbench navigable map.
  static std::shared_ptr<const NavigableSpace> load(const std::string& path);

  /// Loads `cache_path` when it exists and was built from the same scene
  /// (triangle count, bounds) and config; otherwise builds and writes it
  /// (a write failure is ignored: the cache is optional).
  static std::shared_ptr<const NavigableSpace> loadOrBuild(const sim::Scene& scene,
                                                           const std::string& cache_path,
                                                           const NavigableConfig& config = {});

  /// Writes a binary file (about 5 bytes per cell and level). Throws
  /// navbench::Error naming `path` when it cannot be written.
  void save(const std::string& path) const;

  // ---- grid ----
  const NavigableConfig& config() const { return config_; }
  float resolution() const { return config_.resolution; }
  int cols() const { return cols_; }
  int rows() const { return rows_; }
  float originX() const { return origin_x_; }
  float originZ() const { return origin_z_; }
  const std::vector<Level>& levels() const { return levels_; }
  const std::vector<Island>& islands() const { return islands_; }
  /// Total navigable area over all levels, m^2.
  float navigableArea() const;
  /// The island with the most cells, -1 when nothing is navigable.
  int largestIsland() const;

  /// Column/row containing x/z (may be outside [0, cols) x [0, rows)).
  int colOf(float x) const;
  int rowOf(float z) const;
  /// World x/z of a cell centre (y is that cell's floor on `level`, NaN if none).
  Eigen::Vector3f cellCenter(int level, int col, int row) const;
  bool inGrid(int col, int row) const { return col >= 0 && row >= 0 && col < cols_ && row < rows_; }
  /// Island id of a cell on a level, -1 when out of grid or not navigable.
  int islandAt(int level, int col, int row) const;

  // ---- points ----
  /// Finds the level whose floor in p's column is closest to p.y (within
  /// vertical_tolerance). level = -1 when no level has a floor there.
  GridLocation locate(const Eigen::Vector3f& p) const;
  /// True when p lies in a navigable cell and within vertical_tolerance of its floor.
  bool isNavigable(const Eigen::Vector3f& p) const;
  /// Island id of p, -1 when p is not navigable.
  int islandOf(const Eigen::Vector3f& p) const;
  /// Level index of p, -1 when p is not navigable.
  int levelOf(const Eigen::Vector3f& p) const;
  /// Radius (meters) of the island p stands on, as Habitat's island_radius:
  /// the largest x/z distance from the island's centroid to any of its
  /// cells. 0 when p is not navigable.
  float islandRadius(const Eigen::Vector3f& p) const;
  /// Floor height under p on its level, NaN when p is not navigable.
  float floorHeight(const Eigen::Vector3f& p) const;

  // ---- exact free space ----
  /// The free regions (see FreeSpace.h); several islands may share one.
  const std::vector<FreeRegion>& regions() const { return free_.regions; }
  /// Index into regions() of the region holding island `island`.
  int regionOfIsland(int island) const { return free_.island_region.at(static_cast<size_t>(island)); }
  /// Cells of an island as row * cols + col, ascending.
  const std::vector<int32_t>& islandCells(int island) const { return island_cells_.at(static_cast<size_t>(island)); }

  /// The navigable point nearest to p (x/z distance) on the level closest to
  /// p.y (the level whose height band is nearest; ties -> lower level), with
  /// y set to the floor. When p is navigable it is returned with y on the
  /// floor. nullopt when nothing navigable lies within `max_distance` meters
  /// (x/z distance combined with any height difference beyond
  /// vertical_tolerance from that level's height band).
  std::optional<Eigen::Vector3f> snap(const Eigen::Vector3f& p,
                                      float max_distance = std::numeric_limits<float>::infinity()) const;

  /// A navigable point drawn uniformly by area over every island whose radius
  /// is at least `min_island_radius` (meters), y on the floor. Deterministic
  /// for a given rng state on every platform (no std distributions). Throws
  /// navbench::Error when no island qualifies.
  Eigen::Vector3f sample(std::mt19937_64& rng, float min_island_radius = 0.0f) const;
  /// As sample(), restricted to one island (throws for an invalid id).
  Eigen::Vector3f sampleOnIsland(std::mt19937_64& rng, int island) const;

 private:
  NavigableSpace() = default;
  void finalize();  // islands, per-island data

  NavigableConfig config_;
  float origin_x_ = 0.0f;
  float origin_z_ = 0.0f;
  int cols_ = 0;
  int rows_ = 0;
  std::vector<Level> levels_;
  std::vector<Island> islands_;
  std::vector<std::vector<int32_t>> island_cells_;  // per island: cell indices (row*cols+col)
  FreeSpace free_;
  // Provenance for loadOrBuild's staleness check.
  uint64_t scene_triangles_ = 0;
  Eigen::Vector3f scene_min_ = Eigen::Vector3f::Zero();
  Eigen::Vector3f scene_max_ = Eigen::Vector3f::Zero();

  friend class NavigableSpaceBuilder;
};

}  // namespace navbench::nav
