// The materials stage of the home generator: seeded textures (wood, tiles,
// wallpaper, paintings, ...), the shared furniture materials and each room's
// look, drawn in a fixed order so a seed always gives the same palette.
#include "scenes/HomeMaterials.h"

#include "scenes/Textures.h"
#include "core/Error.h"

#include <cmath>
#include <string>

namespace navbench::scenes {
namespace {

using V3 = Eigen::Vector3f;

/// Appends textures and materials to one scene, drawing from the home rng.
class MaterialMaker {
 public:
  MaterialMaker(SeededRng& rng, sim::Scene& scene, std::vector<float>& uv_scale)
      : rng_(rng), scene_(scene), uv_scale_(uv_scale) {}

  int addTexture(TextureKind kind, int size, const std::string& name) {
    scene_.textures.push_back({name, makeTexture(kind, rng_.fork(), size)});
    return static_cast<int>(scene_.textures.size()) - 1;
  }
  int addMaterial(const std::string& name, int texture, V3 tint, float meters_per_repeat) {
    scene_.materials.push_back({name, tint, texture});
    uv_scale_.push_back(1.0f / meters_per_repeat);
    return static_cast<int>(scene_.materials.size()) - 1;
  }
  V3 tint(float sat) {
    // A pale random hue so rooms sharing a texture still look different.
    const float h = rng_.uniform(0, 6.2832f);
    const V3 c(1.0f + sat * std::cos(h), 1.0f + sat * std::cos(h + 2.094f), 1.0f + sat * std::cos(h + 4.189f));
    return c / c.maxCoeff();
  }

