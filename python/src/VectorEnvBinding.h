#pragma once
// `navbench._core.VectorImageNavCore`: eval::VectorEnv (B image-goal envs on K
// C++ threads, Habitat's ImageNav reward, autoreset) with batched numpy
// observations, stepped with the GIL released.
#include <pybind11/pybind11.h>

namespace navbench::python {

void bindVectorEnv(pybind11::module_& m);

}  // namespace navbench::python
