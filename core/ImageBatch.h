#pragma once
// Images handed to a network in batches, and where trainers get them: the
// small dataset interface between a data source (demos/ renders a
// demonstration set's frames) and what learns from it (learn/), so neither
// knows the other.
#include <cstddef>
#include <memory>
#include <random>
#include <vector>

namespace navbench {

/// Frames of some samples, channels first: rgbd is count x 4 x H x W floats,
/// RGB in [0, 1] then depth in meters (0 where nothing is hit).
struct ImageBatch {
  int width = 0, height = 0;
  std::vector<size_t> samples;  ///< sample indices, in batch order
  std::vector<float> rgbd;
  size_t count() const { return samples.size(); }
};

/// Hands out a planned list of batches in order.
class BatchStream {
 public:
  virtual ~BatchStream() = default;
  /// The next batch into `out` (its buffers reused); false after the last.
  /// Throws what producing it threw (e.g. no EGL context).
  virtual bool next(ImageBatch& out) = 0;
};

/// A dataset of `size()` samples whose images are made on demand.
class BatchSource {
 public:
  virtual ~BatchSource() = default;
  virtual size_t size() const = 0;
  /// Starts producing `batches` (lists of sample indices) at width x height
  /// on `workers` threads (>= 1); the stream must not outlive the source.
  virtual std::unique_ptr<BatchStream> stream(std::vector<std::vector<size_t>> batches, int width, int height,
                                              int workers) const = 0;
};

/// 0 .. n-1, shuffled by `rng` when given (Fisher-Yates on uniformIndex:
/// the same order on every platform).
std::vector<size_t> sampleOrder(size_t n, std::mt19937_64* rng = nullptr);
/// `order` cut into batches of `batch` (>= 1; the last may be shorter).
std::vector<std::vector<size_t>> splitBatches(const std::vector<size_t>& order, size_t batch);

}  // namespace navbench
