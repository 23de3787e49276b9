#include "sim/Renderer.h"

#include "sim/EglContext.h"
#include "core/Error.h"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/glcorearb.h>

#include <Eigen/Geometry>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <unordered_map>
#include <vector>

// How it is fast on llvmpipe, where triangles (not pixels) dominate at small
// sizes:
//  - every texture is a layer of one texture array (resized to a common
//    size) and the layer is a vertex attribute, so materials need no state
//    change: all meshes are merged and cut at upload into spatial chunks of at
//    most kChunkTriangles, each with its own VAO/VBO/EBO and bounds. On
//    llvmpipe a draw call costs tens of microseconds, so few large chunks beat
//    one draw per (room, material): 71 draws -> 8 took a generated home from
//    1.5 to ~0.5 ms per 128x128 frame. Frustum culling drops chunks the
//    camera cannot see; back faces are culled by GL;
//  - base colour is baked into the vertex colour; chunks are drawn front to
//    back so the early depth test rejects hidden fragments;
//  - the fragment shader writes linear depth (clip w = distance along the
//    optical axis) to an R32F attachment, so both RGB and depth are read with
//    one glReadPixels each, straight into the caller's Mats, with no CPU pass;
//  - the projection flips Y (and the front-face winding with it) so GL's
//    bottom-up rows come out top row first without a CPU flip.
//
// LP_NUM_THREADS (llvmpipe rasterizer threads; navbench sets it only when the
// user has not): see lpNumThreadsFor() in EglContext.cpp for the figures.

namespace navbench::sim {
namespace {

constexpr size_t kChunkTriangles = 256;  // split chunks above this (sweep: see the note above)
constexpr int kMaxLayerSize = 2048;      // texture array layers are at most this many pixels a side
constexpr size_t kMaxTextureBytes = size_t(512) << 20;  // layers shrink until the array fits
constexpr float kChunkMinExtent = 1.0f;   // meters; do not split smaller boxes

const char* const kVertexShader = R"(#version 330 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec2 a_uv;
layout(location = 2) in vec3 a_color;
layout(location = 3) in float a_layer;
uniform mat4 u_view_proj;
out vec2 v_uv;
out vec3 v_color;
flat out float v_layer;
out float v_depth;
void main() {
  gl_Position = u_view_proj * vec4(a_position, 1.0);
  // Scene uvs have v up (OpenGL/assimp convention); textures are stored top row first.
  v_uv = vec2(a_uv.x, 1.0 - a_uv.y);
  v_color = a_color;
  v_layer = a_layer;
  v_depth = gl_Position.w;  // distance along the optical axis, meters
}
)";

const char* const kFragmentShader = R"(#version 330 core
in vec2 v_uv;
in vec3 v_color;
flat in float v_layer;
in float v_depth;
uniform sampler2DArray u_textures;
layout(location = 0) out vec4 out_color;
layout(location = 1) out float out_depth;
void main() {
  out_color = vec4(texture(u_textures, vec3(v_uv, v_layer)).rgb * v_color, 1.0);
  out_depth = v_depth;
}
)";

/// Interleaved vertex as uploaded: 28 bytes.
struct GpuVertex {
  float position[3];
  float uv[2];
  uint8_t color[4];
  float layer;  // texture array layer, 0 = white
};

/// One triangle of the scene: mesh index and triangle index in that mesh.
struct TriRef {
  uint32_t mesh;
  uint32_t tri;
  bool operator<(const TriRef& o) const { return mesh < o.mesh || (mesh == o.mesh && tri < o.tri); }
};

/// A drawable piece of a mesh.
struct Chunk {
  GLuint vao = 0, vbo = 0, ebo = 0;
  GLsizei index_count = 0;
  GLenum index_type = GL_UNSIGNED_INT;
  Aabb bounds;
  size_t triangles = 0;
};

uint8_t toByte(float v) {
  return static_cast<uint8_t>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f));
}

GLuint compileShader(GLenum type, const char* source) {
  GLuint s = glCreateShader(type);
  glShaderSource(s, 1, &source, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048] = {0};
    glGetShaderInfoLog(s, sizeof(log), nullptr, log);
    fail("renderer: shader does not compile: {}", log);
  }
  return s;
}

