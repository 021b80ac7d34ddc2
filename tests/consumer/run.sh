#!/usr/bin/env bash
# Proves that engines can link the runtime the usual ways:
#   (a) install BUILD_DIR, find_package(lrc) + lrc::runtime (C++ app and the C99 API test);
#   (b) add_subdirectory(<repo> EXCLUDE_FROM_ALL) with everything but the runtime OFF;
#   (c) every runtime/src/*.cpp compiles alone with -fno-exceptions -fno-rtti -Werror;
#   (d) a project baking through add_custom_command(DEPFILE) with lrc-bake -MD rebakes
#       exactly when the .gltf's external buffer is touched.
# Usage: tests/consumer/run.sh BUILD_DIR   (a built top-level build with LRC_INSTALL ON)
# Environment: LRC_JOBS (parallel jobs, default 2), LRC_KEEP_TMP=1 keeps the temp dir.
# Last line: "consumer: N passed, M failed"; exit status non-zero on any failure.
set -euo pipefail

if [[ $# -ne 1 ]]; then
  echo "usage: $0 BUILD_DIR" >&2
  exit 2
fi
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
build=$(cd "$1" && pwd)
jobs=${LRC_JOBS:-2}
tmp=$(mktemp -d "${TMPDIR:-/tmp}/lrc-consumer.XXXXXX")
passed=0

cleanup() {
  local rc=$?
  if [[ $rc -ne 0 ]]; then
    echo "consumer: FAILED (exit $rc); outputs kept in $tmp"
    echo "consumer: $passed passed, 1 failed"
  elif [[ ${LRC_KEEP_TMP:-0} != 1 ]]; then
    rm -rf "$tmp"
  fi
  exit $rc
}
trap cleanup EXIT

step() { echo; echo "== consumer: $*"; }
run() { echo "+ $*" >&2; "$@"; }
pass() { passed=$((passed + 1)); echo "ok: $*"; }

generator=()
if command -v ninja > /dev/null; then generator=(-G Ninja); fi
build_type=(-DCMAKE_BUILD_TYPE=Release)
echo "consumer: repo $root, build $build, temp $tmp"

# ---------------------------------------------------------------- (a) install + find_package
step "(a) install $build into $tmp/prefix"
run cmake --install "$build" --prefix "$tmp/prefix" > "$tmp/install.log"
for f in include/lrc/lrc.hpp include/lrc/lrc.h; do
  [[ -f $tmp/prefix/$f ]] || { echo "missing after install: $f"; exit 1; }
done
config=$(find "$tmp/prefix" -name lrcConfig.cmake | head -n 1)
[[ -n $config ]] || { echo "missing after install: lrcConfig.cmake"; exit 1; }
[[ -f $(dirname "$config")/lrcTargets.cmake ]] || { echo "missing after install: lrcTargets.cmake"; exit 1; }
pass "installed headers lrc.hpp, lrc.h and package ${config#"$tmp/prefix/"}"

# The pipeline tools and the demo come with the package whenever they were built (top-level install rules).
for tool in lrc-bake lrc-pose lrc-morph lrc-demo; do
  built=$(find "$build/offline" "$build/runtime" "$build/demo" -maxdepth 1 -name "$tool" -type f 2> /dev/null | head -n 1)
  [[ -n $built ]] || { echo "note: $tool was not built in $build: not expected in the prefix"; continue; }
  [[ -x $tmp/prefix/bin/$tool ]] || { echo "missing after install: bin/$tool"; exit 1; }
  version=$(run "$tmp/prefix/bin/$tool" --version)
  [[ $version =~ ^$tool\ [0-9]+\.[0-9]+\.[0-9]+\ \(asset\ format\ [0-9]+\)$ ]] || { echo "bin/$tool --version printed: $version"; exit 1; }
  pass "installed bin/$tool: $version"
done
# The installed demo plays the installed samples (PREFIX/share/lrc/samples), not the build's.
if [[ -x $tmp/prefix/bin/lrc-demo && -f $build/samples/cactus.lrc ]]; then
  [[ -f $tmp/prefix/share/lrc/samples/cactus.lrc ]] || { echo "missing after install: share/lrc/samples/cactus.lrc"; exit 1; }
  demo_out=$(run "$tmp/prefix/bin/lrc-demo" --headless --frames 1 --size 32x32 --scene=cactus --out "$tmp/demo-frames") || {
    echo "$demo_out"; exit 1; }
  [[ $demo_out == *"($tmp/prefix/share/lrc/samples/cactus.lrc)"* ]] || { echo "installed lrc-demo did not play the installed cactus: $demo_out"; exit 1; }
  [[ -f $tmp/demo-frames/frame_0000.png ]] || { echo "installed lrc-demo wrote no frame: $(ls "$tmp/demo-frames")"; exit 1; }
  pass "installed bin/lrc-demo renders share/lrc/samples/cactus.lrc headless"
fi

step "(a) configure and build the find_package consumer"
run cmake -S "$here/find_package" -B "$tmp/find_package" "${generator[@]}" "${build_type[@]}" \
  -DCMAKE_PREFIX_PATH="$tmp/prefix" > "$tmp/find_package.configure.log" || { cat "$tmp/find_package.configure.log"; exit 1; }
run cmake --build "$tmp/find_package" -j "$jobs" || exit 1
pass "find_package(lrc) consumer builds (C++ app and C99 c_api_test)"

# Sample assets: the demo's cactus when it was built, and a strip baked here
# (float and double) whenever lrc-bake was built, so this works with the demo off.
assets=()
if [[ -f $build/samples/cactus.lrc ]]; then assets+=("$build/samples/cactus.lrc"); fi
if [[ -x $build/offline/lrc-bake ]]; then
  step "bake a small strip with $build/offline/lrc-bake"
  awk 'BEGIN { nx = 21; ny = 5; print "# lrc consumer test strip, 2 x 0.4";
    for (j = 0; j < ny; j++) for (i = 0; i < nx; i++) printf "v %.4f %.4f 0\n", i * 0.1, j * 0.1;
    for (j = 0; j < ny - 1; j++) for (i = 0; i < nx - 1; i++) {
      a = j * nx + i + 1; b = a + 1; c = a + nx; d = c + 1;
      printf "f %d %d %d\nf %d %d %d\n", a, b, d, a, d, c } }' > "$tmp/strip.obj"
  cat > "$tmp/strip.json" <<'EOF'
{"rois": [{"name": "tail",
  "region": {"sphere": {"center": [2.0, 0.2, 0.0], "radius": 1.2}},
  "handles": [{"name": "tip", "select": {"sphere": {"center": [2.0, 0.2, 0.0], "radius": 0.25}}}]}]}
EOF
  run "$build/offline/lrc-bake" "$tmp/strip.obj" --spec "$tmp/strip.json" -o "$tmp/strip.lrc" --quiet
  run "$build/offline/lrc-bake" "$tmp/strip.obj" --spec "$tmp/strip.json" -o "$tmp/strip-double.lrc" \
    --precision double --quiet
  assets+=("$tmp/strip.lrc" "$tmp/strip-double.lrc")
  pass "baked strip.lrc and strip-double.lrc"
fi
# A build that bakes through add_custom_command(DEPFILE) with lrc-bake -MD: a .gltf
# whose buffer is an external file (lrc-pose's own .gltf of the strip, its base64
# buffer moved into strip-src/bar.bin); touching only that file rebakes, nothing else does.
if [[ -x $build/offline/lrc-bake && -x $build/runtime/lrc-pose ]]; then
  step "(d) add_custom_command(DEPFILE) with lrc-bake -MD: a touched external buffer rebakes"
  src=$tmp/strip-src
  mkdir -p "$src"
  run "$build/runtime/lrc-pose" "$tmp/strip.lrc" -o "$src/embedded.gltf"
  grep -o 'base64,[^"]*' "$src/embedded.gltf" | cut -d, -f2 | base64 -d > "$src/bar.bin"
  sed -E 's#"uri":"data:application/octet-stream;base64,[^"]*"#"uri":"bar.bin"#' "$src/embedded.gltf" > "$src/bar.gltf"
  rm "$src/embedded.gltf"
  cp "$tmp/strip.json" "$src/spec.json"
  run cmake -S "$here/depfile" -B "$tmp/depfile" "${generator[@]}" -DLRC_BAKE="$build/offline/lrc-bake" \
    -DLRC_ASSET_SOURCES="$src" > "$tmp/depfile.configure.log" || { cat "$tmp/depfile.configure.log"; exit 1; }
  bakes() { cmake --build "$tmp/depfile" 2>&1 | grep -c "lrc-bake bar.gltf -> bar.lrc" || true; }
  [[ $(bakes) == 1 ]] || { echo "depfile: the first build did not bake"; exit 1; }
  grep -q "/bar.bin" "$tmp/depfile/bar.lrc.d" || { echo "depfile: bar.lrc.d does not name bar.bin:"; cat "$tmp/depfile/bar.lrc.d"; exit 1; }
  [[ $(bakes) == 0 ]] || { echo "depfile: a second build with nothing changed baked again"; exit 1; }
  sleep 1 && touch "$src/bar.bin"
  [[ $(bakes) == 1 ]] || { echo "depfile: touching only bar.bin did not rebake"; exit 1; }
  [[ $(bakes) == 0 ]] || { echo "depfile: the build after the rebake baked again"; exit 1; }
  pass "add_custom_command(DEPFILE) rebakes after touching only the external buffer, and only then"
fi
if [[ ${#assets[@]} -eq 0 ]]; then
  echo "no sample asset: build the demo (samples/cactus.lrc) or the offline baker (offline/lrc-bake) in $build"
  exit 1
fi

for asset in "${assets[@]}"; do
  step "(a) run the consumers on $(basename "$asset")"
  run "$tmp/find_package/app" "$asset"
  pass "find_package app on $(basename "$asset")"
  run "$tmp/find_package/c_api_test" "$asset" > "$tmp/c_api_test.log" || { cat "$tmp/c_api_test.log"; exit 1; }
  tail -n 1 "$tmp/c_api_test.log"
  tail -n 1 "$tmp/c_api_test.log" | grep -Eq '^[1-9][0-9]* passed, 0 failed$' || { cat "$tmp/c_api_test.log"; exit 1; }
  pass "C API test on $(basename "$asset")"
done

# ---------------------------------------------------------------- (b) add_subdirectory
step "(b) configure and build the add_subdirectory consumer (runtime only)"
run cmake -S "$here/add_subdirectory" -B "$tmp/add_subdirectory" "${generator[@]}" "${build_type[@]}" \
  -DLRC_SOURCE_DIR="$root" > "$tmp/add_subdirectory.configure.log" || { cat "$tmp/add_subdirectory.configure.log"; exit 1; }
run cmake --build "$tmp/add_subdirectory" -j "$jobs" || exit 1
pass "add_subdirectory consumer configures without any find_package() and builds"
run "$tmp/add_subdirectory/app" "${assets[0]}"
pass "add_subdirectory app on $(basename "${assets[0]}")"

# ---------------------------------------------------------------- (c) no exceptions, no RTTI
step "(c) compile each runtime source alone: g++ -std=c++17 -fno-exceptions -fno-rtti -Wall -Wextra -Werror"
mkdir -p "$tmp/objects"
count=0
for source in "$root"/runtime/src/*.cpp; do
  # version.cpp gets the project version from CMake; any value proves it compiles alone.
  run g++ -std=c++17 -fno-exceptions -fno-rtti -Wall -Wextra -Werror -I "$root/runtime/include" \
    -DLRC_VERSION_MAJOR=0 -DLRC_VERSION_MINOR=0 -DLRC_VERSION_PATCH=0 -c "$source" -o "$tmp/objects/$(basename "$source" .cpp).o"
  count=$((count + 1))
done
pass "$count runtime sources compile with exceptions and RTTI off"
if [[ $(uname -m) == x86_64 ]]; then
  # The AVX build as a vendoring engine would add it (docs/runtime.md, "The AVX build"):
  # solve_avx.cpp with -mavx, the dispatch with LRC_SOLVE_AVX.
  run g++ -std=c++17 -fno-exceptions -fno-rtti -Wall -Wextra -Werror -I "$root/runtime/include" -mavx -DLRC_SOLVE_AVX=1 \
    -c "$root/runtime/src/solve_avx.cpp" -o "$tmp/objects/solve_avx_mavx.o"
  run g++ -std=c++17 -fno-exceptions -fno-rtti -Wall -Wextra -Werror -I "$root/runtime/include" -DLRC_SOLVE_AVX=1 \
    -c "$root/runtime/src/solve_dispatch.cpp" -o "$tmp/objects/solve_dispatch_avx.o"
  nm -C "$tmp/objects/solve_avx_mavx.o" > "$tmp/solve_avx.nm"
  grep -q "solve4_supernodal_avx" "$tmp/solve_avx.nm" || { echo "consumer: solve_avx.cpp with -mavx defines no solve4_supernodal_avx" >&2; exit 1; }
  pass "the AVX build compiles alone (solve_avx.cpp with -mavx, solve_dispatch.cpp with LRC_SOLVE_AVX)"
fi
run gcc -std=c99 -Wall -Wextra -Wpedantic -Werror -I "$root/runtime/include" -fsyntax-only -x c "$root/runtime/include/lrc/lrc.h"
run g++ -std=c++17 -Wall -Wextra -Wpedantic -Werror -I "$root/runtime/include" -fsyntax-only -x c++ "$root/runtime/include/lrc/lrc.h"
pass "lrc.h is valid C99 and C++17 on its own"

echo
echo "consumer: $passed passed, 0 failed"
