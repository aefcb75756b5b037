#include "subdiv/tessellate/curvature_field.h"
#include "render/gl/shading_choice.h"

#include <stdexcept>

namespace subdiv::render {

ShadingChoice parse_shading(const std::string& text) {
  ShadingChoice c;
  std::string head = text.substr(0, text.find(':'));
  std::string field = text.find(':') == std::string::npos ? "" : text.substr(text.find(':') + 1);
  if (head == "curvature") {
    c.shading = Shading::Curvature;
    if (!field.empty()) c.field = parse_curvature_field(field);
    return c;
  }
  if (!field.empty()) throw std::invalid_argument("shading '" + text + "': only curvature takes a :FIELD");
  if (head == "phong")
    c.shading = Shading::Phong;
  else if (head == "env")
    c.shading = Shading::Env;
  else if (head == "mirror")
    c.shading = Shading::Mirror;
  else if (head == "prt")
    c.shading = Shading::Prt;
  else
    throw std::invalid_argument("unknown shading '" + text + "' (phong, curvature[:FIELD] with FIELD one of " +
                                curvature_field_names() + ", env, mirror, prt)");
  return c;
}

ShadowMode parse_shadow_mode(const std::string& t) {
  if (t == "none") return ShadowMode::None;
  if (t == "hard") return ShadowMode::Hard;
  if (t == "pcf") return ShadowMode::Pcf;
  if (t == "pcss") return ShadowMode::Pcss;
  throw std::invalid_argument("unknown shadow mode '" + t + "' (none, hard, pcf, pcss)");
}

std::string shadow_mode_name(ShadowMode m) {
  switch (m) {
    case ShadowMode::None:
      return "none";
    case ShadowMode::Hard:
      return "hard";
    case ShadowMode::Pcf:
      return "pcf";
    case ShadowMode::Pcss:
      return "pcss";
  }
  return "?";
}

}  // namespace subdiv::render
