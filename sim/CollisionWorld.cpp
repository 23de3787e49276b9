#include "sim/CollisionWorld.h"

#include "core/Error.h"

#include <BulletCollision/CollisionShapes/btBvhTriangleMeshShape.h>
#include <BulletCollision/CollisionShapes/btCylinderShape.h>
#include <BulletCollision/CollisionShapes/btTriangleIndexVertexArray.h>
#include <BulletCollision/CollisionShapes/btTriangleShape.h>
#include <BulletCollision/NarrowPhaseCollision/btGjkEpaPenetrationDepthSolver.h>
#include <BulletCollision/NarrowPhaseCollision/btGjkPairDetector.h>
#include <BulletCollision/NarrowPhaseCollision/btPointCollector.h>
#include <BulletCollision/NarrowPhaseCollision/btRaycastCallback.h>
#include <BulletCollision/NarrowPhaseCollision/btVoronoiSimplexSolver.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

// Thread safety: every query below calls the BVH shape's own traversal
// (performRaycast / performConvexcast / processAllTriangles) with callbacks and
// solvers that live on the caller's stack. Those traversals only read the BVH
// and the vertex arrays; no btCollisionWorld or broadphase (whose ray/sweep
// stacks are mutable) is involved, so concurrent const calls are safe.

namespace navbench::sim {

namespace {

// Moves sweep a body kSkin fatter than the agent, so the agent keeps at least
// ~kSkin (meters) from whatever stopped it even when the sweep reports a
// contact slightly late (Bullet's convex cast is accurate to about 1 mm).
constexpr float kSkin = 0.005f;
// The fat body stops this far (along the contact normal) before its contact.
// Bullet reports a sweep that starts within ~1-2 mm of a surface as a hit at
// once, which would block sliding along that wall; 3 mm keeps slides free.
constexpr float kBackoff = 0.003f;
// Rounding of the body's rims; Bullet's GJK wants a non-zero margin. It is
// inside the body's nominal radius/height, so walls are met at `radius`.
constexpr float kBodyMargin = 0.02f;
// A body overlapping geometry by less than this still counts as free (float
// noise of the distance query), far below kSkin so moves never come this close.
constexpr float kOverlapTolerance = 1e-4f;
// Sweep/slide rounds per move: a corner needs two, a ramp a few more.
constexpr int kMaxIterations = 6;
// Contact normals with at least this up component are walkable (ramps up to
// ~60 degrees): the agent climbs them instead of sliding.
constexpr float kWalkableNormalY = 0.5f;
constexpr float kTiny = 1e-6f;
// Length of the upward ray of the inside test (meters): beyond any ceiling.
constexpr float kUpRay = 1000.0f;

btVector3 toBt(const Eigen::Vector3f& v) { return btVector3(v.x(), v.y(), v.z()); }
Eigen::Vector3f toEigen(const btVector3& v) { return Eigen::Vector3f(v.x(), v.y(), v.z()); }
Eigen::Vector3f horizontal(const Eigen::Vector3f& v) { return Eigen::Vector3f(v.x(), 0.0f, v.z()); }

// Closest ray hit over the mesh triangles (both faces).
struct ClosestRay : btTriangleRaycastCallback {
  using btTriangleRaycastCallback::btTriangleRaycastCallback;
  bool hit = false;
  btVector3 normal{0, 0, 0};  // the triangle's own (counter-clockwise) normal, unflipped
  btScalar reportHit(const btVector3& n, btScalar fraction, int, int) override {
    if (fraction < m_hitFraction) {
      m_hitFraction = fraction;
      normal = n;
      hit = true;
    }
    return m_hitFraction;
  }
};

// Earliest contact of the swept body over the mesh triangles.
struct ClosestSweep : btTriangleConvexcastCallback {
  using btTriangleConvexcastCallback::btTriangleConvexcastCallback;
  bool hit = false;
  btVector3 normal{0, 0, 0};
  btScalar reportHit(const btVector3& n, const btVector3&, btScalar fraction, int, int) override {
    if (fraction < m_hitFraction) {
      m_hitFraction = fraction;
      normal = n;
      hit = true;
    }
    return m_hitFraction;
  }
};

// Signed-distance test of the body against each triangle near it; stops
// testing after the first overlap.
struct OverlapTest : btTriangleCallback {
  const btConvexShape* body;
  btTransform bodyXf;
  bool overlap = false;

