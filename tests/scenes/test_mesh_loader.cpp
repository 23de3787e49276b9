#include "scenes/MeshLoader.h"
#include "core/Error.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

using namespace navbench;
namespace fs = std::filesystem;

namespace {

fs::path tempDir() {
  fs::path d = fs::temp_directory_path() / ("navbench_loader_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

void writeText(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

// Two unit quads (4 triangles) spanning x in [0, 2], y in [0, 1], z = -3.
const char* kObj =
    "v 0 0 -3\nv 1 0 -3\nv 1 1 -3\nv 0 1 -3\nv 2 0 -3\nv 2 1 -3\n"
    "f 1 2 3\nf 1 3 4\nf 2 5 6\nf 2 6 3\n";

// glTF with one triangle, buffer embedded as a base64 data URI: positions
// (0,0,0) (1,0,0) (0,2,0) as float32 then indices 0 1 2 as uint16 (+2 pad).
std::string gltfTriangle() {
  return R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],)"
         R"("nodes":[{"mesh":0,"translation":[0,0,5]}],)"
         R"("meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":1}]}],)"
         R"("buffers":[{"byteLength":44,"uri":"data:application/octet-stream;base64,)"
         R"(AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAAEAAAAAAAAABAAIAAAA="}],)"
         R"("bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":36},{"buffer":0,"byteOffset":36,"byteLength":6}],)"
         R"("accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,2,0]},)"
         R"({"bufferView":1,"componentType":5123,"count":3,"type":"SCALAR"}]})";
}

void expectErrorMentions(const std::string& path, const std::string& needle) {
  try {
    scenes::loadScene(path);
    FAIL() << "expected navbench::Error for " << path;
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(MeshLoader, ObjTriangleCountAndBounds) {
  const fs::path p = tempDir() / "quads.obj";
  writeText(p, kObj);
  const sim::Scene s = scenes::loadScene(p.string());
  EXPECT_EQ(s.triangleCount(), 4u);
  const sim::Aabb b = s.bounds();
  EXPECT_FLOAT_EQ(b.min.x(), 0.0f);
  EXPECT_FLOAT_EQ(b.max.x(), 2.0f);
  EXPECT_FLOAT_EQ(b.max.y(), 1.0f);
  EXPECT_FLOAT_EQ(b.min.z(), -3.0f);
  EXPECT_EQ(s.name, "quads");
}

TEST(MeshLoader, GltfAppliesNodeTransform) {
  const fs::path p = tempDir() / "tri.gltf";
  writeText(p, gltfTriangle());
  const sim::Scene s = scenes::loadScene(p.string());
  EXPECT_EQ(s.triangleCount(), 1u);
  const sim::Aabb b = s.bounds();
  EXPECT_FLOAT_EQ(b.max.y(), 2.0f);
  EXPECT_FLOAT_EQ(b.min.z(), 5.0f);  // node translation baked in
  EXPECT_FLOAT_EQ(b.max.z(), 5.0f);
}

TEST(MeshLoader, ZUpConvertsToYUp) {
  const fs::path p = tempDir() / "tri_z.gltf";
  writeText(p, gltfTriangle());
  const sim::Scene s = scenes::loadScene(p.string(), scenes::UpAxis::Z);
  const sim::Aabb b = s.bounds();
  // (x, y, z) -> (x, z, -y): y in [0, 2] becomes z in [-2, 0]; z = 5 becomes y = 5.
  EXPECT_FLOAT_EQ(b.min.z(), -2.0f);
  EXPECT_FLOAT_EQ(b.max.z(), 0.0f);
  EXPECT_FLOAT_EQ(b.min.y(), 5.0f);
}

TEST(MeshLoader, HabitatSimpleRoomIsZUp) {
  const std::string path = std::string(NAVBENCH_TEST_DATA) + "/external/simple_room.glb";
  const sim::Scene s = scenes::loadScene(path, scenes::UpAxis::Z);
  EXPECT_EQ(s.triangleCount(), 84u);
  const sim::Aabb b = s.bounds();
  // Z from -0.06 to 2.15 m in the file becomes height.
  EXPECT_NEAR(b.min.y(), -0.06f, 0.02f);
  EXPECT_NEAR(b.max.y(), 2.15f, 0.02f);
  EXPECT_NEAR(b.size().x(), 10.5f, 0.5f);
}

TEST(MeshLoader, ExternalGameLevelIsYUp) {
  const std::string path = std::string(NAVBENCH_TEST_DATA) + "/external/nav_test.obj";
  const sim::Scene s = scenes::loadScene(path);
  EXPECT_EQ(s.triangleCount(), 1612u);
  EXPECT_GT(s.bounds().size().x(), 80.0f);
}

TEST(MeshLoader, MissingFile) { expectErrorMentions("/nonexistent/room.glb", "/nonexistent/room.glb"); }

TEST(MeshLoader, EmptyFile) {
  const fs::path p = tempDir() / "empty.obj";
  writeText(p, "");
  expectErrorMentions(p.string(), "empty");
}

TEST(MeshLoader, CorruptGlb) {
  const fs::path p = tempDir() / "corrupt.glb";
  writeText(p, "glTF\x02\x00\x00\x00garbage that is not a glb container at all");
  expectErrorMentions(p.string(), p.string());
}

TEST(MeshLoader, NoTriangles) {
  const fs::path p = tempDir() / "points.obj";
  writeText(p, "v 0 0 0\nv 1 0 0\n");
  expectErrorMentions(p.string(), p.string());
}

TEST(MeshLoader, NaNVertex) {
  const fs::path p = tempDir() / "nan.obj";
  writeText(p, "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n");
  expectErrorMentions(p.string(), "not finite");
}
