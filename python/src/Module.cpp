// The `navbench._core` extension: the simulator, episode files, the geodesic
// and the image-goal environment's core, with observations as numpy arrays.
// Simulation runs with the GIL released.
#include "ImageNavEnv.h"
#include "MatArray.h"
#include "PoseDict.h"
#include "VectorEnvBinding.h"

#include "core/Error.h"
#include "episodes/Dataset.h"
#include "eval/SceneCache.h"
#include "scenes/MeshLoader.h"
#include "sim/CollisionWorld.h"
#include "sim/Simulator.h"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>

namespace py = pybind11;

namespace navbench::python {

namespace {

py::dict observationDict(const sim::Observation& o, py::handle owner, bool copy) {
  py::dict d;
  if (!o.rgb.empty()) d["rgb"] = matArray(o.rgb, owner, copy);
  if (!o.depth.empty()) d["depth"] = matArray(o.depth, owner, copy);
  d["collided"] = o.collided;
  return d;
}

sim::Pose poseFrom(const std::array<float, 3>& position, float yaw_deg) {
  sim::Pose p;
  p.position = {position[0], position[1], position[2]};
  p.yaw = sim::degToRad(yaw_deg);
  p.requireFinite("pose");
  return p;
}

/// One agent in one scene (sim/Simulator.h), loaded from a mesh file.
class PySimulator {
 public:
  PySimulator(const std::filesystem::path& scene, const std::string& up, int width, int height, double hfov_deg, bool copy)
      : copy_(copy) {
    if (width < 1 || height < 1) fail("Simulator: size {}x{} must be positive", width, height);
    if (!(hfov_deg > 0.0 && hfov_deg < 180.0)) fail("Simulator: hfov_deg {} is outside (0, 180)", hfov_deg);
    sim::SimulatorConfig config;
    config.camera.width = width;
    config.camera.height = height;
    config.camera.hfov_deg = static_cast<float>(hfov_deg);
    const scenes::UpAxis axis = scenes::parseUpAxis(up);
    py::gil_scoped_release release;
    auto s = std::make_shared<const sim::Scene>(scenes::loadScene(scene.string(), axis));
    auto world = std::make_shared<const sim::CollisionWorld>(*s);
    sim_ = std::make_unique<sim::Simulator>(s, world, config);
  }
  const sim::Observation& reset(const std::array<float, 3>& position, float yaw_deg) {
    const sim::Pose p = poseFrom(position, yaw_deg);
    py::gil_scoped_release release;
    started_ = true;
    return sim_->reset(p);
  }
  const sim::Observation& step(sim::Action a) {
    if (!started_) fail("Simulator.step: call reset(position, yaw_deg) first");
    py::gil_scoped_release release;
    return sim_->step(a);
  }
  sim::Observation render(const std::array<float, 3>& position, float yaw_deg) {
    const sim::Pose p = poseFrom(position, yaw_deg);
    py::gil_scoped_release release;
    return sim_->renderAt(p);
  }
  const sim::Pose& pose() const { return sim_->pose(); }
  bool copy() const { return copy_; }

 private:
  std::unique_ptr<sim::Simulator> sim_;
  bool copy_ = true;
  bool started_ = false;
};

sim::Action actionFrom(const py::handle& a) {
  if (py::isinstance<py::str>(a)) return sim::parseAction(a.cast<std::string>());
  try {
    return a.cast<sim::Action>();
  } catch (const py::cast_error&) {
    fail("action {} is neither a navbench.Action nor one of move_forward, turn_left, turn_right, stop",
         py::repr(a).cast<std::string>());
  }
}

/// Scenes asked for by geodesic(), loaded once each (eval/SceneCache.h).
eval::SceneCache& geodesicCache(scenes::UpAxis up) {
  static std::mutex mutex;
  static std::map<scenes::UpAxis, std::unique_ptr<eval::SceneCache>> caches;
  std::lock_guard<std::mutex> lock(mutex);
  auto& c = caches[up];
  if (!c) c = std::make_unique<eval::SceneCache>(up, sim::AgentShape{});
  return *c;
}

py::dict storedPoseDict(const episodes::StoredPose& p) {
  py::dict d;
  d["position"] = p.position;
  d["rotation"] = p.rotation;
  return d;
}

}  // namespace

}  // namespace navbench::python

