#pragma once
// Fingerprints of files (scene meshes, demonstration manifests, weights) as
// manifests record them: FNV-1a 64 of the bytes, 16 hex digits.
#include <string>

namespace navbench {

/// Throws navbench::Error naming the file when it cannot be read.
std::string fileFnv1aHex(const std::string& path);

}  // namespace navbench
