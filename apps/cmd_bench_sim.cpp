// `navbench bench sim --scene FILE [--up y|z] [--width W --height H] [--steps N]
//  [--threads K] [--per-thread B [--own-renderers]] [--seed S] [--json]`: full
// simulator steps per second (collision + RGB-D render + readback), K threads
// sharing one Scene and one CollisionWorld, each stepping B simulators in
// turn (an evaluator's batch; they share one renderer unless
// --own-renderers), each driven by a seeded random walk.
#include "apps/Commands.h"
#include "core/ThreadBudget.h"
#include "scenes/MeshLoader.h"
#include "sim/CollisionWorld.h"
#include "core/Error.h"
#include "sim/Simulator.h"

#include <nlohmann/json.hpp>
#include <sys/resource.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <memory>
#include <mutex>
#include <random>
#include <string>
#include <thread>
#include <vector>

namespace navbench::app {

namespace {

using Clock = std::chrono::steady_clock;

struct BenchSimOptions {
  std::string scene;
  std::string up = "y";
  int width = 640;
  int height = 480;
  int steps = 2000;
  int threads = 1;
  int per_thread = 1;          ///< simulators a thread steps in turn
  bool own_renderers = false;  ///< each of them with its own renderer (EGL context)
  uint64_t seed = 1;
  bool json = false;
};

constexpr int kWarmupSteps = 20;

/// Uniform in [0, 1) from the engine's raw 64 bits (same on every platform).
double unit(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

/// A free, open place to start: candidates on a grid over the scene's
/// footprint at several heights, settled on the floor below; the one with the
/// most free space around it (mean ray length in 8 directions) wins.
sim::Pose findStart(const sim::Scene& scene, const sim::CollisionWorld& world) {
  const sim::Aabb box = scene.bounds();
  const float cell = std::max(0.5f, std::max(box.size().x(), box.size().z()) / 24.0f);
  sim::Pose best;
  float best_space = -1.0f;
  for (float y = box.min.y() + 2.0f; y <= box.max.y() + 1e-3f; y += 2.0f) {
    for (float x = box.min.x() + cell * 0.5f; x < box.max.x(); x += cell) {
      for (float z = box.min.z() + cell * 0.5f; z < box.max.z(); z += cell) {
        const auto floor = world.floorBelow(Eigen::Vector3f(x, y, z), 2.5f);
        if (!floor) continue;
        const Eigen::Vector3f feet(x, *floor, z);
        if (!world.isFree(feet)) continue;
        float space = 0.0f;
        for (int k = 0; k < 8; ++k) {
          const float a = static_cast<float>(k) * sim::kPi / 4.0f;
          const Eigen::Vector3f dir(std::cos(a), 0.0f, std::sin(a));
          space += std::min(world.raycast(feet + Eigen::Vector3f(0, 1.0f, 0), dir, 10.0f), 10.0f);
        }
        if (space > best_space) {
          best_space = space;
          best.position = feet;
        }
      }
    }
  }
  if (best_space < 0.0f) fail("{}: found no free place for the agent to stand", scene.source);
  return best;
}

/// Per-thread figures.
struct WorkerResult {
  double render_ms_sum = 0.0;
  double triangles_sum = 0.0;
  size_t collisions = 0;
  std::vector<std::pair<Eigen::Vector3f, Eigen::Vector3f>> moves;  // (feet, displacement)
  std::string backend;
  std::string error;
};

/// Mostly forward; after a collision turn one way for a few steps.
class RandomWalk {
 public:
  explicit RandomWalk(uint64_t seed) : rng_(seed) {}
  sim::Action next(bool collided) {
    if (collided && turning_ == 0) {
      turning_ = 2 + static_cast<int>(unit(rng_) * 6.0);  // 30-105 degrees
      turn_ = unit(rng_) < 0.5 ? sim::Action::TurnLeft : sim::Action::TurnRight;
    }
    if (turning_ > 0) {
      --turning_;
      return turn_;
    }
    const double u = unit(rng_);
    if (u < 0.8) return sim::Action::MoveForward;
    return u < 0.9 ? sim::Action::TurnLeft : sim::Action::TurnRight;
  }

 private:
  std::mt19937_64 rng_;
  int turning_ = 0;
  sim::Action turn_ = sim::Action::TurnLeft;
};

double peakRssMb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
}

/// Holds every walker at the start until all K simulators exist and are
/// warm, so the timed steps of all threads overlap.
class StartBarrier {
 public:
  void arriveAndWait() {
    std::unique_lock<std::mutex> lock(mutex_);
    ++ready_;
    cv_.notify_all();
    cv_.wait(lock, [&] { return go_; });
  }
  void releaseWhenAllArrived(int k) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      cv_.wait(lock, [&] { return ready_ == k; });
      go_ = true;
    }
    cv_.notify_all();
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  int ready_ = 0;
  bool go_ = false;
};

/// What the K walkers share: one scene, one collision world, the start.
struct SimBench {
  explicit SimBench(const BenchSimOptions& options) : o(options) {}
  const BenchSimOptions& o;
  std::shared_ptr<const sim::Scene> scene;
  std::shared_ptr<const sim::CollisionWorld> world;
  sim::Pose start;
  sim::SimulatorConfig config;
  StartBarrier barrier;
  std::atomic<long> done{0};  ///< timed steps so far, all threads
};

/// Thread t's walk: its B simulators (walk seeds seed + t B + i), warm-up
/// steps, the barrier, then o.steps timed steps, simulator after simulator.
/// A simulator that cannot be made still reaches the barrier (with r.error
/// set) so the others are not left waiting.
void walkOnThread(SimBench& b, int t, WorkerResult& r) {
  r.moves.reserve(static_cast<size_t>(b.o.steps));
  const size_t batch = static_cast<size_t>(b.o.per_thread);
  std::vector<std::unique_ptr<sim::Simulator>> sims;
  try {
    for (size_t i = 0; i < batch; ++i)
      sims.push_back(std::make_unique<sim::Simulator>(
          b.scene, b.world, b.config, i > 0 && !b.o.own_renderers ? sims[0]->sharedRenderer() : nullptr));
    r.backend = sims[0]->renderer()->backendInfo();
  } catch (const std::exception& e) {
    r.error = e.what();
  }
  const bool ready = r.error.empty();
  std::vector<RandomWalk> walks;
  std::vector<char> hit(batch, 0);
  for (size_t i = 0; i < batch; ++i) walks.emplace_back(b.o.seed + static_cast<uint64_t>(t) * batch + i);
  if (ready) {
    for (size_t i = 0; i < batch; ++i) {
      sims[i]->reset(b.start);
      for (int w = 0; w < kWarmupSteps; ++w) hit[i] = sims[i]->step(walks[i].next(hit[i])).collided;
    }
  }
  b.barrier.arriveAndWait();
  if (!ready) return;
  for (int i = 0; i < b.o.steps; ++i) {
    const size_t s = static_cast<size_t>(i) % batch;
    sim::Simulator* simulator = sims[s].get();
    const sim::Action a = walks[s].next(hit[s]);
    if (a == sim::Action::MoveForward) {
      // Kept for the collision replay, which times collision on its own.
      const sim::Pose& p = simulator->pose();
      r.moves.emplace_back(p.position, p.forward() * b.config.forward_step);
    }
    const sim::Observation& obs = simulator->step(a);
    const bool collided = obs.collided;
    hit[s] = collided;
    r.collisions += collided ? 1 : 0;
    const sim::RenderStats& stats = simulator->renderer()->lastStats();
    r.render_ms_sum += stats.render_ms;
    r.triangles_sum += static_cast<double>(stats.triangles_drawn);
    b.done.fetch_add(1, std::memory_order_relaxed);
  }
}

/// Waits for the walk to finish (or a thread to fail), with progress on
/// stderr for runs longer than a second or so.
void reportUntilDone(const SimBench& b, const std::vector<WorkerResult>& results, long total, Clock::time_point t0) {
  auto last_report = t0;
  while (b.done.load() < total) {
    bool failed = false;
    for (const auto& r : results) failed = failed || !r.error.empty();
    if (failed) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    const auto now = Clock::now();
    if (now - last_report > std::chrono::seconds(1)) {
      last_report = now;
      const double s = std::chrono::duration<double>(now - t0).count();
      const double rate = static_cast<double>(b.done.load()) / s;
      std::fprintf(stderr, "bench sim: %ld/%ld steps, %.0f steps/s, ETA %.0f s\n", b.done.load(), total, rate,
                   static_cast<double>(total - b.done.load()) / std::max(rate, 1e-9));
    }
  }
}

/// Collision cost per move, microseconds, timed apart from the walk by
/// replaying its forward moves.
double replayCollisionUs(const sim::CollisionWorld& world, const std::vector<WorkerResult>& results) {
  size_t move_count = 0;
  const auto c0 = Clock::now();
  for (const auto& r : results) {
    for (const auto& [feet, displacement] : r.moves) {
      world.move(feet, displacement);
      ++move_count;
    }
  }
  return move_count == 0 ? 0.0
                         : std::chrono::duration<double, std::micro>(Clock::now() - c0).count() / move_count;
}

/// The printed figures: rates of the timed walk, per-step means over all threads.
nlohmann::json simFigures(const SimBench& b, const std::vector<WorkerResult>& results, double seconds,
                          double collision_us) {
  const BenchSimOptions& o = b.o;
  const int k = o.threads;
  const long total = static_cast<long>(o.steps) * k;
  double render_ms = 0.0, triangles_drawn = 0.0;
  size_t collisions = 0;
  for (const auto& r : results) {
    render_ms += r.render_ms_sum;
    triangles_drawn += r.triangles_sum;
    collisions += r.collisions;
  }
  render_ms /= static_cast<double>(total);
  triangles_drawn /= static_cast<double>(total);
  const char* lp = std::getenv("LP_NUM_THREADS");
  return {{"scene", o.scene},
          {"steps", total},
          {"threads", k},
          {"per_thread", o.per_thread},
          {"own_renderers", o.own_renderers},
          {"width", o.width},
          {"height", o.height},
          {"seconds", seconds},
          {"steps_per_second", static_cast<double>(total) / seconds},
          {"steps_per_second_per_thread", static_cast<double>(total) / seconds / k},
          {"render_ms", render_ms},
          {"collision_us", collision_us},
          {"collisions", collisions},
          {"triangles", b.scene->triangleCount()},
          {"triangles_drawn", triangles_drawn},
          {"peak_rss_mb", peakRssMb()},
          {"backend", results[0].backend},
          {"lp_num_threads", lp ? lp : ""},
          {"seed", o.seed}};
}

void runBenchSim(const BenchSimOptions& o) {
  if (o.width <= 0 || o.height <= 0) fail("--width/--height {}x{} must be positive", o.width, o.height);
  if (o.steps <= 0) fail("--steps {} must be positive", o.steps);
  if (o.threads <= 0 || o.threads > 256) fail("--threads {} must be in 1..256", o.threads);
  if (o.per_thread <= 0 || o.per_thread > 64) fail("--per-thread {} must be in 1..64", o.per_thread);

  SimBench b(o);
  b.scene = std::make_shared<const sim::Scene>(scenes::loadScene(o.scene, scenes::parseUpAxis(o.up)));
  b.world = std::make_shared<const sim::CollisionWorld>(*b.scene);
  b.start = findStart(*b.scene, *b.world);
  b.config.camera.width = o.width;
  b.config.camera.height = o.height;
  sim::Renderer::planThreads(planThreadBudget(o.threads, 0).per_worker, b.config.camera);

  const int k = o.threads;
  std::vector<WorkerResult> results(static_cast<size_t>(k));
  // Not parallelFor: the start barrier needs all K simulators running at
  // once, one per thread, which a shared work queue does not promise.
  std::vector<std::thread> threads;
  for (int t = 0; t < k; ++t)
    threads.emplace_back(walkOnThread, std::ref(b), t, std::ref(results[static_cast<size_t>(t)]));
  b.barrier.releaseWhenAllArrived(k);
  const auto t0 = Clock::now();
  reportUntilDone(b, results, static_cast<long>(o.steps) * k, t0);
  for (auto& th : threads) th.join();
  const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  for (const auto& r : results) {
    if (!r.error.empty()) fail("bench sim: cannot create a simulator: {}", r.error);
  }

  const nlohmann::json j = simFigures(b, results, seconds, replayCollisionUs(*b.world, results));
  if (o.json) {
    std::printf("%s\n", j.dump().c_str());
  } else {
    std::printf("%s\n", j.dump(2).c_str());
  }
}

}  // namespace

