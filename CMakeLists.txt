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

# Third-party libraries, all from Debian packages (scripts/install-deps.sh).
set(OpenGL_GL_PREFERENCE GLVND)
find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)
find_package(Bullet REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs features2d)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(assimp REQUIRED)
find_package(ompl REQUIRED)
find_package(Boost REQUIRED COMPONENTS system filesystem serialization)
find_package(nlohmann_json REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(fmt REQUIRED)
find_package(ZLIB REQUIRED)
find_package(Threads REQUIRED)

# Warnings for our own code only.
add_library(navbench_warnings INTERFACE)
target_compile_options(navbench_warnings INTERFACE -Wall -Wextra -Wno-unused-parameter)

# Every target includes as "sim/Scene.h", "episodes/Geodesic.h", ...
include_directories(${PROJECT_SOURCE_DIR})

# One library per top-level dir; apps/ links them into the navbench CLI.
foreach(dir sim scenes episodes metrics agents apps)
  if(EXISTS ${PROJECT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

if(NAVBENCH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
