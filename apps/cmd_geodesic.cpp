// `navbench geodesic --scene FILE [--up y|z] --from X,Y,Z --to X,Y,Z [--json]`:
// the shortest walking distance (and path) between two points.
// `navbench bench geodesic --scene FILE [--up y|z] [--queries N] --json`:
// preparation time, queries per second and error against the exact
// visibility-graph reference.
#include "apps/Commands.h"
#include "nav/Geodesic.h"
#include "nav/NavigableSpace.h"
#include "episodes/Dataset.h"
#include "nav/RasterReference.h"
#include "nav/VisibilityGraph.h"
#include "scenes/MeshLoader.h"
#include "core/Error.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <cstdio>
#include <filesystem>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <random>
#include <string>
#include <vector>

namespace navbench::app {

namespace {

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

struct SceneOptions {
  std::string scene;
  std::string up = "y";
  float resolution = 0.05f;
  bool cache = false;
};

void addSceneOptions(CLI::App* cmd, SceneOptions& o) {
  cmd->add_option("--scene", o.scene, "mesh file (.glb, .gltf, .obj, .ply)")->required();
  cmd->add_option("--up", o.up, "up axis of the file: y or z")->capture_default_str();
  cmd->add_option("--resolution", o.resolution, "navigable grid cell size, meters")->capture_default_str();
  cmd->add_flag("--cache", o.cache, "read/write the navigable map beside the scene (FILE.navmap)");
}

struct Prepared {
  sim::Scene scene;
  std::shared_ptr<const nav::NavigableSpace> space;
  std::unique_ptr<nav::Geodesic> geodesic;
  double navigable_seconds = 0.0;
};

Prepared prepare(const SceneOptions& o) {
  if (!std::isfinite(o.resolution) || o.resolution <= 0.0f)
    fail("--resolution: must be a positive number of meters, got {}", o.resolution);
  Prepared p;
  p.scene = scenes::loadScene(o.scene, scenes::parseUpAxis(o.up));
  nav::NavigableConfig config;
  config.resolution = o.resolution;
  const auto t0 = Clock::now();
  p.space = o.cache ? nav::NavigableSpace::loadOrBuild(p.scene, o.scene + ".navmap", config)
                    : nav::NavigableSpace::build(p.scene, config);
  p.navigable_seconds = secondsSince(t0);
  p.geodesic = std::make_unique<nav::Geodesic>(p.space);
  return p;
}

double parseNumber(const std::string& text, const std::string& what) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !std::isfinite(v)) fail("{}: '{}' is not a finite number", what, text);
  return v;
}

