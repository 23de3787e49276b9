#include "demos/FrameLoader.h"

#include "core/Error.h"
#include "core/SeededRng.h"
#include "demos/DemoGenerator.h"
#include "sim/Renderer.h"

#include <algorithm>
#include <set>
#include <opencv2/core.hpp>

namespace navbench::demos {

DemoFrames::DemoFrames(std::vector<Trajectory> trajectories, std::map<std::string, FrameScene> scenes,
                       float camera_height)
    : trajectories_(std::move(trajectories)), scenes_(std::move(scenes)), camera_height_(camera_height) {
  for (size_t t = 0; t < trajectories_.size(); ++t) {
    const Trajectory& tr = trajectories_[t];
    const auto it = scenes_.find(tr.scene_id);
    if (it == scenes_.end() || !it->second.scene)
      fail("demonstration frames: trajectory {} was made in '{}', which is not among the scenes given", t,
           tr.scene_id);
    if (it->second.hash != tr.scene_hash)
      fail("demonstration frames: scene '{}' has hash {}, but trajectory {} was made in a scene with hash {} "
           "(a different or regenerated home)",
           tr.scene_id, it->second.hash, t, tr.scene_hash);
    for (size_t d = 0; d < tr.decisions.size(); ++d)
      index_.emplace_back(static_cast<uint32_t>(t), static_cast<uint32_t>(d));
  }
}

std::vector<Trajectory> DemoFrames::readSet(const std::string& dir) {
  std::vector<Trajectory> out;
  for (const std::string& f : demoFiles(dir)) out.push_back(readTrajectory(f));
  return out;
}

const Decision& DemoFrames::decision(size_t i) const {
  const auto [t, d] = index_.at(i);
  return trajectories_[t].decisions[d];
}

const Trajectory& DemoFrames::trajectoryOf(size_t i) const { return trajectories_[index_.at(i).first]; }

std::unique_ptr<BatchStream> DemoFrames::stream(std::vector<std::vector<size_t>> batches, int width, int height,
                                                int workers) const {
  return std::make_unique<FramePrefetcher>(*this, std::move(batches), width, height, workers);
}

std::vector<std::string> heldOutHomes(const std::vector<Trajectory>& trajectories, int every) {
  if (every < 2) fail("held-out homes: every must be at least 2, got {}", every);
  std::set<std::string> ids;
  for (const Trajectory& t : trajectories) ids.insert(t.scene_id);
  std::vector<std::string> out;
  int k = 0;
  for (const std::string& id : ids)
    if (k++ % every == every - 1) out.push_back(id);
  return out;
}

FramePrefetcher::FramePrefetcher(const DemoFrames& data, std::vector<std::vector<size_t>> batches, int width,
                                 int height, int workers, int ahead)
    : data_(data), batches_(std::move(batches)), width_(width), height_(height), ahead_(std::max(1, ahead)) {
  if (width <= 0 || height <= 0) fail("frame prefetcher: bad frame size {}x{}", width, height);
  for (const auto& b : batches_)
    for (size_t i : b)
      if (i >= data_.size()) fail("frame prefetcher: decision {} is out of range (the set has {})", i, data_.size());
  ready_.resize(static_cast<size_t>(ahead_));
  done_.assign(batches_.size(), 0);
  const int n = std::max(1, std::min<int>(workers, static_cast<int>(std::max<size_t>(batches_.size(), 1))));
  for (int w = 0; w < n; ++w) threads_.emplace_back([this, w] { work(w); });
}

FramePrefetcher::~FramePrefetcher() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  cv_.notify_all();
  for (std::thread& t : threads_) t.join();
}

bool FramePrefetcher::next(FrameBatch& out) {
  std::unique_lock<std::mutex> lock(mutex_);
  if (consumed_ >= batches_.size()) return false;
  cv_.wait(lock, [&] { return done_[consumed_] || error_; });
  if (error_) std::rethrow_exception(error_);
  std::swap(out, ready_[consumed_ % ready_.size()]);
  ++consumed_;
  lock.unlock();
  cv_.notify_all();
  return true;
}

void FramePrefetcher::work(int /*worker*/) {
  try {
    sim::CameraSpec camera;
    camera.width = width_;
    camera.height = height_;
    std::map<std::string, std::unique_ptr<sim::Renderer>> renderers;  // this thread's contexts
    cv::Mat rgb, depth;
    const size_t plane = static_cast<size_t>(width_) * static_cast<size_t>(height_);
    for (;;) {
      size_t b;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        cv_.wait(lock, [&] {
          return stop_ || error_ || claimed_ >= batches_.size() || claimed_ < consumed_ + ready_.size();
        });
        if (stop_ || error_ || claimed_ >= batches_.size()) return;
        b = claimed_++;
      }
      // Slot b % ahead was handed out (batch b - ahead consumed): only this
      // worker touches it until done_[b] is set.
      FrameBatch& batch = ready_[b % ready_.size()];
      batch.width = width_;
      batch.height = height_;
      batch.samples = batches_[b];
      batch.rgbd.resize(batch.samples.size() * 4 * plane);
      for (size_t k = 0; k < batch.samples.size(); ++k) {
        const size_t i = batch.samples[k];
        const Trajectory& t = data_.trajectoryOf(i);
        std::unique_ptr<sim::Renderer>& r = renderers[t.scene_id];
        if (!r) r = std::make_unique<sim::Renderer>(*data_.scenes().at(t.scene_id).scene, camera);
        const sim::Pose& pose = data_.decision(i).pose;
        r->render(pose.position + Eigen::Vector3f(0.0f, data_.cameraHeight(), 0.0f), pose.yaw, &rgb, &depth);
        float* dst = batch.rgbd.data() + k * 4 * plane;
        for (int y = 0; y < height_; ++y) {
          const cv::Vec3b* src = rgb.ptr<cv::Vec3b>(y);
          const float* dep = depth.ptr<float>(y);
          const size_t row = static_cast<size_t>(y) * static_cast<size_t>(width_);
          for (int x = 0; x < width_; ++x) {
            for (int c = 0; c < 3; ++c) dst[c * plane + row + x] = src[x][c] / 255.0f;
            dst[3 * plane + row + x] = dep[x];
          }
        }
      }
      {
        std::lock_guard<std::mutex> lock(mutex_);
        done_[b] = 1;
      }
      cv_.notify_all();
    }
  } catch (...) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!error_) error_ = std::current_exception();
    }
    cv_.notify_all();
  }
}

DemoFrames goalFrames(const DemoFrames& data) {
  std::vector<Trajectory> goals;
  for (size_t k = 0; k < data.trajectories().size(); ++k) {
    const Trajectory& t = data.trajectories()[k];
    if (!t.goal) fail("trajectory {} ('{}') has no goal: not a shortest-path set", k, t.scene_id);
    Trajectory g;
    g.scene_id = t.scene_id;
    g.scene_hash = t.scene_hash;
    Decision d;
    d.pose = t.goal->pose;
    g.decisions.push_back(d);
    goals.push_back(std::move(g));
  }
  return DemoFrames(std::move(goals), data.scenes(), data.cameraHeight());
}

}  // namespace navbench::demos
