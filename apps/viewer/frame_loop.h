// frame_loop: the viewer's loop, which renders the scene only when the picture needs it.
//
// Progressive anti-aliasing: each frame compares a key of everything the scene image depends on
// (Viewer::scene_key) with that of the image in the renderer's target:
//   changed                 render it with 1 sample a pixel (Interactive);
//   unchanged, not refined  wait (Waiting) until the picture has been still for
//                           kRefineIdleSeconds (and no mouse button is held over the view), then
//                           render it once with the full MSAA count (Refined);
//   unchanged and refined   render nothing (Idle): the kept image is blitted again under a
//                           freshly drawn panel, and the loop sleeps until an input event.
// Scripted runs (--keys, --quit-after) never block: each frame counts as kScriptedFrameSeconds.
#pragma once

#include "apps/viewer/input_script.h"
#include "apps/viewer/viewer.h"

#include <optional>
#include <vector>

namespace subdiv::viewer {

struct LoopOptions {
  std::vector<ScriptToken> script;                    // one token a frame from the first frame on
  int frames = 0;                                     // end after this many frames (0: when the window closes)
  bool scripted = false;                              // simulated time, never wait for events
  std::optional<ScreenshotRequest> final_screenshot;  // --screenshot: taken when the loop ends
  bool stats = false;                                 // print the frame counts and median times on exit
};

//! Runs until the window closes (or o.frames frames). Needs ImGui and its backends initialised.
void run_frame_loop(Viewer& v, const LoopOptions& o);

}  // namespace subdiv::viewer
