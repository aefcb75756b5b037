// key_help: the one table of the viewer's keys and mouse actions. `--help`'s footer and the
// in-window help overlay (h or ?) are both made from it, so they cannot disagree.
#pragma once

#include <string>
#include <vector>

namespace subdiv::viewer {

//! One row of the help: the keys (or mouse action) and what they do.
struct HelpEntry {
  const char* keys;
  const char* action;
};

//! The keyboard shortcuts, in the order the help lists them.
const std::vector<HelpEntry>& key_help();
//! The mouse actions.
const std::vector<HelpEntry>& mouse_help();
//! `--help`'s footer: "Keys: ..., Mouse: ...", then the scripted-input syntax.
std::string help_footer();
//! The help overlay (an ImGui window with both tables); `open` is cleared by its close button.
void draw_help_window(bool& open);

}  // namespace subdiv::viewer
