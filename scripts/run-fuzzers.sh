#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, ASan + UBSan) in build-fuzz and runs each for
# SECONDS (default 60) on a temporary copy of its seed corpus in fuzz/corpus/.
# Nothing is written into the repository; crash reproducers are kept in the temp
# folder printed at the end. Exit status: non-zero if any target crashed.
#   scripts/run-fuzzers.sh [SECONDS] [TARGET...]
# Env: LRC_FUZZ_JOBS (ninja -j, default 1), LRC_FUZZ_BUILD (build dir, default build-fuzz).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
seconds="${1:-60}"
shift || true
build="${LRC_FUZZ_BUILD:-$root/build-fuzz}"
jobs="${LRC_FUZZ_JOBS:-1}"
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(fuzz_asset_load fuzz_import_obj fuzz_import_off fuzz_import_ply fuzz_import_gltf fuzz_gltf_material fuzz_roi_spec)

# Everything gets ASan + UBSan and libFuzzer's coverage instrumentation
# (fuzzer-no-link: no libFuzzer main); only the fuzz executables add -fsanitize=fuzzer.
san="-fsanitize=address,undefined,fuzzer-no-link -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
if [ -f "$build/CMakeCache.txt" ] && ! grep -q fuzzer-no-link "$build/CMakeCache.txt"; then
  rm -rf "$build"  # configured by an older version of this script (no coverage in the libraries)
fi
if [ ! -f "$build/build.ninja" ]; then
  CC=clang CXX=clang++ cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DLRC_BUILD_FUZZ=ON -DLRC_BUILD_TESTS=OFF -DLRC_BUILD_DEMO=OFF -DLRC_BUILD_BENCH=OFF -DLRC_BUILD_TOOLS=OFF \
    -DLRC_INSTALL=OFF -DCMAKE_C_FLAGS="$san" -DCMAKE_CXX_FLAGS="$san" \
    -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined"
fi
ninja -C "$build" -j"$jobs" "${targets[@]}" lrc_fuzz_make_asset_seeds

work="$(mktemp -d "${TMPDIR:-/tmp}/lrc-fuzz-XXXXXX")"
echo "fuzz work folder: $work"
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
failed=()
for t in "${targets[@]}"; do
  corpus="$work/$t/corpus"
  mkdir -p "$corpus" "$work/$t/artifacts"
  [ -d "$root/fuzz/corpus/$t" ] && cp -R "$root/fuzz/corpus/$t/." "$corpus/"
  [ "$t" = fuzz_asset_load ] && "$build/fuzz/lrc_fuzz_make_asset_seeds" "$corpus" >/dev/null
  dict=()
  [ -f "$root/fuzz/$t.dict" ] && dict=(-dict="$root/fuzz/$t.dict")
  echo "== $t: ${seconds}s on $(ls "$corpus" | wc -l) seeds"
  if "$build/fuzz/$t" "$corpus" "${dict[@]}" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
       -max_len=65536 -print_final_stats=1 -artifact_prefix="$work/$t/artifacts/" >"$work/$t/log.txt" 2>&1; then
    echo "   ok: $(grep -E '^stat::number_of_executed_units' "$work/$t/log.txt" | awk '{print $2}') runs," \
         "corpus $(ls "$corpus" | wc -l) files, $(grep -o 'cov: [0-9]*' "$work/$t/log.txt" | tail -1)"
  else
    echo "   CRASH: see $work/$t/log.txt and $work/$t/artifacts/"
    grep -E 'ERROR: |runtime error|SUMMARY|Test unit written' "$work/$t/log.txt" | head -5 | sed 's/^/   /'
    failed+=("$t")
  fi
done
if [ ${#failed[@]} -gt 0 ]; then
  echo "crashed: ${failed[*]} (reproducers kept in $work)"
  exit 1
fi
echo "all fuzzers ran ${seconds}s without a crash"
rm -rf "$work"
