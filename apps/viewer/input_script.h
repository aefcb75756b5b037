// input_script: the scripted input of `--keys` (tests, demos), parsed once: one token a frame.
//   a character    the key of that character, as if typed (also its text): letters (upper case
//                  with shift), '+' '-' '?' ('?': shift + '/'); '.' and any other character: a
//                  frame without input
//   [enter] [esc] [tab] [home]   that key
//   [type:TEXT]    TEXT typed as characters (what a text field receives; no shortcut keys)
//   [click:X,Y]    a left click at framebuffer pixel (X, Y), top-left origin
// No GL: the frame loop delivers the tokens through the same callbacks as real input.
#pragma once

#include <string>
#include <vector>

namespace subdiv::viewer {

struct ScriptToken {
  enum class Kind { Nothing, Key, Text, Click };
  Kind kind = Kind::Nothing;
  int key = -1;            //!< GLFW key code (Key)
  bool shift = false;      //!< with shift (Key)
  unsigned character = 0;  //!< the character the key types, 0 for none (Key)
  std::string text;        //!< Text
  double x = 0, y = 0;     //!< Click: pixel (X, Y); its centre is at (X + 0.5, Y + 0.5)
};

//! \brief The tokens of a `--keys` script.
//! \throw std::invalid_argument for an unknown or malformed [..] token (one line, naming it)
std::vector<ScriptToken> parse_input_script(const std::string& script);

//! \brief Whether the script presses a quit key (q, Q or [esc]) outside [type:..] text.
bool script_quits(const std::vector<ScriptToken>& tokens);

}  // namespace subdiv::viewer
