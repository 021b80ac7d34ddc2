#!/usr/bin/env bash
# The main job (README's first command): build the libraries, the tools and the demo
# (not the tests nor the benchmarks: scripts/test.sh builds those), bake the bundled
# procedural characters (the build does it with offline/'s lrc-make-samples and
# lrc-bake: build/samples/*.lrc), pose one with
# lrc-pose, bake and pose a real mesh from ../shared/meshes when it is there (and
# morph the cat's two poses into a glTF; bake fox.glb with its skin, lrc-bake --rig
# skin), then run the demo: windowed where there is a display, headless (PNG frames)
# otherwise, playing the fox's Walk clip (lrc beside linear blend skinning) when
# the fox is there, and the bundled samples (the skinned arm's twist clip too).
set -euo pipefail
cd "$(dirname "$0")/.."
build=${LRC_BUILD_DIR:-build}
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DLRC_BUILD_TESTS=OFF -DLRC_BUILD_BENCH=OFF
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

fox=()
if [[ -f $meshes/fox.glb ]]; then
  echo "== the fox from $meshes: bake its skin (one handle per dominant joint, clips included)"
  "$build"/offline/lrc-bake "$meshes"/fox.glb --rig skin -o "$build"/fox.lrc
  fox=("$build"/fox.lrc --clip Walk --source "$meshes"/fox.glb)  # textured as authored
fi

if [[ -n ${DISPLAY:-}${WAYLAND_DISPLAY:-} ]]; then
  echo "== lrc-demo (windowed; keys in docs/demo.md)"
  "$build"/demo/lrc-demo "${fox[@]}"
else
  out=${LRC_DEMO_OUT:-$build/demo-frames}
  echo "== no display: lrc-demo --headless, PNG frames into $out"
  if ((${#fox[@]})); then
    echo "-- fox.glb's Walk clip, textured: lrc (left) beside linear blend skinning (right)"
    "$build"/demo/lrc-demo --headless --frames 24 --dt 0.05 --size 800x600 --scene "${fox[@]}" --out "$out/fox-walk"
  fi
  for scene in creature cactus figure arm morph; do
    "$build"/demo/lrc-demo --headless --frames 24 --size 800x600 --scene "$scene" --out "$out/$scene"
  done
  echo "PNG frames: $(ls "$out"/*/frame_*.png | wc -l) in $out/"
fi