  OverlapTest(const btConvexShape* b, const btTransform& xf) : body(b), bodyXf(xf) {}

  void processTriangle(btVector3* tri, int, int) override {
    if (overlap) return;
    btTriangleShape triangle(tri[0], tri[1], tri[2]);
    triangle.setMargin(0.0f);
    btVoronoiSimplexSolver simplex;
    btGjkEpaPenetrationDepthSolver epa;
    btGjkPairDetector gjk(body, &triangle, &simplex, &epa);
    btGjkPairDetector::ClosestPointInput in;
    in.m_transformA = bodyXf;
    in.m_transformB.setIdentity();
    btPointCollector out;
    gjk.getClosestPoints(in, out, nullptr);
    // No answer only happens for degenerate touching configurations; count
    // it as an overlap so a doubtful pose is never called free.
    if (!out.m_hasResult || out.m_distance < -kOverlapTolerance) overlap = true;
  }
};

}  // namespace

struct CollisionWorld::Impl {
  AgentShape agent;
  std::vector<btScalar> vertices;  // xyz per vertex, all meshes concatenated
  std::vector<int> indices;        // three per non-degenerate triangle
  std::unique_ptr<btTriangleIndexVertexArray> meshInterface;
  std::unique_ptr<btBvhTriangleMeshShape> shape;
  std::unique_ptr<btCylinderShape> body;       // from max_climb above the feet to the head
  std::unique_ptr<btCylinderShape> sweepBody;  // the same, kSkin wider, for moves
  float bodyCentre = 0.0f;                 // meters above the feet

  btTransform bodyAt(const Eigen::Vector3f& feet) const {
    btTransform xf;
    xf.setIdentity();
    xf.setOrigin(btVector3(feet.x(), feet.y() + bodyCentre, feet.z()));
    return xf;
  }

  // Fraction in [0, 1] of the segment before the first hit, or nullopt.
  std::optional<float> rayFraction(const btVector3& from, const btVector3& to) const {
    ClosestRay cb(from, to);
    shape->performRaycast(&cb, from, to);
    if (!cb.hit) return std::nullopt;
    return static_cast<float>(cb.m_hitFraction);
  }

  // A body wholly inside a closed object (a pillar, a thick wall) touches no
  // triangle, so look up from the body's base: the first surface above seen
  // from behind (its front faces up, away from us) means we are inside it.
  // Relies on outward-facing (counter-clockwise) triangles, as rendered.
  bool insideSolid(const Eigen::Vector3f& feet) const {
    const btVector3 from(feet.x(), feet.y() + agent.max_climb, feet.z());
    const btVector3 to = from + btVector3(0, kUpRay, 0);
    ClosestRay cb(from, to, btTriangleRaycastCallback::kF_KeepUnflippedNormal);
    shape->performRaycast(&cb, from, to);
    return cb.hit && cb.normal.y() > 0.0f;
  }

  bool isFree(const Eigen::Vector3f& feet) const {
    if (insideSolid(feet)) return false;
    const btTransform xf = bodyAt(feet);
    btVector3 lo, hi;
    body->getAabb(xf, lo, hi);
    OverlapTest test(body.get(), xf);
    shape->processAllTriangles(&test, lo, hi);
    return !test.overlap;
  }

  // Feet height of the floor under `at`, searched from max_climb above to
  // max_climb below `at`; nullopt when there is none in that band.
  std::optional<float> floorNear(const Eigen::Vector3f& at) const {
    const float top = at.y() + agent.max_climb;
    const float bottom = at.y() - agent.max_climb;
    const auto f = rayFraction(btVector3(at.x(), top, at.z()), btVector3(at.x(), bottom, at.z()));
    if (!f) return std::nullopt;
    return top + (bottom - top) * *f;
  }

  struct Sweep {
    bool hit = false;
    float fraction = 1.0f;
    Eigen::Vector3f normal = Eigen::Vector3f::Zero();
  };

