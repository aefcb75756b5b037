// libFuzzer target: the `eval --at SAMPLES.csv` reader (apps/cli/sample_csv.h) against a fixed
// mesh with quads, a triangle, a pentagon, a hole and a boundary. A refused file gives one line
// "fuzz.csv:ROW: ..."; every accepted sample lies on a non-hole face and evaluates to a finite point.
#include "apps/cli/commands.h"
#include "apps/cli/sample_csv.h"
#include "fuzz/fuzz_check.h"
#include "mesh/mesh_io.h"

#include <cmath>
#include <cstdint>
#include <sstream>

using namespace subdiv;

namespace {

const char* kMesh =
    "v 0 0 0\nv 1 0 0\nv 2 0 0\nv 0 1 0\nv 1 1 0.5\nv 2 1 0\nv 0 2 0\nv 1 2 0\nv 2 2 0\nv 3 1 0\nv 1.5 3 0\n"
    "f 1 2 5 4\nf 2 3 6 5\nf 4 5 8 7\nf 5 6 9 8\nf 3 10 6\nf 8 9 11 11\n";

const LimitEvaluator& evaluator() {
  static const Mesh mesh = [] {
    // Face 5 would repeat a vertex; give it a real pentagon and make face 4 a hole.
    std::string text(kMesh);
    text.replace(text.find("f 8 9 11 11"), 11, "f 8 9 6 10 11");
    text += "t hole 1/0/0 4\n";
    std::istringstream in(text);
    return build_mesh(read_obj_polygons(in, "fixed.obj"), "fixed.obj");
  }();
  static const LimitEvaluator eval(mesh);
  return eval;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const LimitEvaluator& eval = evaluator();
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  std::vector<cli::Sample> samples;
  try {
    samples = cli::read_samples(in, "fuzz.csv", eval);
  } catch (const cli::CliError& e) {
    fuzz::check_message(e.what(), "fuzz.csv");
    return 0;
  }
  for (size_t i = 0; i < samples.size() && i < 16; ++i) {
    const cli::Sample& s = samples[i];
    fuzz::check(s.face >= 0 && s.face < eval.n_faces() && eval.face_method(s.face) != FaceMethod::Hole,
                "accepted a sample on a hole or missing face");
    const LimitPoint p = eval.evaluate(s.face, s.u, s.v);
    for (int c = 0; c < 3; ++c) fuzz::check(std::isfinite(p.P[c]), "limit point not finite");
  }
  return 0;
}
