// The frames a trainer is served: every batch in order, each frame equal to
// the renderer's own image at the decision's pose, for any worker count;
// scenes checked against the set's hashes; bad requests named.
#include "core/Error.h"
#include "core/Hash.h"
#include "demos/FrameLoader.h"
#include "scenes/MeshLoader.h"
#include "sim/Renderer.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace navbench::demos {
namespace {

namespace fs = std::filesystem;

const fs::path kData = NAVBENCH_DEMOS_DATA;

std::string hashOf(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return fmt::format("{:016x}", fnv1a(s.str()));
}

std::map<std::string, FrameScene> quickScenes() {
  std::map<std::string, FrameScene> out;
  for (const char* id : {"train_000.glb", "train_001.glb", "train_002.glb"}) {
    const fs::path f = kData / "homes" / id;
    out[id] = {hashOf(f), std::make_shared<const sim::Scene>(scenes::loadScene(f.string()))};
  }
  return out;
}

TEST(FrameLoader, BatchesComeInOrderAndEqualTheRenderersFrames) {
  const DemoFrames data(DemoFrames::readSet((kData / "quick").string()), quickScenes());
  ASSERT_EQ(data.trajectories().size(), 6u);
  ASSERT_GT(data.size(), 300u);
  // Decisions from every trajectory, out of order, in uneven batches.
  std::vector<std::vector<size_t>> batches;
  for (size_t b = 0; b < 9; ++b) {
    batches.emplace_back();
    for (size_t k = 0; k <= b % 4; ++k) batches.back().push_back((b * 97 + k * 211) % data.size());
  }
  const int w = 32, h = 24;
  sim::CameraSpec camera;
  camera.width = w;
  camera.height = h;
  std::map<std::string, std::unique_ptr<sim::Renderer>> direct;
  for (int workers : {1, 3}) {
    FramePrefetcher loader(data, batches, w, h, workers, 2);
    FrameBatch batch;
    size_t got = 0;
    while (loader.next(batch)) {
      ASSERT_LT(got, batches.size());
      EXPECT_EQ(batch.samples, batches[got]);
      ASSERT_EQ(batch.rgbd.size(), batch.count() * 4 * w * h);
      for (size_t k = 0; k < batch.count(); ++k) {
        const size_t i = batch.samples[k];
        const std::string& id = data.trajectoryOf(i).scene_id;
        if (!direct[id]) direct[id] = std::make_unique<sim::Renderer>(*data.scenes().at(id).scene, camera);
        cv::Mat rgb, depth;
        const sim::Pose& p = data.decision(i).pose;
        direct[id]->render(p.position + Eigen::Vector3f(0, 1.25f, 0), p.yaw, &rgb, &depth);
        const float* f = batch.rgbd.data() + k * 4 * w * h;
        int differing = 0;
        for (int y = 0; y < h; ++y)
          for (int x = 0; x < w; ++x) {
            const size_t at = static_cast<size_t>(y * w + x);
            differing += f[3 * w * h + at] != depth.at<float>(y, x);
            for (int c = 0; c < 3; ++c) differing += f[c * w * h + at] != rgb.at<cv::Vec3b>(y, x)[c] / 255.0f;
          }
        EXPECT_EQ(differing, 0) << "decision " << i << " with " << workers << " workers";
        // Depth is metres: a frame of a home sees something within 10 m.
        float nearest = 1e9f;
        for (size_t a = 0; a < static_cast<size_t>(w * h); ++a)
          if (f[3 * w * h + a] > 0) nearest = std::min(nearest, f[3 * w * h + a]);
        EXPECT_LT(nearest, 10.0f);
      }
      ++got;
    }
    EXPECT_EQ(got, batches.size());
    EXPECT_FALSE(loader.next(batch));
  }
}

TEST(FrameLoader, StoppingEarlyJoinsTheWorkers) {
  const DemoFrames data(DemoFrames::readSet((kData / "quick").string()), quickScenes());
  std::vector<std::vector<size_t>> batches(50, std::vector<size_t>{0, 1, 2, 3});
  FramePrefetcher loader(data, batches, 16, 12, 2, 3);
  FrameBatch batch;
  ASSERT_TRUE(loader.next(batch));
  EXPECT_EQ(batch.count(), 4u);
}  // the destructor must not wait for the 49 batches left

TEST(FrameLoader, ScenesAndRequestsAreChecked) {
  std::vector<Trajectory> set = DemoFrames::readSet((kData / "quick").string());
  std::map<std::string, FrameScene> scenes = quickScenes();
  std::map<std::string, FrameScene> missing = scenes;
  missing.erase("train_001.glb");
  try {
    DemoFrames bad(set, missing);
    FAIL() << "a missing scene was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("train_001.glb"), std::string::npos) << e.what();
  }
  std::map<std::string, FrameScene> other = scenes;
  other["train_002.glb"].hash = "0123456789abcdef";
  try {
    DemoFrames bad(set, other);
    FAIL() << "a scene with another hash was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("0123456789abcdef"), std::string::npos) << e.what();
  }
  const DemoFrames data(set, scenes);
  EXPECT_THROW(FramePrefetcher(data, {{0, data.size()}}, 16, 12), Error);
  EXPECT_THROW(FramePrefetcher(data, {{0}}, 0, 12), Error);
  EXPECT_THROW(DemoFrames::readSet((kData / "homes").string()), Error);  // no manifest.json
}

}  // namespace
}  // namespace navbench::demos
