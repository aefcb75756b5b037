#!/usr/bin/env bash
# docs/images/architecture.png: the library/program graph as CMake sees it (cmake --graphviz,
# options in CMakeGraphVizOptions.cmake), drawn by Graphviz's dot (Debian package graphviz).
# Usage: scripts/architecture_graph.sh [build folder to configure, default build-graph/]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$root/build-graph}"
command -v dot >/dev/null || { echo "architecture_graph: needs Graphviz's dot (apt-get install graphviz)"; exit 1; }
cmake -S "$root" -B "$build" -DSUBDIV_BUILD_TESTS=OFF -DSUBDIV_BUILD_BENCH=ON --graphviz="$build/graph/subdiv.dot" >/dev/null
mkdir -p "$root/docs/images"
# Without CMake's legend cluster: dotted arrows are private links, solid ones public.
python3 - "$build/graph/subdiv.dot" <<'PY'
import re, sys
s = open(sys.argv[1]).read()
s = re.sub(r'subgraph clusterLegend \{.*?\n\}\n', '', s, flags=re.S)
open(sys.argv[1], 'w').write(s)
PY
dot -Tpng -Gdpi=110 "$build/graph/subdiv.dot" -o "$root/docs/images/architecture.png"
echo "wrote docs/images/architecture.png"
