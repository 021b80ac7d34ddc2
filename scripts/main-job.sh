#!/usr/bin/env bash
# The main job (README's first command): build everything, bake the bundled
# procedural characters (the build does it with offline/'s lrc-make-samples and
# lrc-bake: build/samples/*.lrc), pose one with
# lrc-pose, bake and pose a real mesh from ../shared/meshes when it is there (and
# morph the cat's two poses into a glTF), then
# run the demo: windowed where there is a display, headless (PNG frames) otherwise.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${LRC_BUILD_DIR:-build}
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build "$build" -j "${LRC_JOBS:-$(nproc)}"

echo "== bundled samples (baked at build time)"
ls -l "$build"/samples/*.lrc
"$build"/runtime/lrc-pose "$build"/samples/cactus.lrc --handle top/crown --rotate 1,0,0,40 \
  -o "$build"/samples/cactus-posed.obj --repeat 100

meshes=../shared/meshes
if [[ -f $meshes/cactus.off && -f $meshes/cactus.sel && -f $meshes/cactus.def ]]; then
  echo "== the survey cactus from $meshes: bake, then pose with its .def"
  "$build"/offline/lrc-bake "$meshes"/cactus.off --sel "$meshes"/cactus.sel -o "$build"/cactus-survey.lrc
  "$build"/runtime/lrc-pose "$build"/cactus-survey.lrc --handle roi/handle --def "$meshes"/cactus.def \
    -o "$build"/cactus-survey-posed.obj --repeat 100
fi

if [[ -f $meshes/cat-reference.obj && -f $meshes/cat-pose-01.obj ]]; then
  echo "== shape interpolation of Sumner's cat poses from $meshes: one glTF with 9 morph targets"
  "$build"/offline/lrc-morph "$meshes"/cat-reference.obj "$meshes"/cat-pose-01.obj --steps 10 -o "$build"/cat-morph.glb
fi

if [[ -n ${DISPLAY:-}${WAYLAND_DISPLAY:-} ]]; then
  echo "== lrc-demo (windowed; keys in docs/demo.md)"
  "$build"/demo/lrc-demo
else
  out=${LRC_DEMO_OUT:-$build/demo-frames}
  echo "== no display: lrc-demo --headless, PNG frames into $out"
  for scene in creature cactus figure morph; do
    "$build"/demo/lrc-demo --headless --frames 24 --size 800x600 --scene "$scene" --out "$out/$scene"
  done
  echo "PNG frames: $(ls "$out"/*/frame_*.png | wc -l) in $out/{creature,cactus,figure,morph}"
fi
