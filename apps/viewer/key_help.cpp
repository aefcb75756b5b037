#include "apps/viewer/key_help.h"

#include <imgui.h>

namespace subdiv::viewer {

const std::vector<HelpEntry>& key_help() {
  static const std::vector<HelpEntry> keys = {
      {"+ / -", "level up / down (0..6)"},
      {"c", "cage (creases and corners highlighted)"},
      {"w", "wireframe"},
      {"g", "ground"},
      {"s", "shadows (none, hard, pcf, pcss)"},
      {"m", "shading (phong, curvature; env, mirror, prt with --env)"},
      {"f", "curvature field"},
      {"l / L", "key light +-15 deg"},
      {"e / E", "environment +-15 deg"},
      {"v", "fit the view"},
      {"r or Home", "reset the view (front three-quarter)"},
      {"o", "open a mesh"},
      {"a", "play / pause frames"},
      {"j / k", "previous / next frame"},
      {"p", "screenshot (next free subdiv-view-NNN.png)"},
      {"P", "screenshot with name and size"},
      {"x", "clear the pick"},
      {"Tab", "collapse / expand the panel"},
      {"h or ?", "this help"},
      {"q or Esc", "quit"},
  };
  return keys;
}

const std::vector<HelpEntry>& mouse_help() {
  static const std::vector<HelpEntry> mouse = {
      {"left drag", "orbits"},     {"right or middle drag", "pans"},
      {"wheel", "zooms"},          {"left click", "picks the limit surface (face, u, v, K, H, k1, k2, directions)"},
      {"drop a file", "opens it"},
  };
  return mouse;
}

namespace {
std::string join(const std::vector<HelpEntry>& rows, const char* title) {
  std::string s = title;
  size_t line = s.size();
  for (size_t i = 0; i < rows.size(); ++i) {
    std::string item = std::string(rows[i].keys) + " " + rows[i].action + (i + 1 < rows.size() ? "," : ".");
    if (line + item.size() + 1 > 100) s += "\n ", line = 1;
    s += " " + item, line += item.size() + 1;
  }
  return s + "\n";
}
}  // namespace

std::string help_footer() {
  return join(key_help(), "Keys:") + join(mouse_help(), "Mouse:") +
         "Scripted input (--keys): one token a frame: a key character as above ('.': no key), [enter], [esc],\n"
         "  [tab], [type:TEXT] (characters into the focused text field), [click:X,Y] (left click at pixel X,Y);\n"
         "  a script without q ends 3 frames after its last token. --quit-after N ends after N frames.";
}

void draw_help_window(bool& open) {
  if (!open) return;
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  ImGui::SetNextWindowPos(ImVec2(vp->Pos.x + vp->Size.x * 0.5f, vp->Pos.y + vp->Size.y * 0.5f), ImGuiCond_Appearing,
                          ImVec2(0.5f, 0.5f));
  if (!ImGui::Begin("help (h or ?)", &open, ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoCollapse)) {
    ImGui::End();
    return;
  }
  for (const auto* table : {&key_help(), &mouse_help()}) {
    if (ImGui::BeginTable(table == &key_help() ? "keys" : "mouse", 2, ImGuiTableFlags_RowBg)) {
      ImGui::TableSetupColumn(table == &key_help() ? "key" : "mouse");
      ImGui::TableSetupColumn("action");
      ImGui::TableHeadersRow();
      for (const HelpEntry& e : *table) {
        ImGui::TableNextRow();
        ImGui::TableSetColumnIndex(0);
        ImGui::TextUnformatted(e.keys);
        ImGui::TableSetColumnIndex(1);
        ImGui::TextUnformatted(e.action);
      }
      ImGui::EndTable();
    }
    ImGui::Spacing();
  }
  ImGui::End();
}

}  // namespace subdiv::viewer
