// Movies of episodes: one or more tracks (an episode each, e.g. the same controller on every
// backend), drawn side by side and time-aligned, as an animated GIF, an MP4, or a PNG filmstrip.
// What the render program does, as a library, so that other programs (evolve: a GIF of its best
// controller; reports) can make the same pictures.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "apps/viz/trajectory.h"
#include "control/controller_file.h"
#include "physics/settings.h"
#include "physics/state.h"
#include "physics/terrain.h"
#include "robots/description.h"

namespace gaitlab {

// One episode: the robot, the world it ran in, and its State at every control step.
struct Track {
  RobotDescription robot;
  std::string backend;
  double control_dt = 1.0 / 60.0;
  double ground_height = 0.0;
  Terrain terrain;            // the ground's profile above ground_height; flat by default
  std::vector<State> states;  // in time order; states[0] is the initial state
  std::string failure;        // why the episode stopped early (shown on its last frame), or empty

  double duration() const { return states.empty() ? 0.0 : states.back().time; }
  // The state shown at time t: the last one at or before t (the first before the start, the
  // last after the end).
  const State& state_at(double t) const;
};

// Runs an episode for `seconds` on `backend`, passive or driven by `controller` (a file made
// for this robot). A SimulationError (an engine blowing up) ends the track early with the
// message in Track::failure rather than throwing: the movie then shows what happened.
Track record_track(const RobotDescription& robot, const WorldSettings& settings,
                   const std::string& backend, const ControllerFile* controller, double seconds);

// A track for an episode that could not run on `backend` (e.g. foot anchoring on an engine
// without it): the robot in its initial pose, with `reason` shown on the panel.
Track unrun_track(const RobotDescription& robot, const WorldSettings& settings,
                  const std::string& backend, const std::string& reason);

Track track_from_trajectory(const Trajectory& trajectory);

enum class OutputKind { kGif, kMp4, kPng };
// From the file name's extension (.gif, .mp4, .png, any case); nullopt for anything else.
std::optional<OutputKind> output_kind(const std::filesystem::path& path);

// A GIF's frame delays are whole hundredths of a second and viewers (browsers, ffmpeg) show a
// delay under 2/100 s as 10/100 s, so a GIF plays at most 50 frames per second.
inline constexpr double kMaxGifFps = 50.0;

struct MovieOptions {
  int panel_width = 640;  // pixels, per track
  int panel_height = 360;
  // Frames per second; 0: the tracks' control rate (60 by default), at most kMaxGifFps for a
  // GIF. Lower rates subsample the control steps; higher ones are refused.
  double fps = 0.0;
  int filmstrip_frames = 6;  // PNG: frames per track, evenly spaced from start to end
};

// How many frames a movie of these tracks has at `fps`: one at t = 0 and one every 1/fps s up
// to the end of the longest track.
int movie_frame_count(const std::vector<Track>& tracks, double fps);

// Writes the movie of `tracks` to `out` (the kind from its extension). Video: one panel per
// track side by side, so the frame is tracks * panel_width wide; PNG: a filmstrip with one row
// of filmstrip_frames panels per track. Throws (EncodeError, std::invalid_argument) with one
// line naming the problem; leaves no partial file behind.
void render_movie(const std::vector<Track>& tracks, const MovieOptions& options,
                  const std::filesystem::path& out);

}  // namespace gaitlab
