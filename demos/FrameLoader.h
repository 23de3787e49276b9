#pragma once
// What a trainer reads from a demonstration set: every decision's frame,
// re-rendered from its pose at the requested size (frames are not stored),
// with the click and actions it led to.
//  - DemoFrames: the decisions of a set, in file order, and the scenes they
//    were made in (checked against the trajectories' scene hashes).
//  - FramePrefetcher: renders a list of batches ahead of the consumer on
//    `workers` threads, each with its own renderers, and hands them out in
//    order, so a trainer's step and the next batch's rendering overlap.
// No torch here: batches are plain float buffers (core/ImageBatch.h) a
// trainer wraps without a copy; DemoFrames is the BatchSource learn/'s
// Trainer reads, so learn/ never sees demonstrations.
#include "core/ImageBatch.h"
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

class DemoFrames final : public BatchSource {
 public:
  /// `scenes` by scene id; every trajectory's scene must be there with the
  /// same hash, else navbench::Error naming the trajectory's scene.
  DemoFrames(std::vector<Trajectory> trajectories, std::map<std::string, FrameScene> scenes,
             float camera_height = 1.25f);

  /// Reads a complete set (demoFiles(dir)).
  static std::vector<Trajectory> readSet(const std::string& dir);

  size_t size() const override { return index_.size(); }
  /// A FramePrefetcher of `batches` (BatchSource's interface).
  std::unique_ptr<BatchStream> stream(std::vector<std::vector<size_t>> batches, int width, int height,
                                      int workers) const override;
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

/// Frames of some decisions (samples are decision indices).
using FrameBatch = ImageBatch;

/// The goal of every trajectory of `data` (shortest-path sets) as a
/// one-decision trajectory, in trajectory order: its frame is rendered at the
/// goal pose, as the evaluator renders goal images. Throws navbench::Error
/// naming a trajectory without a goal.
DemoFrames goalFrames(const DemoFrames& data);

/// Homes held out of training (for held-out figures): of the set's scene ids
/// in sorted order, every `every`-th (index % every == every - 1; every >= 2,
/// else navbench::Error). These are train homes: test homes are never seen.
std::vector<std::string> heldOutHomes(const std::vector<Trajectory>& trajectories, int every = 10);

class FramePrefetcher final : public BatchStream {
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
  bool next(FrameBatch& out) override;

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