GLuint linkProgram() {
  GLuint vs = compileShader(GL_VERTEX_SHADER, kVertexShader);
  GLuint fs = compileShader(GL_FRAGMENT_SHADER, kFragmentShader);
  GLuint p = glCreateProgram();
  glAttachShader(p, vs);
  glAttachShader(p, fs);
  glLinkProgram(p);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = 0;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[2048] = {0};
    glGetProgramInfoLog(p, sizeof(log), nullptr, log);
    fail("renderer: shader program does not link: {}", log);
  }
  return p;
}

/// Frustum planes (a, b, c, d), inside where a x + b y + c z + d >= 0,
/// extracted from a view-projection matrix.
std::array<Eigen::Vector4f, 6> frustumPlanes(const Eigen::Matrix4f& m) {
  const Eigen::Vector4f r0 = m.row(0), r1 = m.row(1), r2 = m.row(2), r3 = m.row(3);
  return {r3 + r0, r3 - r0, r3 + r1, r3 - r1, r3 + r2, r3 - r2};
}

bool boxVisible(const std::array<Eigen::Vector4f, 6>& planes, const Aabb& box) {
  for (const auto& p : planes) {
    // The box corner furthest along the plane normal.
    const Eigen::Vector3f corner((p.x() >= 0) ? box.max.x() : box.min.x(),
                                 (p.y() >= 0) ? box.max.y() : box.min.y(),
                                 (p.z() >= 0) ? box.max.z() : box.min.z());
    if (p.head<3>().dot(corner) + p.w() < 0.0f) return false;
  }
  return true;
}

float squaredDistance(const Aabb& box, const Eigen::Vector3f& p) {
  const Eigen::Vector3f d = (box.min - p).cwiseMax(p - box.max).cwiseMax(0.0f);
  return d.squaredNorm();
}

}  // namespace

struct Renderer::Impl {
  CameraSpec camera;
  EglContext context;
  RenderStats stats;
  GLuint program = 0;
  GLint view_proj_location = -1;
  GLuint fbo = 0, color_rb = 0, depth_value_rb = 0, depth_rb = 0;
  GLuint texture_array = 0;  // layer 0 white, layer i+1 = Scene::textures[i]
  std::vector<Chunk> chunks;
  std::vector<std::pair<float, uint32_t>> visible;  // reused per frame
  Eigen::Matrix4f projection;

  Impl(const Scene& scene, const CameraSpec& cam) : camera(cam) {
    buildProjection();
    program = linkProgram();
    glUseProgram(program);
    view_proj_location = glGetUniformLocation(program, "u_view_proj");
    glUniform1i(glGetUniformLocation(program, "u_textures"), 0);
    makeFramebuffer();
    uploadTextures(scene);
    uploadMeshes(scene);

    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    // The flipped projection mirrors screen space, so counter-clockwise
    // (outward) faces arrive clockwise.
    glFrontFace(GL_CW);
    if (camera.cull_back_faces) {
      glEnable(GL_CULL_FACE);
      glCullFace(GL_BACK);
    }
    glViewport(0, 0, camera.width, camera.height);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glActiveTexture(GL_TEXTURE0);
    if (GLenum e = glGetError(); e != GL_NO_ERROR) {
      fail("renderer: OpenGL error 0x{:x} while uploading scene '{}'", e, scene.name);
    }
  }

  void buildProjection() {
    const CameraSpec& c = camera;
    const float tan_h = std::tan(degToRad(c.hfov_deg) * 0.5f);
    const float tan_v = tan_h * static_cast<float>(c.height) / static_cast<float>(c.width);
    const float n = c.near_m, f = c.far_m;
    projection.setZero();
    projection(0, 0) = 1.0f / tan_h;
    projection(1, 1) = -1.0f / tan_v;  // flipped: row 0 of the readback is the top of the image
    projection(2, 2) = -(f + n) / (f - n);
    projection(2, 3) = -2.0f * f * n / (f - n);
    projection(3, 2) = -1.0f;
  }

