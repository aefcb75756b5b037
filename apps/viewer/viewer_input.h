// viewer_input: GLFW callbacks (installed before ImGui's backend, which chains to them) and the
// delivery of scripted tokens through the same path: a scripted key goes through ImGui's key and
// character callbacks exactly as a typed one, so a focused text field receives it and the
// shortcut does not fire. Mouse: left drag orbits, right or middle drag pans, wheel zooms, a left
// click (press and release within a few pixels) picks.
#pragma once

#include "apps/viewer/input_script.h"
#include "apps/viewer/viewer.h"

#include <GLFW/glfw3.h>

namespace subdiv::viewer {

//! Installs the callbacks for `v` (one viewer a process). Call before ImGui_ImplGlfw_InitForOpenGL.
void install_input_callbacks(Viewer& v, GLFWwindow* window);
//! Input events seen so far (any callback): the idle loop wakes on them.
unsigned long input_event_count();
//! A mouse button is held that went down over the 3D view (a drag in progress).
bool mouse_drag_in_progress();
//! Delivers one scripted token (keys as press now, release at the next call).
void deliver_script_token(Viewer& v, GLFWwindow* window, const ScriptToken& token);

}  // namespace subdiv::viewer
