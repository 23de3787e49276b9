// libnavbench_python_agents.so: Python classes as navbench agents. The
// interpreter is embedded once per process; every call into Python holds the
// GIL, and nothing else does, so workers simulate and render in parallel
// while one of them runs Python.
//
// The class's contract (README, "Python agents"):
//   sensors = ("rgb", "depth") optional class attribute: the camera sensors it
//                              reads, goal image included (() = blind: nothing rendered)
//   uses_pose = False          optional class attribute: True gives obs["pose"]
//   __init__(**options)        the --agent-config mapping as keyword arguments
//   reset(goal, seed)          goal = {"rgb": H x W x 3 uint8, "depth": H x W float32,
//                              "protocol": {width, height, hfov_deg, camera_height_m,
//                              forward_step_m, turn_deg, success_radius_m}}
//   act(obs) -> action         obs = {"rgb", "depth", "collided"} (+ "pose" when uses_pose);
//                              action = "move_forward", "turn_left", "turn_right",
//                              "stop" (or a navbench.Action)
//   act_batch(agents, observations) -> actions   optional, a classmethod or
//                              staticmethod: one call for a worker's batch (#5's batched step)
// An image of a sensor the class does not declare is None, in the goal and
// in every observation.
#include "agents/PluginRegistry.h"

#include "MatArray.h"
#include "PoseDict.h"

#include "core/Error.h"

#include <dlfcn.h>
#include <pybind11/embed.h>
#include <pybind11/numpy.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <mutex>
#include <regex>

namespace py = pybind11;

