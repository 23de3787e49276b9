#pragma once
// Small helpers that append primitives to a sim::Mesh (used by the home
// generator and by test fixtures). Faces point outward; UVs are in meters
// times `uv_scale`, so textures tile at a fixed physical size.
#include "sim/Scene.h"

namespace navbench::scenes {

/// Appends an axis-aligned box [min, max] with 12 outward-facing triangles.
void addBox(sim::Mesh& mesh, const Eigen::Vector3f& min, const Eigen::Vector3f& max,
            const Eigen::Vector3f& color = Eigen::Vector3f::Ones(), float uv_scale = 1.0f);

/// Appends a quad a, b, c, d (counter-clockwise seen from the front) as two
/// triangles with a flat normal.
void addQuad(sim::Mesh& mesh, const Eigen::Vector3f& a, const Eigen::Vector3f& b,
             const Eigen::Vector3f& c, const Eigen::Vector3f& d,
             const Eigen::Vector3f& color = Eigen::Vector3f::Ones(), float uv_scale = 1.0f);

}  // namespace navbench::scenes
