// optimize/ has no algorithms yet (see the issues); this translation unit only
// gives the static library an object so the layered build links.
namespace subdiv::optimize {
int layer_version() { return 0; }
}  // namespace subdiv::optimize
