#pragma once
// Small builders shared by the metrics tests: records with chosen outcomes and
// a scratch directory removed at the end of the test.
#include "metrics/EpisodeResult.h"

#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <string>
#include <unistd.h>

namespace navbench::testing {

/// A scored record: success iff `spl` > 0 or `success`; termination follows.
inline metrics::EpisodeResult record(const std::string& agent, metrics::PathType p,
                                     metrics::Difficulty d, const std::string& id,
                                     bool success, double spl) {
  metrics::EpisodeResult r;
  r.agent = agent;
  r.path_type = p;
  r.difficulty = d;
  r.scene_id = "home_00";
  r.episode_id = id;
  r.success = success;
  r.spl = spl;
  r.stop_called = success;
  r.termination = success ? metrics::Termination::Success : metrics::Termination::Timeout;
  r.length_shortest = 2.5;
  r.path_length = success ? 2.5 / (spl > 0 ? spl : 1.0) : 7.0;
  r.final_distance_to_goal = success ? 0.4 : 3.0;
  r.final_geodesic_to_goal = success ? 0.5 : 4.0;
  r.steps = success ? 20 : 500;
  r.collisions = 3;
  r.wall_seconds = 0.25;
  return r;
}

/// A fresh directory under the system temp dir, deleted on destruction.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& tag) {
    static std::atomic<int> counter{0};
    path_ = std::filesystem::temp_directory_path() /
            ("navbench_" + tag + "_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace navbench::testing