namespace navbench::python {

namespace {

/// What a Python agent class declares about itself in class attributes:
/// `sensors` (names from "rgb", "depth"; default both) and `uses_pose`
/// (a bool; default False).
struct PythonAgentDeclaration {
  agents::Sensors sensors;  ///< the camera sensors the class reads (goal image included)
  bool uses_pose = false;   ///< the class reads the true pose (obs["pose"])
};

/// Python's message and traceback of the exception being handled.
std::string pythonError(const py::error_already_set& e) { return e.what(); }

/// Starts the interpreter once: libpython promoted to the global namespace
/// (the plugin was loaded RTLD_LOCAL, and numpy's extension modules look
/// Python's symbols up globally), the working directory and navbench's own
/// module on sys.path, then the GIL released for the workers.
void startInterpreter() {
  static std::once_flag once;
  std::call_once(once, [] {
    Dl_info where{};
    if (::dladdr(reinterpret_cast<void*>(&Py_Initialize), &where) && where.dli_fname)
      ::dlopen(where.dli_fname, RTLD_NOW | RTLD_GLOBAL | RTLD_NOLOAD);
    py::initialize_interpreter(false);  // Ctrl-C stays navbench's
    {
      py::module_ sys = py::module_::import("sys");
      py::list path = sys.attr("path");
      path.insert(0, std::filesystem::current_path().string());
      Dl_info self{};
      if (::dladdr(reinterpret_cast<void*>(&startInterpreter), &self) && self.dli_fname) {
        // build/apps/libnavbench_python_agents.so -> build/python (the navbench module).
        const std::filesystem::path module_dir = std::filesystem::path(self.dli_fname).parent_path().parent_path() / "python";
        if (std::filesystem::exists(module_dir / "navbench")) path.append(module_dir.string());
      }
    }
    // pybind11's numpy API is a function-local static whose first use
    // imports numpy, which may hand the GIL to another thread mid-import: a
    // worker then blocks on the static while holding the GIL. Made here,
    // before any worker runs.
    py::array_t<uint8_t> warm(1);
    PyEval_SaveThread();
  });
}

py::object fromYaml(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Sequence: {
      py::list l;
      for (const auto& v : n) l.append(fromYaml(v));
      return std::move(l);
    }
    case YAML::NodeType::Map: {
      py::dict d;
      for (const auto& kv : n) d[py::str(kv.first.as<std::string>())] = fromYaml(kv.second);
      return std::move(d);
    }
    case YAML::NodeType::Scalar: {
      const std::string& s = n.Scalar();
      if (n.Tag() == "!") return py::str(s);  // quoted: a string
      static const std::regex integer(R"([-+]?[0-9]+)");
      if (std::regex_match(s, integer)) return py::int_(n.as<long long>());
      double d;
      if (YAML::convert<double>::decode(n, d)) return py::float_(d);
      bool b;
      if (s == "true" || s == "false" || s == "True" || s == "False") {
        YAML::convert<bool>::decode(n, b);
        return py::bool_(b);
      }
      return py::str(s);
    }
    default:
      return py::none();
  }
}

/// A printable form of a Python value for messages (its repr).
std::string shown(const py::handle& h) {
  try {
    return py::repr(h).cast<std::string>();
  } catch (const py::error_already_set&) {
    return "<a value whose repr() fails>";
  }
}

/// Imports `module` and returns its attribute `cls`; `name` (module.Class)
/// names it in the error.
py::object importClass(const std::string& module, const std::string& cls, const std::string& name) {
  try {
    return py::module_::import(module.c_str()).attr(cls.c_str());
  } catch (const py::error_already_set& e) {
    fail("Python agent {}: cannot load it: {}", name, pythonError(e));
  }
}

/// The class attribute `sensors`: an iterable of sensor names (not a string).
agents::Sensors declaredSensors(const py::object& klass, const std::string& agent) {
  if (!py::hasattr(klass, "sensors")) return agents::Sensors{};  // both, as before sensors existed
  const py::object value = klass.attr("sensors");
  const char* want = "an iterable of sensor names from \"rgb\", \"depth\", e.g. (\"rgb\", \"depth\"), (\"depth\",) or ()";
  if (py::isinstance<py::str>(value) || py::isinstance<py::bytes>(value))
    fail("agent '{}': class attribute sensors = {} is a string; want {}", agent, shown(value), want);
  py::iterator items;
  try {
    items = py::iter(value);
  } catch (const py::error_already_set&) {
    fail("agent '{}': class attribute sensors = {} is not iterable; want {}", agent, shown(value), want);
  }
  agents::Sensors sensors{false, false};
  try {
    for (; items != py::iterator::sentinel(); ++items) {
      const py::handle item = *items;
      const std::string name = py::isinstance<py::str>(item) ? item.cast<std::string>() : std::string();
      if (name == "rgb") {
        sensors.rgb = true;
      } else if (name == "depth") {
        sensors.depth = true;
      } else {
        fail("agent '{}': class attribute sensors = {} names an unknown sensor {}; want {}", agent, shown(value),
             shown(item), want);
      }
    }
  } catch (const py::error_already_set& e) {
    fail("agent '{}': reading class attribute sensors = {} failed: {}", agent, shown(value), pythonError(e));
  }
  return sensors;
}

/// The class attribute `uses_pose`: True or False (default False).
bool declaredUsesPose(const py::object& klass, const std::string& agent) {
  if (!py::hasattr(klass, "uses_pose")) return false;
  const py::object value = klass.attr("uses_pose");
  if (!py::isinstance<py::bool_>(value))
    fail("agent '{}': class attribute uses_pose = {} is not a bool; want True or False", agent, shown(value));
  return value.cast<bool>();
}

/// An image as the agent sees it: None for a sensor it does not read (or
/// one not rendered), else a copy.
py::object image(const cv::Mat& m, bool reads) {
  if (!reads || m.empty()) return py::none();
  return matArray(m);
}

/// obs for act(): the images of the sensors the class reads, the collided
/// flag and, for uses_pose classes (`pose` non-null), the true pose.
py::dict observationDict(const agents::StepObservation& o, const agents::Sensors& sensors,
                         const agents::PoseSensor* pose) {
  py::dict d;
  d["rgb"] = image(o.rgb, sensors.rgb);
  d["depth"] = image(o.depth, sensors.depth);
  d["collided"] = o.collided;
  if (pose) d["pose"] = poseDict(pose->pose());
  return d;
}

sim::Action actionOf(const py::handle& a, const std::string& who) {
  try {
    if (py::isinstance<py::str>(a)) return sim::parseAction(a.cast<std::string>());
    if (py::hasattr(a, "label")) return sim::parseAction(a.attr("label").cast<std::string>());
  } catch (const Error& e) {
    fail("{} returned {}: {}", who, py::repr(a).cast<std::string>(), e.what());
  }
  fail("{} returned {} (want \"move_forward\", \"turn_left\", \"turn_right\", \"stop\" or a navbench.Action)", who,
       py::repr(a).cast<std::string>());
}

class PyAgentModel;

/// One episode slot: an instance of the class.
class PyAgentState final : public agents::Agent {
 public:
  PyAgentState(const PyAgentModel& model, py::object self) : model_(model), self_(std::move(self)) {}
  ~PyAgentState() override {
    py::gil_scoped_acquire gil;
    self_ = py::object();
  }
  void reset(const agents::EpisodeStart& start) override;
  sim::Action act(const agents::StepObservation& obs) override;
  py::object& self() { return self_; }
  /// The episode's pose sensor for a uses_pose class, else null.
  const agents::PoseSensor* pose() const { return pose_; }

