#include "scenes/HomeGenerator.h"
#include "scenes/MeshExporter.h"
#include "scenes/MeshLoader.h"
#include "core/Error.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>

using namespace navbench;
namespace fs = std::filesystem;

namespace {
fs::path tempDir() {
  fs::path d = fs::temp_directory_path() / ("navbench_exporter_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}
}  // namespace

TEST(MeshExporter, SameSeedGivesByteIdenticalGlb) {
  const auto a = scenes::encodeGlb(scenes::generateHome(1234, "h").scene);
  const auto b = scenes::encodeGlb(scenes::generateHome(1234, "h").scene);
  const auto c = scenes::encodeGlb(scenes::generateHome(1235, "h").scene);
  ASSERT_GT(a.size(), 1000u);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  // A binary glTF 2.0 header: magic "glTF", version 2, total length.
  EXPECT_EQ(std::string(a.begin(), a.begin() + 4), "glTF");
  EXPECT_EQ(a[4], 2);
  const uint32_t length = a[8] | (a[9] << 8) | (a[10] << 16) | (static_cast<uint32_t>(a[11]) << 24);
  EXPECT_EQ(length, a.size());
}

TEST(MeshExporter, RoundTripThroughLoader) {
  const sim::Scene src = scenes::generateHome(77, "round_trip").scene;
  const fs::path p = tempDir() / "round_trip.glb";
  scenes::writeGlb(src, p.string());
  const sim::Scene back = scenes::loadScene(p.string());
  EXPECT_EQ(back.triangleCount(), src.triangleCount());
  const sim::Aabb a = src.bounds(), b = back.bounds();
  EXPECT_LT((a.min - b.min).norm(), 1e-5f);
  EXPECT_LT((a.max - b.max).norm(), 1e-5f);
  // Materials come back by name (assimp may reorder them and appends its own
  // unused default material), with their colours and textures.
  ASSERT_GE(back.materials.size(), src.materials.size());
  ASSERT_LE(back.materials.size(), src.materials.size() + 1);
  ASSERT_EQ(back.textures.size(), src.textures.size());
  std::map<std::string, const sim::Material*> back_mat;
  for (const auto& m : back.materials) back_mat[m.name] = &m;
  for (const auto& m : src.materials) {
    ASSERT_TRUE(back_mat.count(m.name)) << m.name;
    const sim::Material& b = *back_mat[m.name];
    EXPECT_LT((b.base_color - m.base_color).norm(), 1e-5f) << m.name;
    ASSERT_GE(b.texture, 0) << m.name;
    // PNG is lossless: the texture comes back pixel for pixel.
    const cv::Mat& s = src.textures[static_cast<size_t>(m.texture)].rgb;
    const cv::Mat& t = back.textures[static_cast<size_t>(b.texture)].rgb;
    ASSERT_EQ(s.size(), t.size());
    EXPECT_EQ(cv::norm(s, t, cv::NORM_INF), 0) << m.name;
  }
  // Meshes keep their names, materials, triangles, baked colours and UVs.
  std::map<std::string, const sim::Mesh*> by_name;
  for (const auto& m : back.meshes) by_name[m.name] = &m;
  ASSERT_EQ(by_name.size(), src.meshes.size());
  for (const auto& m : src.meshes) {
    ASSERT_TRUE(by_name.count(m.name)) << m.name;
    const sim::Mesh& r = *by_name[m.name];
    EXPECT_EQ(back.materials[static_cast<size_t>(r.material)].name, src.materials[static_cast<size_t>(m.material)].name);
    EXPECT_EQ(r.triangleCount(), m.triangleCount());
    ASSERT_EQ(r.colors.size(), r.positions.size());
    ASSERT_EQ(r.uvs.size(), r.positions.size());
    // Compare the attributes of the first triangle's first vertex.
    const uint32_t i0 = m.indices[0], j0 = r.indices[0];
    EXPECT_LT((r.positions[j0] - m.positions[i0]).norm(), 1e-6f);
    EXPECT_LT((r.colors[j0] - m.colors[i0]).norm(), 1e-5f);
    EXPECT_LT((r.uvs[j0] - m.uvs[i0]).norm(), 1e-5f) << m.name;
  }
}

TEST(MeshExporter, UnwritablePathNamesIt) {
  const sim::Scene s = scenes::generateHome(5, "x").scene;
  try {
    scenes::writeGlb(s, "/nonexistent_dir_navbench/x.glb");
    FAIL() << "expected navbench::Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent_dir_navbench/x.glb"), std::string::npos) << e.what();
  }
}

TEST(MeshExporter, InvalidSceneIsRejected) {
  sim::Scene s = scenes::generateHome(5, "x").scene;
  s.meshes[0].positions[0].x() = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(scenes::encodeGlb(s), Error);
}
