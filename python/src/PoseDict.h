#pragma once
// A pose as Python sees it, for the module (Simulator.pose, ImageNavEnv.pose)
// and the Python-agent plugin (obs["pose"] of uses_pose agents) alike:
// {"position": [x, y, z] (meters), "yaw_deg": float, "rotation": [x, y, z, w]}.
#include "sim/Pose.h"

#include <pybind11/pybind11.h>

#include <array>

namespace navbench::python {

inline pybind11::dict poseDict(const sim::Pose& p) {
  namespace py = pybind11;
  py::list position, rotation;
  for (int i = 0; i < 3; ++i) position.append(py::float_(p.position[i]));
  const std::array<float, 4> q = p.quaternionXYZW();
  for (const float v : q) rotation.append(py::float_(v));
  py::dict d;
  d["position"] = position;
  d["yaw_deg"] = py::float_(sim::radToDeg(p.yaw));
  d["rotation"] = rotation;
  return d;
}

}  // namespace navbench::python