  Sweep sweep(const Eigen::Vector3f& feet, const Eigen::Vector3f& delta) const {
    const btTransform from = bodyAt(feet);
    btTransform to = from;
    to.setOrigin(from.getOrigin() + toBt(delta));
    btTransform identity;
    identity.setIdentity();
    ClosestSweep cb(sweepBody.get(), from, to, identity, shape->getMargin());
    cb.m_allowedPenetration = 0.0f;
    btVector3 lo, hi;
    sweepBody->getAabb(identity, lo, hi);
    shape->performConvexcast(&cb, from.getOrigin(), to.getOrigin(), lo, hi);
    Sweep s;
    if (cb.hit) {
      s.hit = true;
      s.fraction = std::clamp(static_cast<float>(cb.m_hitFraction), 0.0f, 1.0f);
      s.normal = toEigen(cb.normal);
    }
    return s;
  }
};

CollisionWorld::CollisionWorld(const Scene& scene, AgentShape agent) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  if (!(agent.radius > 0.0f) || !(agent.max_climb >= 0.0f) ||
      !(agent.height > agent.max_climb + 2.0f * kBodyMargin) || !std::isfinite(agent.height)) {
    fail("CollisionWorld: bad agent shape (height {}, radius {}, max_climb {})", agent.height,
         agent.radius, agent.max_climb);
  }
  m.agent = agent;
  m.vertices.reserve(scene.vertexCount() * 3);
  m.indices.reserve(scene.triangleCount() * 3);
  int base = 0;
  for (const Mesh& mesh : scene.meshes) {
    for (const Eigen::Vector3f& p : mesh.positions) {
      if (!p.allFinite()) fail("{}: mesh '{}' has a non-finite vertex", scene.source, mesh.name);
      m.vertices.insert(m.vertices.end(), {p.x(), p.y(), p.z()});
    }
    for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
      const uint32_t a = mesh.indices[t], b = mesh.indices[t + 1], c = mesh.indices[t + 2];
      if (a >= mesh.positions.size() || b >= mesh.positions.size() || c >= mesh.positions.size()) {
        fail("{}: mesh '{}' index out of range", scene.source, mesh.name);
      }
      // Zero-area triangles add nothing to collision and upset GJK.
      const Eigen::Vector3f n =
          (mesh.positions[b] - mesh.positions[a]).cross(mesh.positions[c] - mesh.positions[a]);
      if (n.squaredNorm() < 1e-14f) continue;
      m.indices.insert(m.indices.end(), {base + static_cast<int>(a), base + static_cast<int>(b),
                                         base + static_cast<int>(c)});
    }
    base += static_cast<int>(mesh.positions.size());
  }
  if (m.indices.empty()) fail("{}: scene has no triangles to collide with", scene.source);

  btIndexedMesh part;
  part.m_numTriangles = static_cast<int>(m.indices.size() / 3);
  part.m_triangleIndexBase = reinterpret_cast<const unsigned char*>(m.indices.data());
  part.m_triangleIndexStride = 3 * sizeof(int);
  part.m_numVertices = static_cast<int>(m.vertices.size() / 3);
  part.m_vertexBase = reinterpret_cast<const unsigned char*>(m.vertices.data());
  part.m_vertexStride = 3 * sizeof(btScalar);
  part.m_indexType = PHY_INTEGER;
  part.m_vertexType = PHY_FLOAT;
  m.meshInterface = std::make_unique<btTriangleIndexVertexArray>();
  m.meshInterface->addIndexedMesh(part, PHY_INTEGER);
  // The quantized BVH addresses at most 2^21 triangles per part.
  const bool quantized = part.m_numTriangles < (1 << 21);
  m.shape = std::make_unique<btBvhTriangleMeshShape>(m.meshInterface.get(), quantized, true);

  const float bodyHeight = agent.height - agent.max_climb;
  m.body = std::make_unique<btCylinderShape>(btVector3(agent.radius, bodyHeight * 0.5f, agent.radius));
  m.body->setMargin(kBodyMargin);
  m.sweepBody = std::make_unique<btCylinderShape>(
      btVector3(agent.radius + kSkin, bodyHeight * 0.5f, agent.radius + kSkin));
  m.sweepBody->setMargin(kBodyMargin);
  m.bodyCentre = agent.max_climb + bodyHeight * 0.5f;
}

CollisionWorld::~CollisionWorld() = default;

const AgentShape& CollisionWorld::agent() const { return impl_->agent; }

size_t CollisionWorld::triangleCount() const { return impl_->indices.size() / 3; }

bool CollisionWorld::isFree(const Eigen::Vector3f& feet) const {
  if (!feet.allFinite()) return false;
  return impl_->isFree(feet);
}