PYBIND11_MODULE(_core, m) {
  using namespace navbench;
  using namespace navbench::python;
  m.doc() = "navbench's C++ core: simulator, episodes, geodesic, image-goal environment";
  py::register_exception<navbench::Error>(m, "Error", PyExc_ValueError);

  py::enum_<sim::Action>(m, "Action")
      .value("MOVE_FORWARD", sim::Action::MoveForward)
      .value("TURN_LEFT", sim::Action::TurnLeft)
      .value("TURN_RIGHT", sim::Action::TurnRight)
      .value("STOP", sim::Action::Stop)
      .def_property_readonly("label", [](sim::Action a) { return std::string(sim::actionName(a)); });

  py::class_<PySimulator>(m, "Simulator",
                          "One agent in one scene. Observations are dicts of numpy arrays: rgb (H x W x 3 uint8), "
                          "depth (H x W float32, meters, 0 = nothing) and collided. With copy=False they are "
                          "read-only views valid until the next call.")
      .def(py::init<const std::filesystem::path&, const std::string&, int, int, double, bool>(), py::arg("scene"),
           py::arg("up") = "y", py::arg("width") = kProtocol.width, py::arg("height") = kProtocol.height,
           py::arg("hfov_deg") = static_cast<double>(kProtocol.hfov_deg),
           py::arg("copy") = true)
      .def(
          "reset",
          [](py::object self, const std::array<float, 3>& position, float yaw_deg) {
            PySimulator& s = self.cast<PySimulator&>();
            return observationDict(s.reset(position, yaw_deg), self, s.copy());
          },
          py::arg("position"), py::arg("yaw_deg") = 0.0f, "place the agent's feet at position, facing yaw_deg")
      .def(
          "step",
          [](py::object self, py::handle action) {
            PySimulator& s = self.cast<PySimulator&>();
            return observationDict(s.step(actionFrom(action)), self, s.copy());
          },
          py::arg("action"), "one action: a navbench.Action or its name")
      .def(
          "render",
          [](PySimulator& s, const std::array<float, 3>& position, float yaw_deg) {
            return observationDict(s.render(position, yaw_deg), py::none(), true);
          },
          py::arg("position"), py::arg("yaw_deg") = 0.0f, "the view from a pose, without moving the agent")
      .def_property_readonly("pose", [](const PySimulator& s) { return poseDict(s.pose()); },
                             "ground truth (position, yaw_deg, rotation xyzw), for analysis");

  py::class_<episodes::Episode>(m, "Episode")
      .def_readonly("scene_id", &episodes::Episode::scene_id)
      .def_readonly("episode_id", &episodes::Episode::episode_id)
      .def_readonly("length_shortest", &episodes::Episode::length_shortest)
      .def_property_readonly("start", [](const episodes::Episode& e) { return storedPoseDict(e.start); })
      .def_property_readonly("goal", [](const episodes::Episode& e) { return storedPoseDict(e.goal); })
      .def_property_readonly("path_type", [](const episodes::Episode& e) { return std::string(pathTypeName(e.path_type)); })
      .def_property_readonly("difficulty", [](const episodes::Episode& e) { return std::string(difficultyName(e.difficulty)); })
      .def_property_readonly("split", [](const episodes::Episode& e) { return e.split().name(); })
      .def_property_readonly("start_yaw_deg", [](const episodes::Episode& e) { return sim::radToDeg(e.start.toPose().yaw); })
      .def_property_readonly("goal_yaw_deg", [](const episodes::Episode& e) { return sim::radToDeg(e.goal.toPose().yaw); })
      .def("__repr__", [](const episodes::Episode& e) {
        return "<navbench.Episode " + e.split().name() + " " + e.scene_id + " #" + e.episode_id + ">";
      });

  m.def(
      "load_episodes", [](const std::filesystem::path& dir) { return episodes::readDataset(dir.string()); }, py::arg("dir"),
        "every episode of a dataset directory (NRNS layout), straight before curved, easy before hard");
  m.def(
      "geodesic",
      [](const std::filesystem::path& scene, const std::array<float, 3>& a, const std::array<float, 3>& b, const std::string& up) {
        const scenes::UpAxis axis = scenes::parseUpAxis(up);
        py::gil_scoped_release release;
        const auto res = geodesicCache(axis).get(scene.string());
        return static_cast<double>(res->geodesic->distance({a[0], a[1], a[2]}, {b[0], b[1], b[2]}));
      },
      py::arg("scene"), py::arg("a"), py::arg("b"), py::arg("up") = "y",
      "shortest walking distance in meters between two feet positions (inf when unreachable)");

  py::class_<ImageNavEnv>(m, "ImageNavCore", "the protocol's state machine under navbench.ImageNavEnv")
      .def(py::init([](const std::filesystem::path& episodes_dir, const std::filesystem::path& scenes_dir, int width, int height,
                       int max_steps, const std::string& up) {
             ImageNavEnvConfig c;
             c.width = width;
             c.height = height;
             c.max_steps = max_steps;
             c.up = scenes::parseUpAxis(up);
             py::gil_scoped_release release;
             return std::make_unique<ImageNavEnv>(episodes_dir.string(), scenes_dir.string(), c);
           }),
           py::arg("episodes_dir"), py::arg("scenes_dir"), py::arg("width") = 640, py::arg("height") = 480,
           py::arg("max_steps") = 500, py::arg("up") = "y")
      .def(
          "reset",
          [](py::object self, std::optional<size_t> index) {
            ImageNavEnv& e = self.cast<ImageNavEnv&>();
            const sim::Observation* o;
            {
              py::gil_scoped_release release;
              o = &e.reset(index);
            }
            return py::make_tuple(observationDict(*o, self, true), observationDict(e.goal(), self, true));
          },
          py::arg("index") = py::none())
      .def(
          "step",
          [](py::object self, py::handle action) {
            ImageNavEnv& e = self.cast<ImageNavEnv&>();
            const sim::Action a = actionFrom(action);
            const sim::Observation* o;
            {
              py::gil_scoped_release release;
              o = &e.step(a);
            }
            return observationDict(*o, self, true);
          },
          py::arg("action"))
      .def_property_readonly("running", &ImageNavEnv::running)
      .def_property_readonly("terminated", &ImageNavEnv::terminated)
      .def_property_readonly("truncated", &ImageNavEnv::truncated)
      .def_property_readonly("steps", &ImageNavEnv::steps)
      .def_property_readonly("path_length", &ImageNavEnv::pathLength)
      .def_property_readonly("collisions", &ImageNavEnv::collisions)
      .def_property_readonly("episode_index", &ImageNavEnv::episodeIndex)
      .def_property_readonly("episode", &ImageNavEnv::episode, py::return_value_policy::copy)
      .def_property_readonly("episodes", &ImageNavEnv::episodes, py::return_value_policy::copy)
      .def_property_readonly("pose", [](const ImageNavEnv& e) { return poseDict(e.pose()); })
      .def_property_readonly("outcome",
                             [](const ImageNavEnv& e) -> py::object {
                               if (!e.outcome()) return py::none();
                               py::dict d;
                               d["success"] = e.outcome()->success;
                               d["spl"] = e.outcome()->spl;
                               d["distance_to_goal"] = e.outcome()->distance_to_goal;
                               d["termination"] = e.outcome()->termination;
                               return std::move(d);
                             })
      .def("distance_to_goal", &ImageNavEnv::distanceToGoal, "ground truth: 3-D distance to the goal, meters")
      .def("geodesic_to_goal", &ImageNavEnv::geodesicToGoal, "ground truth: walking distance to the goal, meters")
      .def("shortest_path_action", &ImageNavEnv::shortestPathAction,
           "ground truth: the oracle follower's next action (STOP on arrival)");
  bindVectorEnv(m);
}
