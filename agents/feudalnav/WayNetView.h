#pragma once
// What WayNet and the Cl worker read, packed the same way in training and in
// the agent (torch-free: plain float buffers a network wraps without a copy).
// A frame is planar floats, 4 x H x W: RGB in [0, 1], then depth in meters
// (ImageBatch's layout).
//  - WayNet's input, channels first: for each stacked frame (newest first)
//    RGB and, where the variant reads it, depth / 10 m clipped to [0, 1];
//    then, for -M variants, the map view's RGB / 255.
//  - The map view: the memory proxy map cropped around the current location
//    (crop_width x crop_height canvas pixels, the paper's 640 x 480) and
//    area-resized to the network's input size.
//  - The worker's depth: the frame's depth area-resized to depth_width x
//    depth_height, / 10 m clipped to [0, 1].
#include "agents/feudalnav/FeudalNavConfig.h"
#include "agents/feudalnav/MemoryProxyMap.h"

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace navbench::feudalnav {

/// Writes wayNetChannels(input) x H x W floats to `out`. `frames` holds
/// wayNetFrames(input) pointers to 4 x H x W frames (newest first); `view`
/// is the map view (CV_8UC3, H x W) for -M inputs, ignored otherwise.
void packWayNetInput(WayNetInput input, const float* const* frames, const cv::Mat& view, int width, int height,
                     float* out);

/// The map view of `map` at `location` for a network of width x height:
/// `crop` is scratch (reused), `out` CV_8UC3 width x height.
void mapView(const MemoryProxyMap& map, const Eigen::Vector2f& location, const WayNetPreset& preset, cv::Mat& crop,
             cv::Mat& out);

/// Writes the worker's depth input (depth_width x depth_height floats) from
/// the depth plane (meters, width x height) of a frame.
void packWorkerDepth(const float* depth, int width, int height, const WorkerPreset& preset, float* out);

/// A CV_8UC3 RGB image and a CV_32FC1 depth image (meters) of any size as
/// one planar frame of width x height (RGB area-resized, depth
/// nearest-resized: the renderer point-samples depth), into `out`
/// (4 x H x W floats).
void frameFromImages(const cv::Mat& rgb, const cv::Mat& depth, int width, int height, float* out);

}  // namespace navbench::feudalnav