std::optional<float> CollisionWorld::floorBelow(const Eigen::Vector3f& from, float max_drop) const {
  if (!from.allFinite() || !(max_drop > 0.0f)) return std::nullopt;
  const btVector3 a = toBt(from);
  const btVector3 b(from.x(), from.y() - max_drop, from.z());
  const auto f = impl_->rayFraction(a, b);
  if (!f) return std::nullopt;
  return from.y() - max_drop * *f;
}

float CollisionWorld::raycast(const Eigen::Vector3f& origin, const Eigen::Vector3f& direction,
                              float max_distance) const {
  constexpr float kInf = std::numeric_limits<float>::infinity();
  if (!origin.allFinite() || !direction.allFinite() || !(max_distance > 0.0f)) return kInf;
  const float len = direction.norm();
  if (len < kTiny) return kInf;
  const Eigen::Vector3f end = origin + direction / len * max_distance;
  const auto f = impl_->rayFraction(toBt(origin), toBt(end));
  return f ? *f * max_distance : kInf;
}

MoveResult CollisionWorld::move(const Eigen::Vector3f& feet, const Eigen::Vector3f& displacement, bool slide) const {
  const Impl& m = *impl_;
  MoveResult stay;
  stay.position = feet;
  if (!feet.allFinite() || !displacement.allFinite()) {
    stay.collided = true;
    return stay;
  }
  const bool startFree = m.isFree(feet);

  Eigen::Vector3f pos = feet;
  Eigen::Vector3f remaining = horizontal(displacement);
  bool collided = false;
  for (int it = 0; it < kMaxIterations; ++it) {
    const float len = remaining.norm();
    if (len < kTiny) break;
    const Eigen::Vector3f dir = remaining / len;
    const Impl::Sweep s = m.sweep(pos, remaining);
    if (!s.hit) {
      pos += remaining;
      break;
    }
    Eigen::Vector3f n = s.normal;
    if (n.dot(dir) > 0.0f) n = -n;  // face the agent whichever way Bullet reports it
    const float approach = std::max(-n.dot(dir), 0.05f);
    // Stop kBackoff (along the normal) short of the contact.
    const float travel = std::max(0.0f, s.fraction * len - kBackoff / approach);
    pos += dir * travel;
    remaining = dir * (len - travel);

    // A walkable slope ahead (ramp): step up onto it and go on.
    if (n.y() >= kWalkableNormalY) {
      const auto floor = m.floorNear(pos);
      if (floor && *floor > pos.y() + 1e-4f) {
        pos.y() = *floor;
        continue;
      }
    }
    // A wall: slide the rest along it (its horizontal plane), or stop here.
    collided = true;
    if (!slide) break;
    const Eigen::Vector3f nh = horizontal(n);
    if (nh.norm() < 1e-3f) break;
    const Eigen::Vector3f wallN = nh.normalized();
    remaining -= wallN * remaining.dot(wallN);
    // Never let the slide turn back against the intended direction.
    if (remaining.dot(horizontal(displacement)) <= 0.0f) break;
  }

  // Settle on the floor; no floor within max_climb means the step is refused.
  const auto floor = m.floorNear(pos);
  if (!floor) {
    stay.collided = true;
    return stay;
  }
  pos.y() = *floor;
  // Belt and braces: a free start never ends in an overlap (a start that
  // already overlaps may move, to get unstuck). Rare: a contact the sweep
  // missed, or a settled end under an overhang. Fall back to the farthest
  // free point found by bisecting the chord to the end.
  if (startFree && !m.isFree(pos)) {
    collided = true;
    const Eigen::Vector3f chord = horizontal(pos - feet);
    Eigen::Vector3f best = feet;
    float lo = 0.0f, hi = 1.0f;
    for (int i = 0; i < 8; ++i) {
      const float t = 0.5f * (lo + hi);
      Eigen::Vector3f c = feet + chord * t;
      const auto y = m.floorNear(c);
      if (y) c.y() = *y;
      if (y && m.isFree(c)) {
        best = c;
        lo = t;
      } else {
        hi = t;
      }
    }
    pos = best;
  }

  MoveResult r;
  r.position = pos;
  r.collided = collided;
  r.distance = horizontal(pos - feet).norm();
  return r;
}

}  // namespace navbench::sim