 private:
  const PyAgentModel& model_;
  py::object self_;
  const agents::PoseSensor* pose_ = nullptr;
};

class PyAgentModel final : public agents::AgentModel {
 public:
  PyAgentModel(const std::string& module, const std::string& cls, const PythonAgentDeclaration& declared,
               const std::string& yaml, const std::string& source)
      : name_(module + "." + cls), declared_(declared) {
    py::gil_scoped_acquire gil;
    cls_ = importClass(module, cls, name_);
    for (const char* method : {"reset", "act"})
      if (!py::hasattr(cls_, method)) fail("Python agent {}: the class has no {}() method", name_, method);
    batched_ = py::hasattr(cls_, "act_batch");
    if (batched_) {
      // One call serves a worker's batch, whose episodes each have their own
      // agent: a plain method would run on one of them with all of their
      // observations.
      const py::object raw = py::module_::import("inspect").attr("getattr_static")(cls_, "act_batch");
      const py::object builtins = py::module_::import("builtins");
      if (!py::isinstance(raw, builtins.attr("classmethod")) && !py::isinstance(raw, builtins.attr("staticmethod")))
        fail("Python agent {}: act_batch must be a classmethod or staticmethod taking (agents, observations), one "
             "agent and one observation per episode of the batch; it is a plain method",
             name_);
    }
    kwargs_ = py::dict();  // members are made before the GIL is held: null until here
    if (!yaml.empty()) {
      YAML::Node n;
      try {
        n = YAML::Load(yaml);
      } catch (const YAML::Exception& e) {
        fail("{}: agent options are not valid YAML: {}", source, e.what());
      }
      kwargs_ = fromYaml(n);
    }
  }
  ~PyAgentModel() override {
    py::gil_scoped_acquire gil;
    cls_ = py::object();
    kwargs_ = py::object();
  }

  std::unique_ptr<agents::Agent> newAgent() const override {
    py::gil_scoped_acquire gil;
    try {
      return std::make_unique<PyAgentState>(*this, cls_(**kwargs_.cast<py::dict>()));
    } catch (const py::error_already_set& e) {
      fail("Python agent {}: {}(**options) failed: {}", name_, name_, pythonError(e));
    }
  }

  void actBatch(const std::vector<agents::Agent*>& agents, const std::vector<agents::StepObservation>& obs,
                std::vector<sim::Action>& actions, std::vector<std::string>& errors) const override {
    if (!batched_) return AgentModel::actBatch(agents, obs, actions, errors);
    py::gil_scoped_acquire gil;
    try {
      py::list selves, observations;
      for (size_t i = 0; i < agents.size(); ++i) {
        selves.append(static_cast<PyAgentState&>(*agents[i]).self());
        observations.append(observationDict(obs[i], declared_.sensors, static_cast<PyAgentState&>(*agents[i]).pose()));
      }
      const py::object out = cls_.attr("act_batch")(selves, observations);
      const py::list got = py::list(out);
      if (got.size() != agents.size())
        fail("Python agent {}: act_batch returned {} actions for {} observations", name_, got.size(), agents.size());
      for (size_t i = 0; i < agents.size(); ++i) {
        try {
          actions[i] = actionOf(got[i], name_ + ".act_batch");
        } catch (const std::exception& e) {
          errors[i] = e.what();
        }
      }
    } catch (const py::error_already_set& e) {
      for (std::string& err : errors) err = "Python agent " + name_ + ".act_batch: " + pythonError(e);
    } catch (const std::exception& e) {
      for (std::string& err : errors) err = e.what();
    }
  }

  const std::string& name() const { return name_; }
  const PythonAgentDeclaration& declared() const { return declared_; }

