#include "VectorEnvBinding.h"

#include "core/Error.h"
#include "core/SeededRng.h"
#include "episodes/Dataset.h"
#include "eval/VectorEnv.h"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <memory>

namespace py = pybind11;

namespace navbench::python {

namespace {

/// The env and the batched arrays each call fills.
class VectorCore {
 public:
  VectorCore(const std::filesystem::path& episodes_dir, const std::filesystem::path& scenes_dir,
             eval::VectorEnvConfig c) {
    std::vector<eval::EvalEpisode> items;
    for (episodes::Episode& e : episodes::readDataset(episodes_dir.string())) {
      std::string path = episodes::resolveScenePath(e, scenes_dir.string(), episodes_dir.string());
      items.push_back({std::move(e), std::move(path)});
    }
    env_ = std::make_unique<eval::VectorEnv>(std::move(items), c);
  }

  int size() const { return env_->size(); }
  const eval::VectorEnv& env() const { return *env_; }

  /// reset() or step(actions) with the GIL released, then the observations.
  py::dict reset() {
    {
      py::gil_scoped_release release;
      env_->reset();
    }
    return observations();
  }

  py::tuple step(const py::array_t<int64_t, py::array::c_style | py::array::forcecast>& actions) {
    if (actions.ndim() != 1 || actions.shape(0) != size())
      fail("VectorImageNavEnv.step: expected {} actions, got an array of shape [{}]", size(),
           actions.ndim() == 1 ? std::to_string(actions.shape(0)) : std::to_string(actions.ndim()) + " dims");
    std::vector<sim::Action> a(static_cast<size_t>(size()));
    for (int i = 0; i < size(); ++i) {
      const int64_t v = actions.at(i);
      if (v < 0 || v > 3) fail("VectorImageNavEnv.step: action {} of env {} is outside 0..3", v, i);
      a[static_cast<size_t>(i)] = static_cast<sim::Action>(v);
    }
    {
      py::gil_scoped_release release;
      env_->step(a);
    }
    const py::ssize_t b = size();
    py::array_t<float> reward(b);
    py::array_t<bool> terminated(b), truncated(b), success(b);
    py::array_t<double> spl(b), distance(b), ret(b);
    py::array_t<int64_t> steps(b), index(b);
    for (int i = 0; i < size(); ++i) {
      const eval::EnvStepInfo& s = env_->info(i);
      reward.mutable_at(i) = static_cast<float>(s.reward);
      terminated.mutable_at(i) = s.terminated;
      truncated.mutable_at(i) = s.truncated;
      success.mutable_at(i) = s.success;
      spl.mutable_at(i) = s.spl;
      distance.mutable_at(i) = s.distance_to_goal;
      ret.mutable_at(i) = s.episode_return;
      steps.mutable_at(i) = s.steps;
      index.mutable_at(i) = static_cast<int64_t>(s.episode_index);
    }
    py::dict info;
    info["success"] = success;
    info["spl"] = spl;
    info["distance_to_goal"] = distance;
    info["episode_return"] = ret;
    info["episode_steps"] = steps;
    info["episode_index"] = index;
    return py::make_tuple(observations(), reward, terminated, truncated, info);
  }

  /// Native steps/s of uniformly random actions (no Python in the loop): the
  /// figure the Python loop is compared with.
  double randomSteps(long long steps, uint64_t seed) {
    py::gil_scoped_release release;
    SeededRng rng(seed);
    std::vector<sim::Action> a(static_cast<size_t>(size()));
    const auto t0 = std::chrono::steady_clock::now();
    long long done = 0;
    while (done < steps) {
      for (auto& x : a) x = static_cast<sim::Action>(rng.unit() < 0.9 ? rng.range(0, 2) : 3);
      env_->step(a);
      copyFrames();  // what step() hands Python, without the arrays
      done += size();
    }
    return static_cast<double>(done) / std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }

 private:
  /// B x H x W x C arrays of every env's current frame and goal.
  py::dict observations() {
    const sim::Observation& o0 = env_->observation(0);
    const py::ssize_t b = size(), h = o0.rgb.rows, w = o0.rgb.cols;
    py::array_t<uint8_t> rgb({b, h, w, py::ssize_t{3}}), goal_rgb({b, h, w, py::ssize_t{3}});
    py::array_t<float> depth({b, h, w}), goal_depth({b, h, w});
    py::array_t<bool> collided(b);
    uint8_t* r = rgb.mutable_data();
    uint8_t* gr = goal_rgb.mutable_data();
    float* d = depth.mutable_data();
    float* gd = goal_depth.mutable_data();
    {
      py::gil_scoped_release release;
      const size_t px = static_cast<size_t>(h) * static_cast<size_t>(w);
      for (int i = 0; i < size(); ++i) {
        const size_t k = static_cast<size_t>(i);
        const sim::Observation& o = env_->observation(i);
        const sim::Observation& g = env_->goal(i);
        std::memcpy(r + k * px * 3, o.rgb.data, px * 3);
        std::memcpy(d + k * px, o.depth.data, px * sizeof(float));
        std::memcpy(gr + k * px * 3, g.rgb.data, px * 3);
        std::memcpy(gd + k * px, g.depth.data, px * sizeof(float));
      }
    }
    for (int i = 0; i < size(); ++i) collided.mutable_at(i) = env_->observation(i).collided;
    py::dict out;
    out["rgb"] = rgb;
    out["depth"] = depth;
    out["goal_rgb"] = goal_rgb;
    out["goal_depth"] = goal_depth;
    out["collided"] = collided;
    return out;
  }

  void copyFrames() {
    const sim::Observation& o0 = env_->observation(0);
    const size_t px = o0.rgb.total();
    scratch_.resize(px * 3 * 2 + px * sizeof(float) * 2);
    for (int i = 0; i < size(); ++i) {
      const sim::Observation& o = env_->observation(i);
      const sim::Observation& g = env_->goal(i);
      std::memcpy(scratch_.data(), o.rgb.data, px * 3);
      std::memcpy(scratch_.data() + px * 3, g.rgb.data, px * 3);
      std::memcpy(scratch_.data() + px * 6, o.depth.data, px * sizeof(float));
      std::memcpy(scratch_.data() + px * 6 + px * sizeof(float), g.depth.data, px * sizeof(float));
    }
  }

  std::unique_ptr<eval::VectorEnv> env_;
  std::vector<uint8_t> scratch_;
};

}  // namespace

void bindVectorEnv(py::module_& m) {
  py::class_<VectorCore>(m, "VectorImageNavCore", "B image-goal envs stepped in C++ threads (navbench.VectorImageNavEnv)")
      .def(py::init([](const std::filesystem::path& episodes_dir, const std::filesystem::path& scenes_dir, int num_envs,
                       int threads, int width, int height, double hfov_deg, int max_steps, uint64_t seed,
                       int episodes_per_scene, double slack, double success_reward, const std::string& up) {
             if (width < 1 || height < 1) fail("VectorImageNavEnv: size {}x{} must be positive", width, height);
             if (!(hfov_deg > 0.0 && hfov_deg < 180.0)) fail("VectorImageNavEnv: hfov_deg {} is outside (0, 180)", hfov_deg);
             eval::VectorEnvConfig c;
             c.num_envs = num_envs;
             c.threads = threads;
             c.sim.camera.width = width;
             c.sim.camera.height = height;
             c.sim.camera.hfov_deg = static_cast<float>(hfov_deg);
             c.max_steps = max_steps;
             c.seed = seed;
             c.episodes_per_scene = episodes_per_scene;
             c.reward.slack = slack;
             c.reward.success = success_reward;
             c.up = scenes::parseUpAxis(up);
             py::gil_scoped_release release;
             return std::make_unique<VectorCore>(episodes_dir, scenes_dir, c);
           }),
           py::arg("episodes_dir"), py::arg("scenes_dir"), py::arg("num_envs"), py::arg("threads"), py::arg("width"),
           py::arg("height"), py::arg("hfov_deg"), py::arg("max_steps"), py::arg("seed"), py::arg("episodes_per_scene"),
           py::arg("slack"), py::arg("success_reward"), py::arg("up"))
      .def_property_readonly("num_envs", &VectorCore::size)
      .def("reset", &VectorCore::reset)
      .def("step", &VectorCore::step, py::arg("actions"))
      .def("episode", [](const VectorCore& c, int i) { return c.env().episode(i); }, py::arg("env"),
           "env i's running episode")
      .def("geodesic_to_goal", [](const VectorCore& c, int i) { return c.env().geodesicToGoal(i); }, py::arg("env"),
           "ground truth: env i's walking distance to its goal, meters")
      .def("random_steps_per_second", &VectorCore::randomSteps, py::arg("steps"), py::arg("seed") = 1);
}

}  // namespace navbench::python
