// Furniture shapes for generated homes, each a handful of boxes with their
// materials. Kept apart from placement so a piece's look can change without
// touching the rules that decide where pieces go.
#include "scenes/FurniturePieces.h"

#include "scenes/HomeDimensions.h"

namespace navbench::scenes {

FurniturePiece sofaPiece(SeededRng& rng, const SharedMaterials& mat, float w) {
  const float d = 0.85f;
  const int m = rng.chance(0.5) ? mat.fabric_a : mat.fabric_b;
  return {w, d, {{0.2f, w - 0.2f, 0.2f, d, 0, 0.42f, m}, {0, w, 0, 0.2f, 0, 0.85f, m},
                 {0, 0.2f, 0.2f, d, 0, 0.62f, m}, {w - 0.2f, w, 0.2f, d, 0, 0.62f, m}}};
}

FurniturePiece tablePiece(const SharedMaterials& mat, float w, float d, float h) {
  FurniturePiece p{w, d, {{0, w, 0, d, h - 0.04f, h, mat.wood}}};
  const float l = 0.05f, in = 0.04f;
  for (float a : {in, w - in - l})
    for (float b : {in, d - in - l}) p.parts.push_back({a, a + l, b, b + l, 0, h - 0.04f, mat.dark_wood, true});
  return p;
}

FurniturePiece shelfPiece(SeededRng& rng, const SharedMaterials& mat, float w) {
  const float d = 0.35f, h = snapToGrid(rng.uniform(1.6f, 2.0f));
  const float s = 0.03f;
  FurniturePiece p{w, d, {{0, s, 0, d, 0, h, mat.wood}, {w - s, w, 0, d, 0, h, mat.wood}, {s, w - s, 0, 0.02f, 0, h, mat.dark_wood}}};
  const int boards = 4;
  for (int k = 0; k < boards; ++k) {
    const float y = 0.05f + (h - 0.08f) * k / (boards - 1);
    p.parts.push_back({s, w - s, 0.02f, d, y, y + 0.025f, mat.wood});
    if (k + 1 < boards && rng.chance(0.7)) {
      // A row of "books" on the board: colourful blocks with edges.
      const float a0 = s + rng.uniform(0.0f, 0.2f), a1 = w - s - rng.uniform(0.0f, 0.3f);
      if (a1 - a0 > 0.15f) p.parts.push_back({a0, a1, 0.05f, d - 0.04f, y + 0.025f, y + 0.025f + rng.uniform(0.18f, 0.3f), rng.chance(0.5) ? mat.posters[0] : mat.paintings[0]});
    }
  }
  return p;
}

FurniturePiece counterPiece(SeededRng& rng, const SharedMaterials& mat, float w, float d, float h) {
  return {w, d, {{0, w, 0, d - 0.03f, 0, h - 0.04f, rng.chance(0.5) ? mat.wood : mat.white, true}, {0, w, 0, d, h - 0.04f, h, mat.counter_top}}};
}

FurniturePiece bedPiece(const SharedMaterials& mat, float w) {
  const float L = 2.0f;
  return {w, L, {{0, w, 0, 0.06f, 0, 1.0f, mat.dark_wood}, {0, w, 0.06f, L, 0, 0.35f, mat.wood, true},
                 {0.02f, w - 0.02f, 0.08f, L, 0.35f, 0.55f, mat.fabric_b},
                 {0.12f, w / 2 - 0.05f, 0.12f, 0.45f, 0.55f, 0.68f, mat.fabric_a},
                 {w / 2 + 0.05f, w - 0.12f, 0.12f, 0.45f, 0.55f, 0.68f, mat.fabric_a}}};
}

FurniturePiece cabinetPiece(float w, float d, float h, int material) { return {w, d, {{0, w, 0, d, 0, h, material}}}; }

FurniturePiece tvStandPiece(const SharedMaterials& mat, float w) {
  return {w, 0.4f, {{0, w, 0, 0.4f, 0, 0.5f, mat.dark_wood}, {0.1f, w - 0.1f, 0.08f, 0.13f, 0.5f, 0.5f + (w - 0.2f) * 0.56f, mat.screen}}};
}

FurniturePiece plantPiece(SeededRng& rng, const SharedMaterials& mat, float s) {
  const float top = rng.uniform(0.9f, 1.6f);
  const float pot = s * 0.6f, o = (s - pot) / 2;
  return {s, s, {{o, o + pot, o, o + pot, 0, 0.35f, mat.pot, true}, {0, s, 0, s, 0.35f, top, mat.foliage}}};
}

FurniturePiece columnPiece(const SharedMaterials& mat, float s, float wall_height) {
  return {s, s, {{0, s, 0, s, 0, wall_height, mat.column, true}}};
}

}  // namespace navbench::scenes
