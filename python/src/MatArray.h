#pragma once
// cv::Mat images as numpy arrays (H x W, or H x W x C; uint8 or float32),
// for the module and the Python-agent plugin alike.
#include <opencv2/core.hpp>
#include <pybind11/numpy.h>

#include <cstring>
#include <vector>

namespace navbench::python {

/// A copy of `m`, or (copy false, `m` continuous) a read-only view of it kept
/// alive by `owner`: the simulator reuses the buffer at the next step.
inline pybind11::array matArray(const cv::Mat& m, pybind11::handle owner = pybind11::handle(), bool copy = true) {
  namespace py = pybind11;
  const py::dtype dtype = m.depth() == CV_8U ? py::dtype::of<uint8_t>() : py::dtype::of<float>();
  if (m.empty()) return py::array(dtype, std::vector<py::ssize_t>{0});
  std::vector<py::ssize_t> shape{m.rows, m.cols};
  if (m.channels() > 1) shape.push_back(m.channels());
  if (copy || !m.isContinuous()) {
    py::array out(dtype, shape);
    const cv::Mat c = m.isContinuous() ? m : m.clone();
    std::memcpy(out.mutable_data(), c.data, c.total() * c.elemSize());
    return out;
  }
  py::array view(dtype, shape, {}, m.data, owner);
  py::detail::array_proxy(view.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return view;
}

}  // namespace navbench::python
