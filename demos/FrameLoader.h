#pragma once
// What a trainer reads from a demonstration set: every decision's frame,
// re-rendered from its pose at the requested size (frames are not stored),
// with the click and actions it led to.
//  - DemoFrames: the decisions of a set, in file order, and the scenes they
//    were made in (checked against the trajectories' scene hashes).
//  - FramePrefetcher: renders a list of batches ahead of the consumer on
//    `workers` threads, each with its own renderers, and hands them out in
//    order, so a trainer's step and the next batch's rendering overlap.
// No torch here: batches are plain float buffers a trainer wraps without a
// copy (learn/).
#include "demos/Trajectory.h"
#include "sim/Scene.h"

#include <condition_variable>
#include <cstddef>
#include <exception>
#include <map>
#include <memory>
#include <mutex>
#include <random>
#include <string>
#include <thread>
#include <vector>

namespace navbench::demos {

/// One home of a set, loaded by the caller.
struct FrameScene {
  std::string hash;  ///< FNV-1a 64 of the scene file (16 hex digits)
  std::shared_ptr<const sim::Scene> scene;
};

class DemoFrames {
 public:
  /// `scenes` by scene id; every trajectory's scene must be there with the
  /// same hash, else navbench::Error naming the trajectory's scene.
  DemoFrames(std::vector<Trajectory> trajectories, std::map<std::string, FrameScene> scenes,
             float camera_height = 1.25f);

  /// Reads a complete set (demoFiles(dir)).
  static std::vector<Trajectory> readSet(const std::string& dir);

  size_t size() const { return index_.size(); }
  const Decision& decision(size_t i) const;
  const Trajectory& trajectoryOf(size_t i) const;
  const std::vector<Trajectory>& trajectories() const { return trajectories_; }
  const std::map<std::string, FrameScene>& scenes() const { return scenes_; }
  float cameraHeight() const { return camera_height_; }

 private:
  std::vector<Trajectory> trajectories_;
  std::map<std::string, FrameScene> scenes_;
  std::vector<std::pair<uint32_t, uint32_t>> index_;  // (trajectory, decision)
  float camera_height_;
};

/// Frames of some decisions, channels first: rgbd is count x 4 x H x W floats,
/// RGB in [0, 1] then depth in meters (0 where nothing is hit).
struct FrameBatch {
  int width = 0, height = 0;
  std::vector<size_t> samples;  ///< decision indices, in batch order
  std::vector<float> rgbd;
  size_t count() const { return samples.size(); }
};

/// 0 .. n-1, shuffled by `rng` when given (our own Fisher-Yates on
/// uniformIndex: the same order on every platform).
std::vector<size_t> sampleOrder(size_t n, std::mt19937_64* rng = nullptr);
/// `order` cut into batches of `batch` (>= 1; the last may be shorter).
std::vector<std::vector<size_t>> splitBatches(const std::vector<size_t>& order, size_t batch);

class FramePrefetcher {
 public:
  /// Starts rendering `batches` (lists of decision indices) at width x
  /// height on `workers` threads (>= 1), at most `ahead` batches ahead of
  /// next(). Each worker keeps a renderer per scene it met (its own EGL
  /// context), so memory grows with workers x homes.
  FramePrefetcher(const DemoFrames& data, std::vector<std::vector<size_t>> batches, int width, int height,
                  int workers = 1, int ahead = 4);
  ~FramePrefetcher();
  FramePrefetcher(const FramePrefetcher&) = delete;
  FramePrefetcher& operator=(const FramePrefetcher&) = delete;

  /// The next batch in order into `out` (its buffers reused); false after
  /// the last. Rethrows a worker's error (e.g. no EGL context).
  bool next(FrameBatch& out);

 private:
  void work(int worker);

  const DemoFrames& data_;
  std::vector<std::vector<size_t>> batches_;
  int width_, height_, ahead_;
  std::vector<FrameBatch> ready_;   // slot b % ready_.size() holds batch b when done_[b]
  std::vector<char> done_;
  size_t consumed_ = 0;             // batches handed out
  size_t claimed_ = 0;              // batches handed to workers
  bool stop_ = false;
  std::exception_ptr error_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::vector<std::thread> threads_;
};

}  // namespace navbench::demos