void registerBenchSimCommand(CLI::App& bench) {
  auto opts = std::make_shared<BenchSimOptions>();
  CLI::App* cmd = bench.add_subcommand(
      "sim", "simulator steps/s (collision + RGB-D render + readback) on a random walk");
  cmd->add_option("--scene", opts->scene, "mesh file (.glb, .gltf, .obj, .ply)")->required();
  cmd->add_option("--up", opts->up, "up axis of the file: y or z")->capture_default_str();
  cmd->add_option("--width", opts->width, "image width in pixels")->capture_default_str();
  cmd->add_option("--height", opts->height, "image height in pixels")->capture_default_str();
  cmd->add_option("--steps", opts->steps, "timed steps per thread")->capture_default_str();
  cmd->add_option("--threads", opts->threads, "threads, each stepping its own simulators")->capture_default_str();
  cmd->add_option("--per-thread", opts->per_thread, "simulators a thread steps in turn (an evaluator's batch)")
      ->capture_default_str();
  cmd->add_flag("--own-renderers", opts->own_renderers,
                "each of a thread's simulators with its own renderer (default: one shared, as the evaluator does)");
  cmd->add_option("--seed", opts->seed, "random walk seed (simulator i of thread t uses seed + t B + i)")
      ->capture_default_str();
  cmd->add_flag("--json", opts->json, "print one JSON object on one line");
  cmd->callback([opts] { runBenchSim(*opts); });
}

}  // namespace navbench::app
