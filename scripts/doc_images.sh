#!/usr/bin/env bash
# Regenerates the pictures of README.md and docs/RENDERING.md that are plain renders, with the
# commands the docs show (run from anywhere after scripts/build.sh; needs ../shared).
# Before/after comparison images are made by the tests' and docs' own commands, not here.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
bin="$root/build/bin/subdiv"
S="$root/../shared"
SPOT="$S/models/meshes/spot_control_mesh.obj"
img="$root/docs/images"
q=-q
"$bin" sheet "$SPOT" -o "$img/sheet_spot.png" --tile 256 --env "$S/envmaps/lebombo_1k.hdr" $q
"$bin" render "$S/models/opensubdiv/catmark_cube_creases1.obj" -o "$img/cube_creases_cage_wire.png" --size 320x320 \
  --level 2 --cage --wire $q
"$bin" render "$SPOT" -o "$img/curvature_mean.png" --size 320x320 --shading curvature:mean --level 3 $q
"$bin" render "$SPOT" -o "$img/curvature_gaussian.png" --size 320x320 --shading curvature:gaussian --level 3 $q
for m in hard pcf pcss; do
  "$bin" render "$SPOT" -o "$img/shadows_$m.png" --size 320x320 --level 3 --shadows $m \
    --light -120,40 $q
done
for e in lebombo_1k venice_sunset_1k studio_small_03_1k; do
  "$bin" render "$SPOT" -o "$img/env_$e.png" --size 320x320 --level 3 --shading env --env "$S/envmaps/$e.hdr" $q
done
"$bin" render "$SPOT" -o "$img/mirror_venice.png" --size 320x320 --level 3 --shading mirror \
  --env "$S/envmaps/venice_sunset_1k.hdr" $q
# The main job's sheets (README): scripts/demo.sh writes them to out/ (the smoothing one is copied
# from out/genus2-smooth-sheet.png after a demo run).
"$bin" sheet "$root/models/creased_cube.obj" -o "$img/main_job_creased_cube_sheet.png" $q
echo "wrote the gallery images in $img"
