#include "scenes/MeshLoader.h"

#include "core/Error.h"

#include <assimp/Importer.hpp>
#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <map>

namespace navbench::scenes {
namespace fs = std::filesystem;

UpAxis parseUpAxis(const std::string& text) {
  std::string t = text;
  std::transform(t.begin(), t.end(), t.begin(), [](unsigned char c) { return std::tolower(c); });
  if (t == "y") return UpAxis::Y;
  if (t == "z") return UpAxis::Z;
  fail("unknown up axis '{}' (expected y or z)", text);
}

namespace {

cv::Mat decodeTexture(const aiTexture* tex) {
  if (tex->mHeight == 0) {
    // Compressed (PNG/JPEG) bytes, mWidth is the byte count.
    cv::Mat bytes(1, static_cast<int>(tex->mWidth), CV_8UC1, const_cast<aiTexel*>(tex->pcData));
    cv::Mat bgr = cv::imdecode(bytes, cv::IMREAD_COLOR);
    if (bgr.empty()) return {};
    cv::Mat rgb;
    cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
    return rgb;
  }
  cv::Mat rgb(static_cast<int>(tex->mHeight), static_cast<int>(tex->mWidth), CV_8UC3);
  for (unsigned y = 0; y < tex->mHeight; ++y) {
    for (unsigned x = 0; x < tex->mWidth; ++x) {
      const aiTexel& t = tex->pcData[y * tex->mWidth + x];
      rgb.at<cv::Vec3b>(static_cast<int>(y), static_cast<int>(x)) = cv::Vec3b(t.r, t.g, t.b);
    }
  }
  return rgb;
}

class SceneBuilder {
 public:
  SceneBuilder(const aiScene* ai, const fs::path& file, UpAxis up) : ai_(ai), file_(file), up_(up) {}

  sim::Scene build() {
    scene_.name = file_.stem().string();
    scene_.source = file_.string();
    for (unsigned i = 0; i < ai_->mNumMaterials; ++i) scene_.materials.push_back(material(ai_->mMaterials[i], i));
    visit(ai_->mRootNode, aiMatrix4x4());
    return std::move(scene_);
  }

 private:
  Eigen::Vector3f toHabitat(const aiVector3D& v) const {
    if (up_ == UpAxis::Z) return {v.x, v.z, -v.y};
    return {v.x, v.y, v.z};
  }

  int texture(const aiString& ref) {
    const std::string key = ref.C_Str();
    if (auto it = texture_index_.find(key); it != texture_index_.end()) return it->second;
    cv::Mat rgb;
    if (const aiTexture* embedded = ai_->GetEmbeddedTexture(ref.C_Str())) {
      rgb = decodeTexture(embedded);
    } else {
      const fs::path path = file_.parent_path() / key;
      cv::Mat bgr = cv::imread(path.string(), cv::IMREAD_COLOR);
      if (!bgr.empty()) cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
    }
    int index = -1;
    if (!rgb.empty()) {
      index = static_cast<int>(scene_.textures.size());
      scene_.textures.push_back({key, rgb});
    }
    // A texture that cannot be read leaves the material untextured (its base
    // colour still shows), as viewers do; the scene stays usable.
    texture_index_[key] = index;
    return index;
  }

  sim::Material material(const aiMaterial* m, unsigned i) {
    sim::Material out;
    aiString name;
    out.name = m->Get(AI_MATKEY_NAME, name) == AI_SUCCESS ? name.C_Str() : fmt::format("material_{}", i);
    aiColor4D color;
    if (m->Get(AI_MATKEY_BASE_COLOR, color) == AI_SUCCESS ||
        m->Get(AI_MATKEY_COLOR_DIFFUSE, color) == AI_SUCCESS) {
      out.base_color = {color.r, color.g, color.b};
    }
    aiString tex;
    if (m->GetTexture(aiTextureType_BASE_COLOR, 0, &tex) == AI_SUCCESS ||
        m->GetTexture(aiTextureType_DIFFUSE, 0, &tex) == AI_SUCCESS) {
      out.texture = texture(tex);
    }
    return out;
  }

