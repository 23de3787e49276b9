#include "scenes/SceneSet.h"

#include "scenes/MeshExporter.h"
#include "core/SeededRng.h"
#include "core/Error.h"

#include <nlohmann/json.hpp>

#include <chrono>
#include <filesystem>
#include <fstream>

namespace navbench::scenes {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {
// Distinct high words keep the two sets' seeds disjoint by construction.
constexpr uint64_t kTestBase = 0x7E57'0000'0000'0000ull;
constexpr uint64_t kTrainBase = 0x78A1'0000'0000'0000ull;

void checkSet(const std::string& set) {
  if (set != "test" && set != "train") fail("unknown scene set '{}' (expected test or train)", set);
}

json rect(const FloorRect& r) { return json::array({r.x0, r.z0, r.x1, r.z1}); }
json vec(const Eigen::Vector3f& v) { return json::array({v.x(), v.y(), v.z()}); }
}  // namespace

int defaultSetSize(const std::string& set) {
  checkSet(set);
  return set == "test" ? 14 : 50;
}

int maxSetSize(const std::string& set) {
  checkSet(set);
  return set == "test" ? 14 : 10000;
}

std::vector<SceneSetEntry> sceneSet(const std::string& set, int count) {
  checkSet(set);
  if (count < 0) count = defaultSetSize(set);
  if (count < 1 || count > maxSetSize(set)) fail("scene set '{}': count {} out of range [1, {}]", set, count, maxSetSize(set));
  std::vector<SceneSetEntry> out;
  for (int i = 0; i < count; ++i) {
    const bool test = set == "test";
    out.push_back({test ? fmt::format("test_{:02d}", i) : fmt::format("train_{:03d}", i),
                   mixSeed((test ? kTestBase : kTrainBase) + static_cast<uint64_t>(i))});
  }
  return out;
}

std::string sidecarJson(const std::string& name, const Home& home) {
  const HomeLayout& l = home.layout;
  json rooms = json::array();
  for (const Room& r : l.rooms) {
    rooms.push_back({{"name", r.name}, {"kind", roomKindName(r.kind)}, {"footprint", rect(r.footprint)},
                     {"area_m2", r.footprint.area()}, {"free_position", vec(r.free_position)}});
  }
  json doors = json::array();
  for (const Door& d : l.doors) {
    doors.push_back({{"rooms", {d.room_a, d.room_b}}, {"width", d.width}, {"height", d.height},
                     {"opening", rect(d.opening)}, {"loop", d.loop_edge}});
  }
  json obstacles = json::array();
  for (const Obstacle& o : l.obstacles) {
    obstacles.push_back({{"room", o.room}, {"kind", o.kind}, {"footprint", rect(o.footprint)}, {"height", o.height}});
  }
  json decorations = json::array();
  for (const Decoration& d : l.decorations) {
    decorations.push_back({{"room", d.room}, {"kind", d.kind}, {"center", vec(d.center)}, {"normal", vec(d.normal)},
                           {"width", d.width}, {"height", d.height}});
  }
  // Seeds are 64-bit: written as a decimal string so JSON readers without
  // 64-bit integers lose nothing.
  const json j = {{"name", name},
                  {"seed", std::to_string(l.seed)},
                  {"generator_version", kHomeGeneratorVersion},
                  {"glb", name + ".glb"},
                  {"frame", "Y up, meters, floor at y = 0; footprints are [x0, z0, x1, z1]"},
                  {"wall_height", l.wall_height},
                  {"bounds", rect(l.bounds)},
                  {"floor_area_m2", l.floorArea()},
                  {"triangles", home.scene.triangleCount()},
                  {"rooms", rooms},
                  {"doors", doors},
                  {"obstacles", obstacles},
                  {"decorations", decorations}};
  return j.dump(1) + "\n";
}

Sidecar readSidecar(const std::string& path) {
  std::ifstream in(path);
  if (!in) fail("cannot read scene sidecar '{}'", path);
  json j;
  try {
    j = json::parse(in);
  } catch (const json::exception& e) {
    fail("scene sidecar '{}' is not valid JSON: {}", path, e.what());
  }
  Sidecar s;
  try {
    s.name = j.at("name").get<std::string>();
    const std::string seed = j.at("seed").get<std::string>();
    size_t used = 0;
    s.seed = std::stoull(seed, &used);
    if (used != seed.size()) fail("scene sidecar '{}': field 'seed' is not a number: '{}'", path, seed);
    s.generator_version = j.at("generator_version").get<int>();
    s.wall_height = j.at("wall_height").get<float>();
    for (const json& r : j.at("rooms")) {
      SidecarRoom room;
      room.name = r.at("name").get<std::string>();
      room.kind = r.at("kind").get<std::string>();
      const auto f = r.at("footprint").get<std::vector<float>>();
      if (f.size() != 4) fail("scene sidecar '{}': room '{}' footprint needs 4 numbers", path, room.name);
      room.footprint = {f[0], f[1], f[2], f[3]};
      const auto p = r.at("free_position").get<std::vector<float>>();
      if (p.size() != 3) fail("scene sidecar '{}': room '{}' free_position needs 3 numbers", path, room.name);
      room.free_position = {p[0], p[1], p[2]};
      s.rooms.push_back(room);
    }
  } catch (const json::exception& e) {
    fail("scene sidecar '{}': missing or malformed field: {}", path, e.what());
  } catch (const std::logic_error&) {
    fail("scene sidecar '{}': field 'seed' is not a number", path);
  }
  return s;
}

bool sidecarIsCurrent(const std::string& json_path, uint64_t seed) {
  std::error_code ec;
  const fs::path glb = fs::path(json_path).replace_extension(".glb");
  if (!fs::is_regular_file(json_path, ec) || !fs::is_regular_file(glb, ec) || fs::file_size(glb, ec) == 0) return false;
  try {
    const Sidecar s = readSidecar(json_path);
    return s.seed == seed && s.generator_version == kHomeGeneratorVersion;
  } catch (const Error&) {
    return false;  // unreadable or stale: regenerate
  }
}

std::vector<GeneratedEntry> generateSceneSet(const std::string& set, int count, const std::string& out_dir,
                                             const SceneSetProgress& progress) {
  const std::vector<SceneSetEntry> entries = sceneSet(set, count);
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec || !fs::is_directory(out_dir)) fail("cannot create output directory '{}': {}", out_dir, ec ? ec.message() : "not a directory");
  {
    // Fail early, with the directory's name, when it is not writable.
    const fs::path probe = fs::path(out_dir) / ".navbench_write_test";
    std::ofstream p(probe);
    if (!p) fail("output directory '{}' is not writable", out_dir);
    p.close();
    fs::remove(probe, ec);
  }
  std::vector<GeneratedEntry> out;
  for (size_t i = 0; i < entries.size(); ++i) {
    const SceneSetEntry& e = entries[i];
    GeneratedEntry g;
    g.name = e.name;
    const fs::path glb = fs::path(out_dir) / (e.name + ".glb");
    const fs::path side = fs::path(out_dir) / (e.name + ".json");
    g.glb_path = glb.string();
    const auto t0 = std::chrono::steady_clock::now();
    if (sidecarIsCurrent(side.string(), e.seed)) {
      g.skipped = true;
    } else {
      const Home home = generateHome(e.seed, e.name);
      writeGlb(home.scene, glb.string());
      // The sidecar goes last: it marks the home complete.
      const fs::path tmp = side.string() + ".tmp";
      {
        std::ofstream js(tmp, std::ios::binary | std::ios::trunc);
        if (!js) fail("cannot write scene sidecar '{}'", side.string());
        js << sidecarJson(e.name, home);
        if (!js) fail("cannot write scene sidecar '{}'", side.string());
      }
      fs::rename(tmp, side, ec);
      if (ec) fail("cannot move '{}' into place: {}", tmp.string(), ec.message());
      g.triangles = home.scene.triangleCount();
    }
    g.glb_bytes = fs::file_size(glb, ec);
    g.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    out.push_back(g);
    if (progress) progress(i + 1, entries.size(), g);
  }
  return out;
}

}  // namespace navbench::scenes
