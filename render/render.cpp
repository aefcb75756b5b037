// Placeholder translation unit until the renderer lands (issue: Renderer).
namespace subdiv::render {
int layer_version() { return 0; }
}  // namespace subdiv::render
