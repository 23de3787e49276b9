#pragma once
// `navbench demos show`: a contact sheet of one demonstration trajectory. Every
// k-th decision's frame is re-rendered from its pose (RGB, 320x240) with its
// click as a marker and its actions as a caption; the frames are tiled in a
// grid right of the home's top-down map, which shows the walked path (the
// decision poses in order) and a numbered marker at each shown frame.
//
// Layout: tiles of kSheetTileWidth x kSheetTileHeight (frame + caption band),
// min(n, kSheetColumns) columns, ceil(n / columns) rows; the map panel is a
// square as tall as the sheet; the sheet is max(rows * tile height, 480) tall
// and that plus columns * tile width wide.
#include <string>

namespace navbench::demos {

inline constexpr int kSheetFrameWidth = 320, kSheetFrameHeight = 240;  ///< pixels of each frame
inline constexpr int kSheetCaptionHeight = 22;                         ///< pixels under each frame
inline constexpr int kSheetTileWidth = kSheetFrameWidth;
inline constexpr int kSheetTileHeight = kSheetFrameHeight + kSheetCaptionHeight;
inline constexpr int kSheetColumns = 6;
inline constexpr int kSheetFrames = 24;  ///< frames a sheet aims at when no step is given

struct DemoSheetRequest {
  std::string set_dir;  ///< a complete demonstration set
  int trajectory = 0;   ///< index in the set's manifest
  std::string scenes;   ///< directory holding the trajectory's scene file
  std::string out;      ///< PNG
  int every = 0;        ///< show decisions 0, k, 2k, ...; 0 = defaultSheetEvery
};

/// The step that shows about kSheetFrames frames of `decisions`: ceil(decisions / kSheetFrames), at least 1.
int defaultSheetEvery(int decisions);

/// Renders and writes the sheet; returns the number of frames shown. Throws
/// navbench::Error naming the value for a trajectory index outside the set,
/// a scene missing from `scenes` or one whose file hash differs from the
/// trajectory's scene_hash, a trajectory without decisions, or every < 0.
int writeDemoSheet(const DemoSheetRequest& request);

}  // namespace navbench::demos
