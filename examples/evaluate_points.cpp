// Evaluate the exact limit surface at (face, u, v) points: position, unit normal, Gaussian and
// mean curvature, as the columns x,y,z,nx,ny,nz,K,H of `subdiv eval` (same numbers, %.17g).
//   evaluate_points IN FACE U V [FACE U V ...]
#include <subdiv/subdiv.h>

#include <cstdio>
#include <exception>
#include <string>

int main(int argc, char** argv) {
  if (argc < 5 || (argc - 2) % 3 != 0) {
    std::fprintf(stderr, "usage: %s IN FACE U V [FACE U V ...]\n", argv[0]);
    return 2;
  }
  try {
    const subdiv::Mesh mesh = subdiv::read_mesh(argv[1]);
    const subdiv::LimitEvaluator eval(mesh);  // analyses every face once
    std::printf("face,u,v,x,y,z,nx,ny,nz,K,H\n");
    for (int i = 2; i + 2 < argc; i += 3) {
      const int face = std::stoi(argv[i]);
      const double u = std::stod(argv[i + 1]), v = std::stod(argv[i + 2]);
      if (face < 0 || face >= eval.n_faces() || !eval.face_domain_contains(face, u, v)) {
        std::fprintf(stderr, "evaluate_points: (%d, %g, %g) is not a point of a face\n", face, u, v);
        return 1;
      }
      const subdiv::LimitPoint p = eval.evaluate(face, u, v);  // P and its derivatives
      const subdiv::Differential d = subdiv::differential(p);  // normal, K, H, k1, k2
      std::printf("%d,%.17g,%.17g", face, u, v);
      for (double x : {p.P[0], p.P[1], p.P[2], d.normal[0], d.normal[1], d.normal[2], d.K, d.H})
        std::printf(",%.17g", x);
      std::printf("\n");
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "evaluate_points: %s\n", e.what());
    return 1;
  }
  return 0;
}
