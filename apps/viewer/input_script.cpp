#include "apps/viewer/input_script.h"

#include <GLFW/glfw3.h>

#include <cctype>
#include <cstdio>
#include <stdexcept>

namespace subdiv::viewer {

namespace {

ScriptToken key_token(int key, bool shift, unsigned character) {
  ScriptToken t;
  t.kind = ScriptToken::Kind::Key, t.key = key, t.shift = shift, t.character = character;
  return t;
}

ScriptToken char_token(char c) {
  if (c == '+') return key_token(GLFW_KEY_EQUAL, true, '+');
  if (c == '-') return key_token(GLFW_KEY_MINUS, false, '-');
  if (c == '?') return key_token(GLFW_KEY_SLASH, true, '?');
  const char l = char(std::tolower(static_cast<unsigned char>(c)));
  if (l >= 'a' && l <= 'z') return key_token(GLFW_KEY_A + (l - 'a'), c != l, static_cast<unsigned char>(c));
  return {};  // '.' or anything else: a frame without input
}

ScriptToken bracket_token(const std::string& body) {
  if (body == "enter" || body == "return") return key_token(GLFW_KEY_ENTER, false, 0);
  if (body == "esc" || body == "escape") return key_token(GLFW_KEY_ESCAPE, false, 0);
  if (body == "tab") return key_token(GLFW_KEY_TAB, false, 0);
  if (body == "home") return key_token(GLFW_KEY_HOME, false, 0);
  ScriptToken t;
  if (body.rfind("type:", 0) == 0) {
    t.kind = ScriptToken::Kind::Text, t.text = body.substr(5);
    return t;
  }
  if (body.rfind("click:", 0) == 0) {
    char tail = 0;
    if (std::sscanf(body.c_str() + 6, "%lf,%lf%c", &t.x, &t.y, &tail) == 2) {
      t.kind = ScriptToken::Kind::Click;
      return t;
    }
  }
  throw std::invalid_argument("unknown token [" + body +
                              "] (expected [enter], [esc], [tab], [home], [type:TEXT] or [click:X,Y])");
}

}  // namespace

std::vector<ScriptToken> parse_input_script(const std::string& script) {
  std::vector<ScriptToken> out;
  for (size_t i = 0; i < script.size(); ++i) {
    if (script[i] != '[') {
      out.push_back(char_token(script[i]));
      continue;
    }
    const size_t end = script.find(']', i);
    if (end == std::string::npos) throw std::invalid_argument("unclosed '[' at character " + std::to_string(i + 1));
    out.push_back(bracket_token(script.substr(i + 1, end - i - 1)));
    i = end;
  }
  return out;
}

bool script_quits(const std::vector<ScriptToken>& tokens) {
  for (const ScriptToken& t : tokens)
    if (t.kind == ScriptToken::Kind::Key && (t.key == GLFW_KEY_Q || t.key == GLFW_KEY_ESCAPE)) return true;
  return false;
}

}  // namespace subdiv::viewer
