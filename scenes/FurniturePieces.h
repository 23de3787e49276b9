#pragma once
// Internal to scenes/ (the home generator): the shapes of furniture pieces as
// boxes in a piece-local frame, before they are placed in a room. Each builder
// takes the piece's width (drawn by furniture placement) and draws its other
// details (book rows, fabric, plant height) from the home rng.
#include "scenes/HomeMaterials.h"
#include "core/SeededRng.h"

#include <vector>

namespace navbench::scenes {

/// A box in a piece's local frame: a along the wall, b away from it, y up.
struct FurniturePart {
  float a0, a1, b0, b1, y0, y1;
  int material;
  bool skip_top = false;  ///< top hidden (under a table top, against the ceiling, ...)
};

/// A piece's footprint size and its boxes.
struct FurniturePiece {
  float w, d;  ///< along the wall, away from it, meters
  std::vector<FurniturePart> parts;
};

/// Seat, back and arms, 0.85 m deep, in one of the two fabrics.
FurniturePiece sofaPiece(SeededRng& rng, const SharedMaterials& mat, float w);
/// A wooden top of height `h` on four legs.
FurniturePiece tablePiece(const SharedMaterials& mat, float w, float d, float h);
/// An open shelf 0.35 m deep, 1.6-2 m tall, with four boards and rows of books.
FurniturePiece shelfPiece(SeededRng& rng, const SharedMaterials& mat, float w);
/// A cupboard block under a counter top.
FurniturePiece counterPiece(SeededRng& rng, const SharedMaterials& mat, float w, float d, float h);
/// Headboard, frame, mattress and two pillows, 2 m long.
FurniturePiece bedPiece(const SharedMaterials& mat, float w);
/// One solid block (fridge, wardrobe, bathtub, bench, ...).
FurniturePiece cabinetPiece(float w, float d, float h, int material);
/// A low stand with a screen on it, 0.4 m deep.
FurniturePiece tvStandPiece(const SharedMaterials& mat, float w);
/// A pot with a block of foliage, `s` square.
FurniturePiece plantPiece(SeededRng& rng, const SharedMaterials& mat, float s);
/// A square column, `s` wide, floor to ceiling.
FurniturePiece columnPiece(const SharedMaterials& mat, float s, float wall_height);

}  // namespace navbench::scenes
