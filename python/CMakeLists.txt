# navbench's Python module (python/README in the top README): the `_core`
# extension (pybind11) beside the pure-Python package, assembled in
# ${CMAKE_BINARY_DIR}/python/navbench so PYTHONPATH=build/python imports it.
pybind11_add_module(navbench_python MODULE
  src/ImageNavEnv.cpp
  src/Module.cpp
  src/VectorEnvBinding.cpp
)
set_target_properties(navbench_python PROPERTIES OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python/navbench)
target_include_directories(navbench_python PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(navbench_python PRIVATE navbench_warnings navbench_eval)
file(GLOB navbench_python_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/navbench/*.py)
foreach(f ${navbench_python_sources})
  get_filename_component(name ${f} NAME)
  add_custom_command(TARGET navbench_python POST_BUILD
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${f} ${CMAKE_BINARY_DIR}/python/navbench/${name})
endforeach()

# Python agents for the CLI's evaluator (`--agent py:module:Class`): a plugin
# that embeds the interpreter, next to the navbench executable; it registers
# the py: family (agents/PluginRegistry.h). Only its two entry functions are
# exported.
add_library(navbench_python_agents MODULE src/PythonAgent.cpp)
target_link_libraries(navbench_python_agents PRIVATE navbench_warnings navbench_agents yaml-cpp pybind11::embed)
set_target_properties(navbench_python_agents PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/apps
  CXX_VISIBILITY_PRESET hidden)
target_link_options(navbench_python_agents PRIVATE -Wl,--exclude-libs,ALL)
