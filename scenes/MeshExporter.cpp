#include "scenes/MeshExporter.h"

#include "core/Error.h"

#include <assimp/Exporter.hpp>
#include <assimp/material.h>
#include <assimp/scene.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>

namespace navbench::scenes {
namespace fs = std::filesystem;
namespace {

aiTexture* pngTexture(const sim::Texture& tex) {
  cv::Mat bgr;
  cv::cvtColor(tex.rgb, bgr, cv::COLOR_RGB2BGR);
  std::vector<uchar> png;
  // Fixed compression level: identical bytes for identical pixels.
  if (!cv::imencode(".png", bgr, png, {cv::IMWRITE_PNG_COMPRESSION, 6})) {
    fail("cannot encode texture '{}' as PNG", tex.name);
  }
  auto* out = new aiTexture();
  out->mWidth = static_cast<unsigned>(png.size());  // compressed: width = byte count
  out->mHeight = 0;
  std::strcpy(out->achFormatHint, "png");
  out->mFilename = aiString(tex.name);
  auto* data = new aiTexel[(png.size() + sizeof(aiTexel) - 1) / sizeof(aiTexel)];
  std::memcpy(data, png.data(), png.size());
  out->pcData = data;
  return out;
}

aiMaterial* material(const sim::Material& m) {
  auto* out = new aiMaterial();
  aiString name(m.name);
  out->AddProperty(&name, AI_MATKEY_NAME);
  aiColor4D color(m.base_color.x(), m.base_color.y(), m.base_color.z(), 1.0f);
  out->AddProperty(&color, 1, AI_MATKEY_BASE_COLOR);
  out->AddProperty(&color, 1, AI_MATKEY_COLOR_DIFFUSE);
  if (m.texture >= 0) {
    // "*N" names the N-th embedded texture (assimp's convention).
    aiString ref("*" + std::to_string(m.texture));
    out->AddProperty(&ref, AI_MATKEY_TEXTURE(aiTextureType_BASE_COLOR, 0));
    out->AddProperty(&ref, AI_MATKEY_TEXTURE(aiTextureType_DIFFUSE, 0));
  }
  return out;
}

aiMesh* mesh(const sim::Mesh& m, unsigned material_index) {
  auto* out = new aiMesh();
  out->mName = aiString(m.name);
  out->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
  out->mMaterialIndex = material_index;
  const auto n = static_cast<unsigned>(m.positions.size());
  out->mNumVertices = n;
  out->mVertices = new aiVector3D[n];
  for (unsigned i = 0; i < n; ++i) out->mVertices[i] = {m.positions[i].x(), m.positions[i].y(), m.positions[i].z()};
  if (!m.normals.empty()) {
    out->mNormals = new aiVector3D[n];
    for (unsigned i = 0; i < n; ++i) out->mNormals[i] = {m.normals[i].x(), m.normals[i].y(), m.normals[i].z()};
  }
  if (!m.uvs.empty()) {
    out->mTextureCoords[0] = new aiVector3D[n];
    out->mNumUVComponents[0] = 2;
    for (unsigned i = 0; i < n; ++i) out->mTextureCoords[0][i] = {m.uvs[i].x(), m.uvs[i].y(), 0.0f};
  }
  if (!m.colors.empty()) {
    out->mColors[0] = new aiColor4D[n];
    for (unsigned i = 0; i < n; ++i) out->mColors[0][i] = {m.colors[i].x(), m.colors[i].y(), m.colors[i].z(), 1.0f};
  }
  const auto faces = static_cast<unsigned>(m.triangleCount());
  out->mNumFaces = faces;
  out->mFaces = new aiFace[faces];
  for (unsigned f = 0; f < faces; ++f) {
    out->mFaces[f].mNumIndices = 3;
    out->mFaces[f].mIndices = new unsigned[3]{m.indices[3 * f], m.indices[3 * f + 1], m.indices[3 * f + 2]};
  }
  return out;
}

/// Builds an aiScene that owns copies of everything (aiScene's destructor frees it).
std::unique_ptr<aiScene> toAssimp(const sim::Scene& scene) {
  auto ai = std::make_unique<aiScene>();
  ai->mRootNode = new aiNode(scene.name.empty() ? "scene" : scene.name);

  ai->mNumTextures = static_cast<unsigned>(scene.textures.size());
  ai->mTextures = new aiTexture*[ai->mNumTextures > 0 ? ai->mNumTextures : 1];
  for (unsigned i = 0; i < ai->mNumTextures; ++i) ai->mTextures[i] = pngTexture(scene.textures[i]);

  // Meshes with material -1 get a trailing plain white material.
  bool need_default = false;
  for (const auto& m : scene.meshes) need_default |= m.material < 0;
  const auto default_material = static_cast<unsigned>(scene.materials.size());
  ai->mNumMaterials = default_material + (need_default ? 1 : 0);
  ai->mMaterials = new aiMaterial*[ai->mNumMaterials > 0 ? ai->mNumMaterials : 1];
  for (unsigned i = 0; i < default_material; ++i) ai->mMaterials[i] = material(scene.materials[i]);
  if (need_default) ai->mMaterials[default_material] = material({"default", Eigen::Vector3f::Ones(), -1});

  std::vector<const sim::Mesh*> kept;
  for (const auto& m : scene.meshes) {
    if (m.triangleCount() > 0) kept.push_back(&m);
  }
  ai->mNumMeshes = static_cast<unsigned>(kept.size());
  ai->mMeshes = new aiMesh*[ai->mNumMeshes];
  ai->mRootNode->mNumChildren = ai->mNumMeshes;
  ai->mRootNode->mChildren = new aiNode*[ai->mNumMeshes];
  for (unsigned i = 0; i < ai->mNumMeshes; ++i) {
    const sim::Mesh& m = *kept[i];
    ai->mMeshes[i] = mesh(m, m.material < 0 ? default_material : static_cast<unsigned>(m.material));
    // One node per mesh keeps each mesh a separate glTF mesh (and name).
    auto* node = new aiNode(m.name);
    node->mParent = ai->mRootNode;
    node->mNumMeshes = 1;
    node->mMeshes = new unsigned[1]{i};
    ai->mRootNode->mChildren[i] = node;
  }
  return ai;
}

}  // namespace

std::vector<uint8_t> encodeGlb(const sim::Scene& scene) {
  scene.validate();
  std::unique_ptr<aiScene> ai = toAssimp(scene);
  Assimp::Exporter exporter;
  const aiExportDataBlob* blob = exporter.ExportToBlob(ai.get(), "glb2");
  if (!blob) fail("cannot export scene '{}' as glb: {}", scene.name, exporter.GetErrorString());
  const auto* bytes = static_cast<const uint8_t*>(blob->data);
  return std::vector<uint8_t>(bytes, bytes + blob->size);
}

void writeGlb(const sim::Scene& scene, const std::string& path) {
  const std::vector<uint8_t> bytes = encodeGlb(scene);
  const fs::path target(path);
  const fs::path tmp = target.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) fail("cannot write scene file '{}'", path);
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    if (!out) fail("cannot write scene file '{}' (disk full?)", path);
  }
  std::error_code ec;
  fs::rename(tmp, target, ec);
  if (ec) fail("cannot move '{}' into place as '{}': {}", tmp.string(), path, ec.message());
}

}  // namespace navbench::scenes