 private:
  SeededRng& rng_;
  sim::Scene& scene_;
  std::vector<float>& uv_scale_;
};

}  // namespace

HomeMaterials makeHomeMaterials(SeededRng& rng, const HomeLayout& layout, sim::Scene& scene) {
  HomeMaterials out;
  MaterialMaker mk(rng, scene, out.uv_scale);
  SharedMaterials& mat = out.shared;

  const int wood_floor = mk.addTexture(TextureKind::Wood, 256, "wood_floor");
  const int wood_furn = mk.addTexture(TextureKind::Wood, 256, "wood_furniture");
  const int tiles_floor = mk.addTexture(TextureKind::Tiles, 256, "tiles_floor");
  const int tiles_wall = mk.addTexture(TextureKind::Tiles, 256, "tiles_wall");
  const int carpet = mk.addTexture(TextureKind::Carpet, 256, "carpet");
  const int plaster = mk.addTexture(TextureKind::Plaster, 256, "plaster");
  const int paper_a = mk.addTexture(TextureKind::Wallpaper, 256, "wallpaper_a");
  const int paper_b = mk.addTexture(TextureKind::Wallpaper, 256, "wallpaper_b");
  const int fabric_a = mk.addTexture(TextureKind::Fabric, 128, "fabric_a");
  const int fabric_b = mk.addTexture(TextureKind::Fabric, 128, "fabric_b");
  const int leaves = mk.addTexture(TextureKind::Foliage, 128, "foliage");
  std::vector<int> paintings, posters;
  for (int i = 0; i < 3; ++i) paintings.push_back(mk.addTexture(TextureKind::Painting, 128, fmt::format("painting_{}", i)));
  for (int i = 0; i < 2; ++i) posters.push_back(mk.addTexture(TextureKind::Poster, 128, fmt::format("poster_{}", i)));
  const int window_tex = mk.addTexture(TextureKind::Window, 128, "window");

  mat.wood = mk.addMaterial("wood", wood_furn, mk.tint(0.15f), 1.0f);
  mat.dark_wood = mk.addMaterial("dark_wood", wood_furn, V3(0.45f, 0.4f, 0.38f), 1.0f);
  mat.fabric_a = mk.addMaterial("fabric_a", fabric_a, V3::Ones(), 0.8f);
  mat.fabric_b = mk.addMaterial("fabric_b", fabric_b, V3::Ones(), 0.8f);
  mat.counter_top = mk.addMaterial("counter_top", tiles_wall, mk.tint(0.1f), 0.8f);
  mat.foliage = mk.addMaterial("foliage", leaves, V3::Ones(), 0.5f);
  mat.pot = mk.addMaterial("pot", plaster, V3(0.85f, 0.5f, 0.35f), 0.6f);
  mat.column = mk.addMaterial("column", plaster, mk.tint(0.1f), 1.0f);
  mat.white = mk.addMaterial("white", plaster, V3(0.95f, 0.95f, 0.93f), 1.5f);
  mat.screen = mk.addMaterial("screen", fabric_b, V3(0.15f, 0.15f, 0.17f), 0.5f);
  for (size_t i = 0; i < paintings.size(); ++i) mat.paintings.push_back(mk.addMaterial(fmt::format("painting_{}", i), paintings[i], V3::Ones(), 1.0f));
  for (size_t i = 0; i < posters.size(); ++i) mat.posters.push_back(mk.addMaterial(fmt::format("poster_{}", i), posters[i], V3::Ones(), 1.0f));
  mat.window = mk.addMaterial("window", window_tex, V3::Ones(), 1.0f);

  for (const Room& room : layout.rooms) {
    RoomLook look;
    int floor_tex = wood_floor, wall_tex = plaster;
    float floor_rep = 1.2f, wall_rep = 1.0f;
    switch (room.kind) {
      case RoomKind::LivingRoom: floor_tex = rng.chance(0.6) ? wood_floor : carpet; wall_tex = rng.chance(0.5) ? paper_a : plaster; break;
      case RoomKind::Kitchen: floor_tex = tiles_floor; wall_tex = rng.chance(0.5) ? tiles_wall : plaster; break;
      case RoomKind::Bedroom: floor_tex = rng.chance(0.6) ? carpet : wood_floor; wall_tex = rng.chance(0.5) ? paper_a : paper_b; break;
      case RoomKind::Bath: floor_tex = tiles_floor; wall_tex = tiles_wall; break;
      case RoomKind::Hall: floor_tex = wood_floor; wall_tex = rng.chance(0.5) ? plaster : paper_b; break;
    }
    if (floor_tex == carpet) floor_rep = 1.0f;
    if (floor_tex == tiles_floor) floor_rep = 1.2f;
    if (wall_tex == plaster) wall_rep = 2.0f;
    if (wall_tex == tiles_wall) wall_rep = 0.9f;
    look.floor = mk.addMaterial(room.name + "/floor", floor_tex, mk.tint(0.12f), floor_rep);
    look.wall = mk.addMaterial(room.name + "/wall", wall_tex, mk.tint(0.2f), wall_rep);
    look.ceiling = mk.addMaterial(room.name + "/ceiling", plaster, mk.tint(0.06f) * 0.97f, 2.0f);
    const bool warm = rng.chance(0.6);
    // The last component is drawn first: the order GCC gave these draws when
    // they were unsequenced arguments and the homes were recorded.
    if (warm) {
      const float blue = rng.uniform(0.7f, 0.9f);
      look.light_color = V3(1.0f, rng.uniform(0.85f, 0.97f), blue);
    } else {
      const float green = rng.uniform(0.9f, 1.0f);
      look.light_color = V3(rng.uniform(0.8f, 0.92f), green, 1.0f);
    }
    look.intensity = rng.uniform(0.85f, 1.15f);
    out.looks.push_back(look);
  }
  return out;
}

void dropUnusedMaterials(sim::Scene& scene) {
  std::vector<int> mat_map(scene.materials.size(), -1), tex_map(scene.textures.size(), -1);
  for (const auto& m : scene.meshes) mat_map[static_cast<size_t>(m.material)] = 0;
  std::vector<sim::Material> mats;
  for (size_t i = 0; i < scene.materials.size(); ++i) {
    if (mat_map[i] < 0) continue;
    mat_map[i] = static_cast<int>(mats.size());
    mats.push_back(scene.materials[i]);
    tex_map[static_cast<size_t>(mats.back().texture)] = 0;
  }
  std::vector<sim::Texture> texs;
  for (size_t i = 0; i < scene.textures.size(); ++i) {
    if (tex_map[i] < 0) continue;
    tex_map[i] = static_cast<int>(texs.size());
    texs.push_back(std::move(scene.textures[i]));
  }
  for (auto& m : mats) m.texture = tex_map[static_cast<size_t>(m.texture)];
  for (auto& m : scene.meshes) m.material = mat_map[static_cast<size_t>(m.material)];
  scene.materials = std::move(mats);
  scene.textures = std::move(texs);
}

}  // namespace navbench::scenes
