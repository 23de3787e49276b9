#pragma once
// Episode datasets in NRNS's layout, readable by NRNS and Habitat and able to
// read their files unchanged:
//   DIR/straight/test_easy.json.gz  DIR/straight/test_medium.json.gz  ...
//   DIR/curved/test_hard.json.gz
// each a gzip'd {"episodes": [{"scene_id", "episode_id", "start_position",
// "start_rotation", "goals": [{"position", "rotation"}], "length_shortest"}]}.
// Episodes written here add an "info" object (path_type, difficulty, ratio,
// heading change, easy start) that other tools ignore.
#include "episodes/Episode.h"

#include <functional>
#include <string>
#include <vector>

namespace navbench::nav {
class NavigableSpace;
}

namespace navbench::episodes {

/// Path of one split's file: DIR/<path_type>/<prefix>_<difficulty>.json.gz.
std::string splitPath(const std::string& dir, const Split& split, const std::string& prefix = "test");

/// Serialises episodes as the NRNS JSON document (compact, keys in NRNS's
/// order). Deterministic: the same episodes give the same bytes.
std::string episodesToJson(const std::vector<Episode>& episodes);

/// Parses an NRNS JSON document. `file` names the source in errors; `split`
/// is assigned to every episode (the file's place in the layout decides it).
/// Throws navbench::Error naming file, episode id (or index) and field for
/// malformed JSON, missing or mistyped fields, NaN/inf values (including the
/// bare NaN/Infinity tokens Python's json writes), zero quaternions, negative
/// lengths and duplicate episode ids.
std::vector<Episode> episodesFromJson(const std::string& text, const std::string& file,
                                      const Split& split);

/// gzip with a fixed header (mtime 0, no name, OS unknown) and level 6, so the
/// same input gives the same bytes on every run.
std::string gzipCompress(const std::string& data);
/// Inflates gzip (or zlib) data, concatenated members included; text that is
/// not compressed is returned unchanged. Throws navbench::Error naming `file`
/// for corrupt or truncated data.
std::string gzipDecompress(const std::string& data, const std::string& file);

/// Writes one split file (creating parent directories).
void writeSplitFile(const std::string& path, const std::vector<Episode>& episodes);
/// Reads and validates one split file (gzip'd or plain JSON).
std::vector<Episode> readSplitFile(const std::string& path, const Split& split);

/// Writes all six split files of `episodes` (grouped by their split, in the
/// given order; splits without episodes get an empty file).
void writeDataset(const std::string& dir, const std::vector<Episode>& episodes);
/// Reads every split file present under `dir` (straight before curved, easy
/// before hard). Throws navbench::Error when `dir` has none of them.
std::vector<Episode> readDataset(const std::string& dir);
/// The split files present under `dir` with their split, in kAllSplits order.
std::vector<std::pair<Split, std::string>> listSplitFiles(const std::string& dir);

/// Finds the scene file an episode's scene_id names under `scene_dir`. Tries,
/// in order: the id as a path under scene_dir; the id with its leading folders
/// dropped one by one ("gibson/Foo.glb" -> "Foo.glb"); each of those with the
/// extensions .glb, .gltf, .obj, .ply when the id has none; and DIR/Foo/Foo.glb
/// (Matterport's layout). An absolute id that exists is used as is. Returns ""
/// when nothing matches.
std::string findScenePath(const std::string& scene_id, const std::string& scene_dir);
/// As findScenePath, but throws navbench::Error naming the dataset file, the
/// episode id and the scene id (and where it looked) when nothing matches.
std::string resolveScenePath(const Episode& episode, const std::string& scene_dir,
                             const std::string& file);

/// Checks that each episode's start and goal are navigable in `space` (within
/// `tolerance` meters of a navigable point, horizontally, and on its floor
/// level). Throws navbench::Error naming file, episode id and field
/// ("start_position" or "goals[0].position") with the offending value.
void validateNavigable(const std::vector<Episode>& episodes, const nav::NavigableSpace& space,
                       const std::string& file, float tolerance = 0.1f);

}  // namespace navbench::episodes
