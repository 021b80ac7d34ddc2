#!/usr/bin/env bash
# The scalar stage: the runtime, lrc-pose and the portable tests built with
# -DLRC_NO_SIMD=ON (every kernel's scalar form, no AVX build; runtime/src/simd.hpp)
# in a build folder of their own; the portable tests run there, then the golden
# assets of tests/data and a skinned sample (lrc-make-samples' arm.lrc, clip frames
# with and without refinement) are posed by the SIMD build's lrc-pose and by the
# scalar one, and the outputs must be the same bytes (cmp).
# usage: scripts/no-simd.sh [SIMD_BUILD_DIR]   (default: $LRC_BUILD_DIR or build; its
#   lrc-pose and lrc-make-samples are built there when missing)
# Environment: LRC_NO_SIMD_BUILD_DIR (default build-no-simd), LRC_JOBS.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
jobs=${LRC_JOBS:-$(nproc)}
simd=${1:-${LRC_BUILD_DIR:-build}}
scalar=${LRC_NO_SIMD_BUILD_DIR:-build-no-simd}
t0=$SECONDS

echo "== no-simd: the scalar build in $scalar"
if [[ ! -f $scalar/build.ninja ]]; then
  cmake -S . -B "$scalar" -G Ninja -DCMAKE_BUILD_TYPE=Release -DLRC_WARNINGS_AS_ERRORS=ON -DLRC_NO_SIMD=ON \
    -DLRC_BUILD_OFFLINE=OFF -DLRC_BUILD_DEMO=OFF -DLRC_BUILD_BENCH=OFF -DLRC_BUILD_TESTS=ON \
    -DLRC_BUILD_TOOLS=ON -DLRC_INSTALL=OFF > /dev/null
fi
ninja -C "$scalar" -j"$jobs" lrc_runtime lrc-pose lrc_portable_tests > /dev/null
if [[ ! -f $simd/build.ninja ]]; then
  echo "no-simd: no SIMD build in $simd (configure it first, e.g. scripts/test.sh)" >&2
  exit 1
fi
cmake --build "$simd" -j "$jobs" --target lrc-pose lrc-make-samples > /dev/null
tool() { find "$1" -type f -executable -name "$2" -not -path '*/CMakeFiles/*' | head -1; }
pose_simd=$(tool "$simd" lrc-pose)
pose_scalar=$(tool "$scalar" lrc-pose)
samples=$(tool "$simd" lrc-make-samples)
[[ -n $pose_simd && -n $pose_scalar && -n $samples ]] || { echo "no-simd: a tool is missing" >&2; exit 1; }
t1=$SECONDS

out=$scalar/no-simd-poses
rm -rf "$out"
mkdir -p "$out/samples" "$out/simd" "$out/scalar"
"$samples" "$out/samples" > /dev/null
"$scalar/tests/lrc_portable_tests" --no-intro=true --force-colors=false > "$out/portable.log" ||
  { cat "$out/portable.log"; echo "no-simd: the portable tests failed in the scalar build" >&2; exit 1; }
grep -E "^\[doctest\] test cases|skipped all or part" "$out/portable.log"

# NAME ASSET ARGS...: one pose by both builds (OBJ: positions and normals as text; the
# crowd and refinement cases also go through the batched and the refined paths).
cases=0
pose() {
  local name=$1 asset=$2
  shift 2
  "$pose_simd" "$asset" "$@" -o "$out/simd/$name.obj" > "$out/simd/$name.log"
  "$pose_scalar" "$asset" "$@" -o "$out/scalar/$name.obj" > "$out/scalar/$name.log"
  if ! cmp "$out/simd/$name.obj" "$out/scalar/$name.obj"; then
    echo "no-simd: $name: the scalar build's pose differs from the SIMD build's" >&2
    diff "$out/simd/$name.obj" "$out/scalar/$name.obj" | head -8 >&2
    exit 1
  fi
  cases=$((cases + 1))
}
golden=tests/data/golden-bar-v1.lrc split=tests/data/split-bar-v1.lrc arm=$out/samples/arm.lrc
pose golden "$golden" --handle bend/tip --rotate 1,0,0,28.6479
pose golden-scale "$golden" --handle bend/tip --rotate 0,1,0,40 --scale 1.3 --translate 0,0.1,0.2
pose golden-rotation "$golden" --handle bend/tip --rotate 1,1,0,120 --blend rotation
pose golden-refine "$golden" --handle bend/tip --rotate 1,0,0,60 --refine
pose golden-free "$golden" --handle bend/tip --translate 0.2,0,0 --free-rotation --iterations 4 --tolerance 0
pose split "$split" --handle top/h0 --rotate 0,0,1,50 --handle middle/h1 --translate 0,0.1,0
pose split-rotation "$split" --handle top/h0 --rotate 0,0,1,200 --handle middle/h0 --rotate 1,0,0,30 \
  --blend rotation --refine
pose split-crowd "$split" --handle bottom/h0 --rotate 1,0,0,35 --instances 9 --threads 2 --batch
pose arm-twist "$arm" --animation twist --time 0.5
pose arm-twist-refine "$arm" --animation twist --time 0.5 --refine
pose arm-wave "$arm" --animation wave --time 0.25 --iterations 3 --tolerance 0
pose arm-wave-lbs "$arm" --animation wave --time 0.25 --skinning lbs
echo "no-simd: $cases poses byte-identical between the SIMD and the scalar build" \
  "(build $((t1 - t0)) s, tests and poses $((SECONDS - t1)) s)"