  void visit(const aiNode* node, const aiMatrix4x4& parent) {
    const aiMatrix4x4 world = parent * node->mTransformation;
    aiMatrix3x3 normal_matrix(world);
    normal_matrix.Inverse().Transpose();
    for (unsigned k = 0; k < node->mNumMeshes; ++k) {
      const aiMesh* am = ai_->mMeshes[node->mMeshes[k]];
      if (!(am->mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) continue;
      sim::Mesh mesh;
      mesh.name = am->mName.length ? am->mName.C_Str() : fmt::format("mesh_{}", node->mMeshes[k]);
      mesh.material = static_cast<int>(am->mMaterialIndex) < static_cast<int>(scene_.materials.size())
                          ? static_cast<int>(am->mMaterialIndex)
                          : -1;
      mesh.positions.reserve(am->mNumVertices);
      for (unsigned v = 0; v < am->mNumVertices; ++v) {
        mesh.positions.push_back(toHabitat(world * am->mVertices[v]));
        if (am->HasNormals()) {
          aiVector3D n = normal_matrix * am->mNormals[v];
          n.NormalizeSafe();
          mesh.normals.push_back(toHabitat(n));
        }
        if (am->HasTextureCoords(0)) {
          mesh.uvs.emplace_back(am->mTextureCoords[0][v].x, am->mTextureCoords[0][v].y);
        }
        if (am->HasVertexColors(0)) {
          const aiColor4D& c = am->mColors[0][v];
          mesh.colors.emplace_back(c.r, c.g, c.b);
        }
      }
      for (unsigned f = 0; f < am->mNumFaces; ++f) {
        const aiFace& face = am->mFaces[f];
        if (face.mNumIndices != 3) continue;  // points/lines left by triangulation
        mesh.indices.insert(mesh.indices.end(), face.mIndices, face.mIndices + 3);
      }
      if (!mesh.indices.empty()) scene_.meshes.push_back(std::move(mesh));
    }
    for (unsigned c = 0; c < node->mNumChildren; ++c) visit(node->mChildren[c], world);
  }

  const aiScene* ai_;
  fs::path file_;
  UpAxis up_;
  sim::Scene scene_;
  std::map<std::string, int> texture_index_;
};

/// assimp's PLY reader can loop forever on a header whose lines are not
/// text (fuzzing found one: a control byte where a newline was), so a PLY
/// header is checked here first: "ply", then lines of printable ASCII that
/// PLY knows, up to end_header.
void checkPlyHeader(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  for (size_t n = 1; std::getline(in, line) && n <= 100000; ++n) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    for (const unsigned char c : line)
      if ((c < 0x20 && c != '\t') || c > 0x7e) fail("scene file '{}': line {} of its PLY header is not text", path, n);
    if (n == 1) {
      if (line != "ply") fail("scene file '{}' is not a PLY file (its first line is not 'ply')", path);
      continue;
    }
    const std::string word = line.substr(0, line.find_first_of(" \t"));
    if (word == "end_header") return;
    if (word != "format" && word != "element" && word != "property" && word != "comment" && word != "obj_info")
      fail("scene file '{}': line {} of its PLY header starts with '{}'", path, n, word);
  }
  fail("scene file '{}': its PLY header has no end_header line", path);
}

bool looksLikePly(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext == ".ply") return true;
  char magic[3] = {};
  std::ifstream(path, std::ios::binary).read(magic, 3);
  return std::string(magic, 3) == "ply";
}

}  // namespace

sim::Scene loadScene(const std::string& path, UpAxis up) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) fail("scene file '{}' does not exist or is not a file", path);
  if (fs::file_size(path, ec) == 0) fail("scene file '{}' is empty", path);
  if (looksLikePly(path)) checkPlyHeader(path);

  Assimp::Importer importer;
  // Read and validated first, post-processed after: an importer can leave a
  // mesh's primitive types at odds with its faces (fuzzing found PLY files
  // that do), and assimp's triangulation then aborts the process on an
  // assertion. The types are recomputed from the faces in between.
  // No aiProcess_ValidateDataStructure-free shortcuts: corrupt files must fail here.
  const aiScene* ai = importer.ReadFile(path, aiProcess_ValidateDataStructure);
  if (!ai || (ai->mFlags & AI_SCENE_FLAGS_INCOMPLETE) || !ai->mRootNode) {
    fail("cannot load scene '{}': {}", path, importer.GetErrorString());
  }
  for (unsigned m = 0; m < ai->mNumMeshes; ++m) {
    aiMesh* mesh = ai->mMeshes[m];  // the importer's own scene, still to be post-processed
    unsigned types = 0;
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const unsigned n = mesh->mFaces[f].mNumIndices;
      if (n == 0) fail("cannot load scene '{}': mesh {} has a face without vertices", path, m);
      types |= n == 1 ? aiPrimitiveType_POINT : n == 2 ? aiPrimitiveType_LINE : n == 3 ? aiPrimitiveType_TRIANGLE
                                                                                       : aiPrimitiveType_POLYGON;
    }
    mesh->mPrimitiveTypes = types;
  }
  ai = importer.ApplyPostProcessing(aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                    aiProcess_ValidateDataStructure | aiProcess_SortByPType);
  if (!ai || (ai->mFlags & AI_SCENE_FLAGS_INCOMPLETE) || !ai->mRootNode) {
    fail("cannot load scene '{}': {}", path, importer.GetErrorString());
  }
  sim::Scene scene = SceneBuilder(ai, path, up).build();
  scene.validate();
  return scene;
}

}  // namespace navbench::scenes