 private:
  std::string name_;
  PythonAgentDeclaration declared_;
  py::object cls_, kwargs_;
  bool batched_ = false;
};

void PyAgentState::reset(const agents::EpisodeStart& start) {
  const PythonAgentDeclaration& declared = model_.declared();
  pose_ = declared.uses_pose ? start.pose : nullptr;
  if (declared.uses_pose && !pose_)
    fail("Python agent {} declares uses_pose = True but was given no pose sensor", model_.name());
  py::gil_scoped_acquire gil;
  try {
    py::dict goal;  // the goal image of the declared sensors (Sensors covers it too)
    goal["rgb"] = image(start.goal.rgb, declared.sensors.rgb);
    goal["depth"] = image(start.goal.depth, declared.sensors.depth);
    const Protocol& p = start.protocol;
    goal["protocol"] = py::dict(py::arg("width") = p.width, py::arg("height") = p.height,
                                py::arg("hfov_deg") = p.hfov_deg, py::arg("camera_height_m") = p.camera_height_m,
                                py::arg("forward_step_m") = p.forward_step_m, py::arg("turn_deg") = p.turn_deg,
                                py::arg("success_radius_m") = p.success_radius_m);
    self_.attr("reset")(goal, start.seed);
  } catch (const py::error_already_set& e) {
    fail("Python agent {}.reset: {}", model_.name(), pythonError(e));
  }
}

sim::Action PyAgentState::act(const agents::StepObservation& obs) {
  py::gil_scoped_acquire gil;
  try {
    return actionOf(self_.attr("act")(observationDict(obs, model_.declared().sensors, pose_)), model_.name() + ".act");
  } catch (const py::error_already_set& e) {
    fail("Python agent {}.act: {}", model_.name(), pythonError(e));
  }
}

PythonAgentDeclaration describePythonAgent(const std::string& module, const std::string& cls,
                                               const std::string& agent) {
  startInterpreter();
  py::gil_scoped_acquire gil;
  const py::object klass = importClass(module, cls, module + "." + cls);
  PythonAgentDeclaration declared;
  declared.sensors = declaredSensors(klass, agent);
  declared.uses_pose = declaredUsesPose(klass, agent);
  return declared;
}

std::shared_ptr<const agents::AgentModel> loadPythonAgent(const std::string& module, const std::string& cls,
                                                          const PythonAgentDeclaration& declared,
                                                          const std::string& options_yaml, const std::string& source) {
  startInterpreter();
  return std::make_shared<PyAgentModel>(module, cls, declared, options_yaml, source);
}

}  // namespace

/// The AgentInfo of `name` = "py:<module>:<Class>" (module dotted, both
/// Python identifiers): every agent option becomes a keyword argument of the
/// class. The module is imported here, to read the class's declared `sensors`
/// and `uses_pose`. Throws navbench::Error for a malformed name, a module or
/// class that does not import, or a bad declaration.
agents::AgentInfo pythonAgentInfo(const std::string& name) {
  static const std::regex form(R"(py:([A-Za-z_][A-Za-z0-9_]*(?:\.[A-Za-z_][A-Za-z0-9_]*)*):([A-Za-z_][A-Za-z0-9_]*))");
  std::smatch m;
  if (!std::regex_match(name, m, form))
    fail("agent '{}': a Python agent is named py:<module>:<Class> (e.g. py:my_agents:RandomAgent)", name);
  const std::string module = m[1], cls = m[2];
  agents::AgentInfo info;
  info.name = name;
  info.summary = "Python agent " + module + "." + cls;
  // Read once: the evaluator renders only the declared sensors and hands the
  // pose only to uses_pose classes.
  const PythonAgentDeclaration declared = describePythonAgent(module, cls, name);
  info.sensors = declared.sensors;
  info.uses_pose = declared.uses_pose;
  info.configure = [module, cls, declared](agents::AgentOptions& o) {
    const std::string yaml = o.takeAll(), source = o.source();
    return agents::ModelLoader(
        [module, cls, declared, yaml, source] { return loadPythonAgent(module, cls, declared, yaml, source); });
  };
  return info;
}

}  // namespace navbench::python

// The plugin's entry points (agents/PluginRegistry.h): the family of Python agents.
extern "C" __attribute__((visibility("default"))) int navbench_plugin_abi() { return navbench::agents::kPluginAbi; }

extern "C" __attribute__((visibility("default"))) void navbench_plugin_register(
    navbench::agents::PluginRegistry* registry) {
  registry->agents.addFamily("py:", "py:<module>:<Class>", &navbench::python::pythonAgentInfo);
}
