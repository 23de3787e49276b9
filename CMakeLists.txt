cmake_minimum_required(VERSION 3.18)
project(navbench VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG")

# ccache, when present, shares compilations between build dirs and rebuilds.
find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

option(NAVBENCH_BUILD_TESTS "Build the GoogleTest suite" ON)
option(NAVBENCH_PYTHON "Build the Python module (Debian's pybind11-dev, python3-dev, python3-numpy)" ON)
option(NAVBENCH_WITH_TORCH "Build learn/ and the learned agents (Debian's libtorch-dev)" ON)
option(NAVBENCH_WITH_MPI "Build `eval --mpi` when MPI is found (Debian's libopenmpi-dev)" ON)
# Sanitizers for every target, e.g. "address,undefined" (scripts/test.sh --sanitize).
# Any UBSan finding aborts, so a test that triggers one fails.
set(NAVBENCH_SANITIZE "" CACHE STRING "compile and link with -fsanitize=<list>")
# libFuzzer targets (tests/fuzz, scripts/fuzz.sh): clang only; every library
# is instrumented for coverage, the fuzz binaries link libFuzzer's main.
option(NAVBENCH_FUZZ "Build the libFuzzer targets of tests/fuzz (clang)" OFF)
if(NAVBENCH_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "NAVBENCH_FUZZ needs clang (CXX=clang++), not ${CMAKE_CXX_COMPILER_ID}")
  endif()
  if(NOT NAVBENCH_SANITIZE)
    set(NAVBENCH_SANITIZE address,undefined)
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(NAVBENCH_SANITIZE)
  # -O1: the sanitizers' usual level; a third faster to compile than -O2.
  add_compile_options(-O1 -fsanitize=${NAVBENCH_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer -g1)
  add_link_options(-fsanitize=${NAVBENCH_SANITIZE})
endif()

# Third-party libraries, all from Debian packages (scripts/install-deps.sh).
set(OpenGL_GL_PREFERENCE GLVND)
find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)
find_package(Bullet REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs features2d calib3d)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(assimp REQUIRED)
find_package(ompl REQUIRED)
find_package(Boost REQUIRED COMPONENTS system filesystem serialization)
find_package(nlohmann_json REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(ZLIB REQUIRED)
find_package(Threads REQUIRED)
# Clipper (polygon offsetting for the exact free space); Debian ships no CMake config.
find_path(POLYCLIPPING_INCLUDE_DIR polyclipping/clipper.hpp REQUIRED)
find_library(POLYCLIPPING_LIBRARY polyclipping REQUIRED)

# libtorch (CPU): optional, so the harness builds and tests without it.
if(NAVBENCH_WITH_TORCH)
  find_package(Torch QUIET)
  if(NOT Torch_FOUND)
    message(WARNING "libtorch not found: learn/ and the learned agents are not built "
                    "(scripts/install-deps.sh installs libtorch-dev; -DNAVBENCH_WITH_TORCH=OFF silences this)")
  endif()
endif()
set(NAVBENCH_TORCH ${Torch_FOUND})

# Python bindings: optional, like torch. Debian's interpreter, which sees
# Debian's numpy and pytest (another python3 may come first on PATH).
if(NAVBENCH_PYTHON)
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 COMPONENTS Interpreter Development.Module Development.Embed)
  find_package(pybind11 CONFIG QUIET)
  if(NOT (Python3_FOUND AND pybind11_FOUND))
    message(WARNING "pybind11 or the Python headers not found: the Python module is not built "
                    "(scripts/install-deps.sh installs them; -DNAVBENCH_PYTHON=OFF silences this)")
  endif()
endif()
# MPI for evaluations across machines (`eval --mpi`): optional too.
if(NAVBENCH_WITH_MPI)
  find_package(MPI COMPONENTS CXX QUIET)
endif()
if(NAVBENCH_WITH_MPI AND NOT MPI_CXX_FOUND)
  message(WARNING "MPI not found: `eval --mpi` is not built (scripts/install-deps.sh installs libopenmpi-dev)")
endif()
if(NAVBENCH_PYTHON AND Python3_FOUND AND pybind11_FOUND)
  set(NAVBENCH_PY ON)
else()
  set(NAVBENCH_PY OFF)
endif()

# Warnings for our own code only.
add_library(navbench_warnings INTERFACE)
target_compile_options(navbench_warnings INTERFACE -Wall -Wextra -Wno-unused-parameter)

# Layering: every library's headers are included as "<dir>/Header.h", but a
# target sees only the include roots of what it links. Each library gets its
# own root, ${CMAKE_BINARY_DIR}/include/<dir>, holding one link <dir> -> the
# source dir; the repo root is on no include path.
function(navbench_include_root target dir)
  set(root ${CMAKE_BINARY_DIR}/include/${dir})
  file(MAKE_DIRECTORY ${root})
  if(NOT EXISTS ${root}/${dir})
    file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${dir} ${root}/${dir} SYMBOLIC)
  endif()
  get_target_property(type ${target} TYPE)
  if(type STREQUAL "INTERFACE_LIBRARY")
    target_include_directories(${target} INTERFACE ${root})
  else()
    target_include_directories(${target} PUBLIC ${root})
  endif()
endfunction()

# A learned agent's part of the torch plugin: its target (linked into
# libnavbench_torch.so) and the function, declared in HEADER, that registers
# its agents and commands (agents/PluginRegistry.h). apps/CMakeLists.txt
# generates the plugin's entry point from every part, so an agent edits no
# shared list.
function(navbench_torch_plugin_part)
  cmake_parse_arguments(ARG "" "TARGET;REGISTER;HEADER" "" ${ARGN})
  set_property(GLOBAL APPEND PROPERTY NAVBENCH_TORCH_PLUGIN_PARTS "${ARG_TARGET}|${ARG_REGISTER}|${ARG_HEADER}")
endfunction()

# One library per top-level dir, in dependency order; apps/ links them into
# the navbench CLI. See the layering table in README.md.
# learn/'s torch-free headers (ClickTraining.h, used by the plugin's entry table)
# reach the CLI even when torch is absent.
add_library(navbench_learn_headers INTERFACE)
navbench_include_root(navbench_learn_headers learn)
foreach(dir core sim scenes nav episodes metrics perception agents demos eval apps)
  add_subdirectory(${dir})
endforeach()
if(NAVBENCH_TORCH)
  add_subdirectory(learn)
endif()
if(NAVBENCH_PY)
  add_subdirectory(python)
endif()

if(NAVBENCH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
elseif(NAVBENCH_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