  void makeFramebuffer() {
    GLint max_size = 0;
    glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_size);
    if (camera.width > max_size || camera.height > max_size) {
      fail("renderer: camera {}x{} exceeds the GL limit of {} pixels per side", camera.width,
           camera.height, max_size);
    }
    glGenFramebuffers(1, &fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    auto attach = [&](GLuint& rb, GLenum format, GLenum attachment) {
      glGenRenderbuffers(1, &rb);
      glBindRenderbuffer(GL_RENDERBUFFER, rb);
      glRenderbufferStorage(GL_RENDERBUFFER, format, camera.width, camera.height);
      glFramebufferRenderbuffer(GL_FRAMEBUFFER, attachment, GL_RENDERBUFFER, rb);
    };
    attach(color_rb, GL_RGBA8, GL_COLOR_ATTACHMENT0);
    attach(depth_value_rb, GL_R32F, GL_COLOR_ATTACHMENT1);
    attach(depth_rb, GL_DEPTH_COMPONENT24, GL_DEPTH_ATTACHMENT);
    const GLenum buffers[] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
    glDrawBuffers(2, buffers);
    const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE) {
      fail("renderer: framebuffer {}x{} is incomplete (status 0x{:x})", camera.width, camera.height,
           status);
    }
  }

  void uploadTextures(const Scene& scene) {
    int size = 1;
    for (const Texture& tex : scene.textures) size = std::max({size, tex.rgb.cols, tex.rgb.rows});
    size = std::min(size, kMaxLayerSize);
    const size_t layers = scene.textures.size() + 1;
    while (size > 64 && static_cast<size_t>(size) * size * 3 * layers > kMaxTextureBytes) size /= 2;
    glGenTextures(1, &texture_array);
    glBindTexture(GL_TEXTURE_2D_ARRAY, texture_array);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexImage3D(GL_TEXTURE_2D_ARRAY, 0, GL_RGB8, size, size, static_cast<GLsizei>(layers), 0, GL_RGB,
                 GL_UNSIGNED_BYTE, nullptr);
    cv::Mat layer(size, size, CV_8UC3, cv::Scalar(255, 255, 255));
    for (size_t i = 0; i < layers; ++i) {
      if (i > 0) {
        const cv::Mat& src = scene.textures[i - 1].rgb;
        if (src.cols == size && src.rows == size) {
          src.copyTo(layer);
        } else {
          cv::resize(src, layer, cv::Size(size, size), 0, 0, src.cols > size ? cv::INTER_AREA : cv::INTER_LINEAR);
        }
      }
      glTexSubImage3D(GL_TEXTURE_2D_ARRAY, 0, 0, 0, static_cast<GLint>(i), size, size, 1, GL_RGB,
                      GL_UNSIGNED_BYTE, layer.data);
    }
    if (camera.mipmaps) glGenerateMipmap(GL_TEXTURE_2D_ARRAY);
    glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MIN_FILTER,
                    camera.mipmaps ? GL_LINEAR_MIPMAP_LINEAR : GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_WRAP_S, GL_REPEAT);
    glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_WRAP_T, GL_REPEAT);
  }

  void uploadMeshes(const Scene& scene) {
    std::vector<TriRef> tris;
    std::vector<Eigen::Vector3f> centroids;
    tris.reserve(scene.triangleCount());
    centroids.reserve(scene.triangleCount());
    for (uint32_t m = 0; m < scene.meshes.size(); ++m) {
      const Mesh& mesh = scene.meshes[m];
      for (uint32_t t = 0; t < mesh.triangleCount(); ++t) {
        const uint32_t* i = &mesh.indices[3 * t];
        tris.push_back({m, t});
        centroids.push_back((mesh.positions[i[0]] + mesh.positions[i[1]] + mesh.positions[i[2]]) / 3.0f);
      }
    }
    std::vector<uint32_t> order(tris.size());
    for (uint32_t k = 0; k < order.size(); ++k) order[k] = k;
    split(scene, tris, centroids, order.begin(), order.end());
  }

  using TriIt = std::vector<uint32_t>::iterator;

  // Recursively halves a triangle set at the centroid median of its longest
  // axis until a piece is small in triangles or in extent.
  void split(const Scene& scene, const std::vector<TriRef>& tris,
             const std::vector<Eigen::Vector3f>& centroids, TriIt begin, TriIt end) {
    const size_t n = static_cast<size_t>(end - begin);
    Aabb box;
    for (TriIt t = begin; t != end; ++t) box.extend(centroids[*t]);
    int axis = 0;
    box.size().maxCoeff(&axis);
    if (n <= kChunkTriangles || box.size()[axis] < kChunkMinExtent) {
      emitChunk(scene, tris, begin, end);
      return;
    }
    TriIt mid = begin + static_cast<long>(n / 2);
    std::nth_element(begin, mid, end, [&](uint32_t a, uint32_t b) {
      const float ca = centroids[a][axis], cb = centroids[b][axis];
      return ca < cb || (ca == cb && a < b);
    });
    split(scene, tris, centroids, begin, mid);
    split(scene, tris, centroids, mid, end);
  }

  void emitChunk(const Scene& scene, const std::vector<TriRef>& tris, TriIt begin, TriIt end) {
    // Compact the vertices this chunk uses (sorted triangle order keeps it deterministic).
    std::vector<TriRef> refs;
    refs.reserve(static_cast<size_t>(end - begin));
    for (TriIt t = begin; t != end; ++t) refs.push_back(tris[*t]);
    std::sort(refs.begin(), refs.end());
    std::unordered_map<uint64_t, uint32_t> remap;
    std::vector<GpuVertex> vertices;
    std::vector<uint32_t> indices;
    indices.reserve(refs.size() * 3);
    Chunk chunk;
    for (const TriRef& ref : refs) {
      const Mesh& mesh = scene.meshes[ref.mesh];
      Eigen::Vector3f base = Eigen::Vector3f::Ones();
      float layer = 0.0f;
      if (mesh.material >= 0) {
        const Material& mat = scene.materials[static_cast<size_t>(mesh.material)];
        base = mat.base_color;
        if (mat.texture >= 0) layer = static_cast<float>(mat.texture + 1);
      }
      for (int k = 0; k < 3; ++k) {
        const uint32_t src = mesh.indices[3 * ref.tri + static_cast<uint32_t>(k)];
        const uint64_t key = (static_cast<uint64_t>(ref.mesh) << 32) | src;
        auto [it, inserted] = remap.emplace(key, static_cast<uint32_t>(vertices.size()));
        if (inserted) {
          GpuVertex v{};
          const Eigen::Vector3f& p = mesh.positions[src];
          std::copy(p.data(), p.data() + 3, v.position);
          if (!mesh.uvs.empty()) {
            v.uv[0] = mesh.uvs[src].x();
            v.uv[1] = mesh.uvs[src].y();
          }
          const Eigen::Vector3f c =
              mesh.colors.empty() ? base : Eigen::Vector3f(mesh.colors[src].cwiseProduct(base));
          v.color[0] = toByte(c.x());
          v.color[1] = toByte(c.y());
          v.color[2] = toByte(c.z());
          v.color[3] = 255;
          v.layer = layer;
          vertices.push_back(v);
          chunk.bounds.extend(p);
        }
        indices.push_back(it->second);
      }
    }
    chunk.triangles = static_cast<size_t>(end - begin);
    chunk.index_count = static_cast<GLsizei>(indices.size());

    glGenVertexArrays(1, &chunk.vao);
    glBindVertexArray(chunk.vao);
    glGenBuffers(1, &chunk.vbo);
    glBindBuffer(GL_ARRAY_BUFFER, chunk.vbo);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(GpuVertex)),
                 vertices.data(), GL_STATIC_DRAW);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(GpuVertex),
                          reinterpret_cast<void*>(offsetof(GpuVertex, position)));
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 2, GL_FLOAT, GL_FALSE, sizeof(GpuVertex),
                          reinterpret_cast<void*>(offsetof(GpuVertex, uv)));
    glEnableVertexAttribArray(2);
    glVertexAttribPointer(2, 3, GL_UNSIGNED_BYTE, GL_TRUE, sizeof(GpuVertex),
                          reinterpret_cast<void*>(offsetof(GpuVertex, color)));
    glEnableVertexAttribArray(3);
    glVertexAttribPointer(3, 1, GL_FLOAT, GL_FALSE, sizeof(GpuVertex),
                          reinterpret_cast<void*>(offsetof(GpuVertex, layer)));
    glGenBuffers(1, &chunk.ebo);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, chunk.ebo);
    if (vertices.size() <= 65536) {
      // 16-bit indices halve index traffic; almost every chunk fits.
      std::vector<uint16_t> small(indices.begin(), indices.end());
      glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(small.size() * 2), small.data(),
                   GL_STATIC_DRAW);
      chunk.index_type = GL_UNSIGNED_SHORT;
    } else {
      glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(indices.size() * 4),
                   indices.data(), GL_STATIC_DRAW);
      chunk.index_type = GL_UNSIGNED_INT;
    }
    glBindVertexArray(0);
    chunks.push_back(chunk);
  }

  Eigen::Matrix4f viewProjection(const Eigen::Vector3f& eye, float yaw) const {
    // Camera-to-world rotation is a turn by yaw about +Y; the view matrix is its inverse.
    const Eigen::Matrix3f rot = Eigen::AngleAxisf(yaw, Eigen::Vector3f::UnitY()).toRotationMatrix();
    Eigen::Matrix4f view = Eigen::Matrix4f::Identity();
    view.topLeftCorner<3, 3>() = rot.transpose();
    view.topRightCorner<3, 1>() = -rot.transpose() * eye;
    return projection * view;
  }

  void render(const Eigen::Vector3f& eye, float yaw, cv::Mat* rgb, cv::Mat* depth) {
    const auto start = std::chrono::steady_clock::now();
    context.makeCurrent();
    const Eigen::Matrix4f view_proj = viewProjection(eye, yaw);
    glUniformMatrix4fv(view_proj_location, 1, GL_FALSE, view_proj.data());

    const GLfloat black[] = {0.0f, 0.0f, 0.0f, 1.0f};
    const GLfloat no_depth[] = {0.0f, 0.0f, 0.0f, 0.0f};
    const GLfloat far_depth = 1.0f;
    glClearBufferfv(GL_COLOR, 0, black);
    glClearBufferfv(GL_COLOR, 1, no_depth);
    glClearBufferfv(GL_DEPTH, 0, &far_depth);

    const auto planes = frustumPlanes(view_proj);
    visible.clear();
    for (uint32_t i = 0; i < chunks.size(); ++i) {
      if (boxVisible(planes, chunks[i].bounds)) {
        visible.emplace_back(squaredDistance(chunks[i].bounds, eye), i);
      }
    }
    std::sort(visible.begin(), visible.end());

    size_t triangles = 0;
    for (const auto& entry : visible) {
      const Chunk& c = chunks[entry.second];
      glBindVertexArray(c.vao);
      glDrawElements(GL_TRIANGLES, c.index_count, c.index_type, nullptr);
      triangles += c.triangles;
    }

    const int w = camera.width, h = camera.height;
    if (rgb != nullptr) {
      if (!rgb->isContinuous()) rgb->release();
      rgb->create(h, w, CV_8UC3);
      glReadBuffer(GL_COLOR_ATTACHMENT0);
      glReadPixels(0, 0, w, h, GL_RGB, GL_UNSIGNED_BYTE, rgb->data);
    }
    if (depth != nullptr) {
      if (!depth->isContinuous()) depth->release();
      depth->create(h, w, CV_32FC1);
      glReadBuffer(GL_COLOR_ATTACHMENT1);
      glReadPixels(0, 0, w, h, GL_RED, GL_FLOAT, depth->data);
    }
    if (rgb == nullptr && depth == nullptr) glFinish();

    stats.triangles_drawn = triangles;
    stats.meshes_drawn = visible.size();
    stats.render_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  }
};

