#pragma once
// The image-goal protocol's sensor and action constants (NRNS on Habitat):
// a 640x480 RGB-D camera with a 120 degree horizontal field of view 1.25 m
// above the feet, MOVE_FORWARD 0.25 m, turns of 15 degrees, success within
// 1 m. Defined once here: the renderer's, the simulator's and the evaluator's
// defaults read it, the metrics' success radius is this one, and each agent
// receives the protocol an episode runs under through agents::EpisodeStart
// (so an agent's geometry follows a run made at another size or field of
// view instead of a copy of these numbers). It lives in core, not sim,
// because metrics (core only) owns the success rule and sim the sensors.
namespace navbench {

struct Protocol {
  int width = 640;                ///< image columns of every sensor and of the goal image
  int height = 480;               ///< image rows
  float hfov_deg = 120.0f;        ///< horizontal field of view, degrees (square pixels)
  float camera_height_m = 1.25f;  ///< camera above the agent's feet, meters
  float forward_step_m = 0.25f;   ///< meters per MOVE_FORWARD
  float turn_deg = 15.0f;         ///< degrees per TURN_LEFT / TURN_RIGHT
  double success_radius_m = 1.0;  ///< STOP within this 3-D distance of the goal succeeds (inclusive)
};

/// The protocol's defaults.
inline constexpr Protocol kProtocol{};

/// Actions before an episode ends (NRNS: 500). Not a Protocol field: the
/// budget is the evaluator's (a smoke test may cut it), and agents are not
/// told it.
inline constexpr int kMaxEpisodeSteps = 500;

}  // namespace navbench
