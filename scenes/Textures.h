#pragma once
// Seeded procedural textures for generated homes. Every texture has real
// high-frequency contrast (plank joints, grout, weave, motifs, brush strokes)
// so learned vision and keypoint matchers (ORB) find features in any view.
// Surface textures tile seamlessly; paintings, posters and windows do not.
#include <opencv2/core.hpp>

#include <cstdint>
#include <string>

namespace navbench::scenes {

enum class TextureKind {
  Wood,       ///< floor planks / furniture wood, tiles seamlessly
  Tiles,      ///< square ceramic tiles with grout, seamless
  Carpet,     ///< woven pile with a repeating pattern, seamless
  Plaster,    ///< mottled plaster with panel seams, seamless
  Wallpaper,  ///< stripes and printed motifs, seamless
  Fabric,     ///< woven upholstery with checks, seamless
  Foliage,    ///< leaves for plants, seamless
  Painting,   ///< abstract composition for a framed picture (not tiled)
  Poster,     ///< bold blocks and "text" bars (not tiled)
  Window,     ///< a view through a window: sky, horizon, houses (not tiled)
};

/// Lower-case name ("wood", "painting", ...), used in texture/material names.
std::string textureKindName(TextureKind kind);

/// Makes a size x size CV_8UC3 texture (RGB order) of `kind`, deterministic
/// from `seed` (same seed -> identical pixels on every platform). The palette
/// is chosen from the seed too, so two seeds give visibly different surfaces.
cv::Mat makeTexture(TextureKind kind, uint64_t seed, int size = 256);

}  // namespace navbench::scenes