Eigen::Vector3f parsePoint(const std::string& text, const std::string& what) {
  std::vector<std::string> parts;
  size_t start = 0;
  while (true) {
    const size_t comma = text.find(',', start);
    parts.push_back(text.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (parts.size() != 3) fail("{}: '{}' is not three comma-separated numbers X,Y,Z", what, text);
  return Eigen::Vector3f(static_cast<float>(parseNumber(parts[0], what)), static_cast<float>(parseNumber(parts[1], what)),
                         static_cast<float>(parseNumber(parts[2], what)));
}

nlohmann::json point(const Eigen::Vector3f& p) { return {p.x(), p.y(), p.z()}; }

// ---- navbench geodesic ----

struct GeodesicOptions {
  SceneOptions scene;
  std::string from, to;
  bool json = false;
};

void runGeodesic(const GeodesicOptions& o) {
  const Eigen::Vector3f from = parsePoint(o.from, "--from");
  const Eigen::Vector3f to = parsePoint(o.to, "--to");
  const Prepared p = prepare(o.scene);
  const nav::GeodesicPath path = p.geodesic->path(from, to);
  const float euclidean = (to - from).norm();
  if (o.json) {
    nlohmann::json j;
    j["scene"] = o.scene.scene;
    j["from"] = point(from);
    j["to"] = point(to);
    j["from_navigable"] = p.space->isNavigable(from);
    j["to_navigable"] = p.space->isNavigable(to);
    j["reachable"] = path.reachable();
    j["distance"] = path.reachable() ? nlohmann::json(path.distance) : nlohmann::json(nullptr);
    j["euclidean"] = euclidean;
    j["path"] = nlohmann::json::array();
    for (const auto& q : path.points) j["path"].push_back(point(q));
    j["resolution"] = o.scene.resolution;
    j["prepare_seconds"] = p.navigable_seconds + p.geodesic->prepareSeconds();
    std::cout << j.dump() << "\n";
  } else if (path.reachable()) {
    std::printf("%.4f\n", path.distance);
  } else {
    std::printf("inf\n");
  }
}

// ---- navbench bench geodesic ----

struct BenchOptions {
  SceneOptions scene;
  int queries = 1000;
  uint64_t seed = 1;
  float min_island_radius = 1.0f;
  int reference_queries = 100;
  std::string episodes;  ///< dataset whose episodes in this scene give the pairs

  float reference_resolution = 0.005f;
  bool json = false;
};

double quantile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return 0.0;
  return sorted[static_cast<size_t>(std::round(q * static_cast<double>(sorted.size() - 1)))];
}

using Pairs = std::vector<std::pair<Eigen::Vector3f, Eigen::Vector3f>>;

/// The query pairs, and with --episodes each pair's stored length_shortest.
struct QueryPairs {
  Pairs pairs;
  std::vector<float> stored;
};

/// With --episodes, the dataset's episodes in this scene (so their stored
/// lengths can be compared); otherwise random pairs on one island each (both
/// ends reachable), islands of radius >= min_island_radius as episode
/// generation uses.
QueryPairs queryPairs(const BenchOptions& o, const Prepared& p) {
  QueryPairs q;
  if (!o.episodes.empty()) {
    // Scene ids end in the file name.
    const std::string file = std::filesystem::path(o.scene.scene).filename().string();
    for (const episodes::Episode& e : episodes::readDataset(o.episodes)) {
      const std::string id = e.scene_id;
      if (id.size() < file.size() || id.compare(id.size() - file.size(), file.size(), file) != 0) continue;
      if (static_cast<int>(q.pairs.size()) >= o.queries) break;
      q.pairs.push_back({e.start.toPose().position, e.goal.toPose().position});
      q.stored.push_back(static_cast<float>(e.length_shortest));
    }
    if (q.pairs.empty()) fail("--episodes {}: no episode in scene '{}'", o.episodes, file);
    return q;
  }
  std::mt19937_64 rng(o.seed);
  for (int i = 0; i < o.queries; ++i) {
    const Eigen::Vector3f a = p.space->sample(rng, o.min_island_radius);
    q.pairs.push_back({a, p.space->sampleOnIsland(rng, p.space->islandOf(a))});
  }
  return q;
}

/// The timed geodesic queries, with progress on stderr for long runs.
std::vector<float> timedQueries(const Prepared& p, const Pairs& pairs, double& seconds) {
  std::vector<float> geo(pairs.size());
  const auto tq = Clock::now();
  auto last_report = tq;
  for (size_t i = 0; i < pairs.size(); ++i) {
    geo[i] = p.geodesic->distance(pairs[i].first, pairs[i].second);
    if (secondsSince(last_report) > 2.0) {
      last_report = Clock::now();
      const double rate = static_cast<double>(i + 1) / secondsSince(tq);
      std::fprintf(stderr, "bench geodesic: %zu/%zu queries, %.0f/s, ETA %.0f s\n", i + 1, pairs.size(), rate,
                   static_cast<double>(pairs.size() - i - 1) / rate);
    }
  }
  seconds = secondsSince(tq);
  return geo;
}

/// Geodesic against the exact visibility-graph reference on every pair.
struct ExactComparison {
  std::vector<double> errors;  ///< geodesic / exact - 1, sorted
  int below_straight = 0, below_exact = 0, unreachable = 0, over_1pct = 0;
  double sum = 0.0;
  double reference_seconds = 0.0;
};

ExactComparison compareWithExact(const Prepared& p, const Pairs& pairs, const std::vector<float>& geo) {
  ExactComparison c;
  std::vector<float> ref(pairs.size());
  const auto tr = Clock::now();
  nav::VisibilityGraph exact(p.space, p.geodesic->config().max_snap_distance);
  for (size_t i = 0; i < pairs.size(); ++i) ref[i] = exact.distance(pairs[i].first, pairs[i].second);
  c.reference_seconds = secondsSince(tr);
  for (size_t i = 0; i < pairs.size(); ++i) {
    if (!std::isfinite(geo[i]) || !std::isfinite(ref[i])) {
      ++c.unreachable;
      continue;
    }
    const float straight = (pairs[i].first - pairs[i].second).norm();
    if (geo[i] < straight - 1e-4f) ++c.below_straight;
    if (geo[i] < ref[i] - 1e-4f) ++c.below_exact;
    const double e = ref[i] > 1e-6f ? static_cast<double>(geo[i]) / ref[i] - 1.0 : 0.0;
    if (e > 0.01) ++c.over_1pct;
    c.sum += e;
    c.errors.push_back(e);
  }
  std::sort(c.errors.begin(), c.errors.end());
  return c;
}

/// Geodesic against the independent reference (a raster of the mesh slice,
/// nav/RasterReference.h) on the first --reference-queries pairs.
struct IndependentComparison {
  std::vector<double> signed_errors;          ///< geodesic / independent - 1, sorted
  std::vector<double> abs_errors;             ///< their magnitudes, sorted
  std::vector<double> stored_vs_independent;  ///< with --episodes, unsorted
  nlohmann::json worst = nlohmann::json::array();  ///< the largest |error| pairs, for a look
  int shorter = 0, disagree = 0, not_flat = 0;
  double seconds = 0.0;
};

IndependentComparison compareWithIndependent(const BenchOptions& o, const Prepared& p, const QueryPairs& q,
                                             const std::vector<float>& geo) {
  IndependentComparison c;
  const Pairs& pairs = q.pairs;
  const auto ti = Clock::now();
  // One raster per floor height (in mm), built on first use.
  std::map<long, std::unique_ptr<nav::RasterReference>> rasters;
  std::vector<std::pair<double, nlohmann::json>> cases;
  const size_t n_ref = std::min<size_t>(pairs.size(), static_cast<size_t>(std::max(0, o.reference_queries)));
  for (size_t i = 0; i < n_ref; ++i) {
    // The reference slices one flat floor: pairs on ramps, stairs or uneven
    // furniture tops (cell regions) are left out and counted.
    const int island = p.space->islandOf(pairs[i].first);
    if (island < 0 || !p.space->regions()[p.space->regionOfIsland(island)].exact) {
      ++c.not_flat;
      continue;
    }
    const float floor_y = p.space->floorHeight(pairs[i].first);
    auto& raster = rasters[std::lround(floor_y * 1000.0f)];
    if (!raster)
      raster = std::make_unique<nav::RasterReference>(p.scene, p.space->config().agent, floor_y, o.reference_resolution);
    const float r = raster->distance(pairs[i].first, pairs[i].second,
                                     p.geodesic->path(pairs[i].first, pairs[i].second).points);
    auto pair_json = [&](double e) {
      return nlohmann::json{{"from", point(pairs[i].first)}, {"to", point(pairs[i].second)},
                            {"geodesic", std::isfinite(geo[i]) ? nlohmann::json(geo[i]) : nlohmann::json(nullptr)},
                            {"independent", std::isfinite(r) ? nlohmann::json(r) : nlohmann::json(nullptr)},
                            {"error", e}};
    };
    if (std::isfinite(r) != std::isfinite(geo[i])) {
      ++c.disagree;
      cases.push_back({1e9, pair_json(std::numeric_limits<double>::quiet_NaN())});
      continue;
    }
    if (!std::isfinite(r) || r < 1e-6f) continue;
    const double e = static_cast<double>(geo[i]) / r - 1.0;
    cases.push_back({std::fabs(e), pair_json(e)});
    if (e < -0.005) ++c.shorter;
    c.signed_errors.push_back(e);
    if (!q.stored.empty()) c.stored_vs_independent.push_back(static_cast<double>(q.stored[i]) / r - 1.0);
    std::fprintf(stderr, "bench geodesic: independent reference %zu/%zu\r", i + 1, n_ref);
  }
  if (n_ref) std::fprintf(stderr, "\n");
  c.seconds = secondsSince(ti);
  std::sort(cases.begin(), cases.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  for (size_t k = 0; k < cases.size() && k < 5; ++k) c.worst.push_back(cases[k].second);
  for (double e : c.signed_errors) c.abs_errors.push_back(std::fabs(e));
  std::sort(c.signed_errors.begin(), c.signed_errors.end());
  std::sort(c.abs_errors.begin(), c.abs_errors.end());
  return c;
}

void addExactFigures(nlohmann::json& j, const ExactComparison& c) {
  const std::vector<double>& errors = c.errors;
  j["error_vs_exact_median"] = quantile(errors, 0.5);
  j["error_vs_exact_p99"] = quantile(errors, 0.99);
  j["error_vs_exact_max"] = errors.empty() ? 0.0 : errors.back();
  j["error_vs_exact_mean"] = errors.empty() ? 0.0 : c.sum / static_cast<double>(errors.size());
  j["fraction_over_1pct"] = errors.empty() ? 0.0 : static_cast<double>(c.over_1pct) / static_cast<double>(errors.size());
  j["shorter_than_straight_line"] = c.below_straight;
  j["shorter_than_exact"] = c.below_exact;
  j["unreachable"] = c.unreachable;
}

void addIndependentFigures(nlohmann::json& j, const BenchOptions& o, const IndependentComparison& c) {
  j["independent_queries"] = c.signed_errors.size();
  j["independent_resolution"] = o.reference_resolution;
  j["independent_seconds"] = c.seconds;
  j["error_vs_independent_median"] = quantile(c.abs_errors, 0.5);
  j["error_vs_independent_p99"] = quantile(c.abs_errors, 0.99);
  j["error_vs_independent_signed_min"] = c.signed_errors.empty() ? 0.0 : c.signed_errors.front();
  j["error_vs_independent_signed_max"] = c.signed_errors.empty() ? 0.0 : c.signed_errors.back();
  j["shorter_than_independent_by_0.5pct"] = c.shorter;
  j["reachability_disagrees_with_independent"] = c.disagree;
  j["independent_worst"] = c.worst;
  j["independent_skipped_not_flat"] = c.not_flat;
}

/// With --episodes: how the dataset's stored length_shortest compares (signed: + = longer).
void addStoredFigures(nlohmann::json& j, const BenchOptions& o, const std::vector<float>& stored,
                      const std::vector<float>& geo, std::vector<double> stored_vs_independent) {
  std::vector<double> change;
  for (size_t i = 0; i < stored.size(); ++i)
    if (std::isfinite(geo[i]) && geo[i] > 0) change.push_back(static_cast<double>(stored[i]) / geo[i] - 1.0);
  std::sort(change.begin(), change.end());
  std::sort(stored_vs_independent.begin(), stored_vs_independent.end());
  j["episodes"] = o.episodes;
  j["stored_vs_geodesic_median"] = quantile(change, 0.5);
  j["stored_vs_geodesic_p95"] = quantile(change, 0.95);
  j["stored_vs_geodesic_max"] = change.empty() ? 0.0 : change.back();
  j["stored_vs_independent_median"] = quantile(stored_vs_independent, 0.5);
  j["stored_vs_independent_p95"] = quantile(stored_vs_independent, 0.95);
  j["stored_vs_independent_p99"] = quantile(stored_vs_independent, 0.99);
  j["stored_vs_independent_max"] = stored_vs_independent.empty() ? 0.0 : stored_vs_independent.back();
}

void runBenchGeodesic(const BenchOptions& o) {
  if (o.queries < 1) fail("--queries: must be at least 1, got {}", o.queries);
  const Prepared p = prepare(o.scene);
  const double prepare_seconds = p.navigable_seconds + p.geodesic->prepareSeconds();
  std::fprintf(stderr, "bench geodesic: %s prepared in %.2f s (navigable %.2f s, roadmap %.2f s, %zu milestones)\n",
               o.scene.scene.c_str(), prepare_seconds, p.navigable_seconds, p.geodesic->prepareSeconds(),
               p.geodesic->roadmapVertices());
  const QueryPairs q = queryPairs(o, p);
  double query_seconds = 0.0;
  const std::vector<float> geo = timedQueries(p, q.pairs, query_seconds);
  const ExactComparison exact = compareWithExact(p, q.pairs, geo);
  const IndependentComparison independent = compareWithIndependent(o, p, q, geo);

  const double n = static_cast<double>(q.pairs.size());
  nlohmann::json j;
  j["scene"] = o.scene.scene;
  j["triangles"] = p.scene.triangleCount();
  j["resolution"] = o.scene.resolution;
  j["levels"] = p.space->levels().size();
  j["islands"] = p.space->islands().size();
  j["navigable_area_m2"] = p.space->navigableArea();
  j["roadmap_vertices"] = p.geodesic->roadmapVertices();
  j["roadmap_edges"] = p.geodesic->roadmapEdges();
  j["prepare_seconds"] = prepare_seconds;
  j["navigable_seconds"] = p.navigable_seconds;
  j["roadmap_seconds"] = p.geodesic->prepareSeconds();
  j["queries"] = q.pairs.size();
  j["queries_per_second"] = n / query_seconds;
  j["ms_per_query"] = 1e3 * query_seconds / n;
  j["reference_ms_per_query"] = 1e3 * exact.reference_seconds / n;
  addExactFigures(j, exact);
  addIndependentFigures(j, o, independent);
  if (!q.stored.empty()) addStoredFigures(j, o, q.stored, geo, independent.stored_vs_independent);
  if (o.json) {
    std::cout << j.dump() << "\n";
  } else {
    std::cout << j.dump(2) << "\n";
  }
}

}  // namespace

void registerGeodesicCommand(CLI::App& app) {
  auto opts = std::make_shared<GeodesicOptions>();
  CLI::App* cmd = app.add_subcommand("geodesic", "shortest walking distance between two points (+ path with --json)");
  addSceneOptions(cmd, opts->scene);
  cmd->add_option("--from", opts->from, "start, meters: X,Y,Z (feet on the floor)")->required();
  cmd->add_option("--to", opts->to, "goal, meters: X,Y,Z")->required();
  cmd->add_flag("--json", opts->json, "print JSON with the path");
  cmd->callback([opts] { runGeodesic(*opts); });
}

void registerBenchGeodesicCommand(CLI::App& bench) {
  auto opts = std::make_shared<BenchOptions>();
  CLI::App* cmd = bench.add_subcommand("geodesic", "geodesic preparation time, queries/s and error vs the exact and independent references");
  addSceneOptions(cmd, opts->scene);
  cmd->add_option("--queries", opts->queries, "number of random query pairs")->capture_default_str();
  cmd->add_option("--seed", opts->seed, "seed of the query pairs")->capture_default_str();
  cmd->add_option("--min-island-radius", opts->min_island_radius, "only islands at least this big, meters")
      ->capture_default_str();
  cmd->add_option("--reference-queries", opts->reference_queries,
                  "pairs also checked against the independent raster reference (~0.1 s each at 5 mm)")
      ->capture_default_str();
  cmd->add_option("--episodes", opts->episodes,
                  "take the pairs from this dataset's episodes in the scene and compare their length_shortest");
  cmd->add_option("--reference-resolution", opts->reference_resolution, "raster reference pixel size, meters")
      ->capture_default_str();
  cmd->add_flag("--json", opts->json, "print one JSON line");
  cmd->callback([opts] { runBenchGeodesic(*opts); });
}

}  // namespace navbench::app