namespace {

void checkCamera(const CameraSpec& c) {
  if (c.width <= 0 || c.height <= 0) fail("renderer: camera size {}x{} must be positive", c.width, c.height);
  if (!(c.hfov_deg > 0.0f && c.hfov_deg < 180.0f)) {
    fail("renderer: camera hfov_deg {} must be in (0, 180)", c.hfov_deg);
  }
  if (!(c.near_m > 0.0f && c.far_m > c.near_m && std::isfinite(c.far_m))) {
    fail("renderer: camera clip planes near {} / far {} must satisfy 0 < near < far", c.near_m,
         c.far_m);
  }
}

}  // namespace

Renderer::Renderer(const Scene& scene, CameraSpec camera) {
  checkCamera(camera);
  scene.validate();
  impl_ = std::make_unique<Impl>(scene, camera);
}

Renderer::~Renderer() = default;  // destroying the context frees its GL objects

void Renderer::planThreads(int share, const CameraSpec& camera) {
  planRendererThreads(share, static_cast<long>(camera.width) * camera.height);
}

const CameraSpec& Renderer::camera() const { return impl_->camera; }

void Renderer::render(const Eigen::Vector3f& eye, float yaw, cv::Mat* rgb, cv::Mat* depth) {
  if (!eye.allFinite() || !std::isfinite(yaw)) {
    fail("renderer: camera pose is not finite (eye {}, {}, {}; yaw {})", eye.x(), eye.y(), eye.z(),
         yaw);
  }
  impl_->render(eye, yaw, rgb, depth);
}

const RenderStats& Renderer::lastStats() const { return impl_->stats; }

std::string Renderer::backendInfo() const { return impl_->context.backendInfo(); }

}  // namespace navbench::sim
