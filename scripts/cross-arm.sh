#!/usr/bin/env bash
# ARM stage: cross-builds the runtime and the runtime-only tests for aarch64 (NEON
# solve kernel) and armhf (Debian's default -mfpu=vfpv3-d16: no NEON, so the scalar
# kernel) with Debian's cross compilers and the toolchain files in cmake/toolchains/,
# and runs them under qemu-user:
#   lrc_portable_tests  the committed golden asset posed to its pinned x86 positions
#                       (within 1e-6), the float solve kernel against double, and a
#                       static_assert that the target compiled its intended kernel;
#   lrc_thread_tests    concurrent jobs on one shared asset, bit-equal to one thread;
#   c_api_test          the C99 consumer test (tests/consumer) on the golden asset.
# It also checks the machine code: the aarch64 library's solve (solve_dispatch.o)
# uses NEON vector arithmetic (fmul/fmls on .4s), the armhf one none (no NEON q
# registers, in solve_dispatch.o and pose_job.o).
# Packages: g++-aarch64-linux-gnu g++-arm-linux-gnueabihf qemu-user (setup-debian.sh).
#   scripts/cross-arm.sh [aarch64|armhf ...]      (default: both)
# Env: LRC_CROSS_BUILD (build folder prefix, default build-cross), LRC_CROSS_JOBS (default 2),
#   LRC_CROSS_FLAGS (extra C/C++ flags for a fresh build folder, e.g. "-mfpu=neon" on
#   armhf for its NEON kernel, or "-ffp-contract=off"), LRC_CROSS_KERNEL (the kernel to
#   expect when those flags change it: neon or scalar).
# Last line: "cross-arm: N passed, 0 failed" (N = targets); non-zero exit on any failure.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
prefix="${LRC_CROSS_BUILD:-$root/build-cross}"
jobs="${LRC_CROSS_JOBS:-2}"
targets=("$@")
((${#targets[@]})) || targets=(aarch64 armhf)
start=$SECONDS
passed=0

for target in "${targets[@]}"; do
  case $target in
    aarch64) triple=aarch64-linux-gnu qemu=qemu-aarch64 kernel=${LRC_CROSS_KERNEL:-neon} ;;
    armhf) triple=arm-linux-gnueabihf qemu=qemu-arm kernel=${LRC_CROSS_KERNEL:-scalar} ;;
    *) echo "cross-arm: unknown target '$target' (aarch64 or armhf)" >&2; exit 2 ;;
  esac
  for tool in "$triple-g++" "$triple-gcc" "$triple-objdump" "$qemu"; do
    command -v "$tool" > /dev/null || { echo "cross-arm: $tool is missing (scripts/setup-debian.sh installs it)" >&2; exit 1; }
  done
  build="$prefix-$target"
  echo "== cross-arm: $target ($triple, $kernel solve kernel) in $build"
  t0=$SECONDS
  if [ ! -f "$build/build.ninja" ]; then
    cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
      -DCMAKE_TOOLCHAIN_FILE="$root/cmake/toolchains/$triple.cmake" \
      -DCMAKE_C_FLAGS="${LRC_CROSS_FLAGS:-}" -DCMAKE_CXX_FLAGS="${LRC_CROSS_FLAGS:-}" \
      -Ddoctest_DIR="$root/cmake/toolchains/host-doctest" \
      -DLRC_WARNINGS_AS_ERRORS=ON -DLRC_BUILD_OFFLINE=OFF -DLRC_BUILD_TOOLS=OFF -DLRC_BUILD_DEMO=OFF \
      -DLRC_BUILD_BENCH=OFF -DLRC_BUILD_TESTS=ON -DLRC_INSTALL=OFF > /dev/null
  fi
  ninja -C "$build" -j"$jobs" lrc_runtime lrc_portable_tests lrc_thread_tests > /dev/null
  "$triple-gcc" -std=c99 -O2 -Wall -Wextra -Wpedantic -Werror -I "$root/runtime/include" \
    "$root/tests/consumer/c_api_test.c" "$build/runtime/liblrc_runtime.a" -lstdc++ -lm -o "$build/c_api_test"
  t1=$SECONDS

  # The machine code: the solve (solve_dispatch.o: the baseline build of
  # cholesky_solve4_supernodal and of the batch, the only build on ARM), NEON's 4-lane
  # float multiply and subtract (aarch64: fmul/fsub/fmls on .4s; 32-bit:
  # vmul/vsub/vmls.f32 on q registers); the scalar kernel on 32-bit ARM: no
  # instruction names a q register (in pose_job.o either).
  for object in solve_dispatch pose_job; do
    [[ $object == pose_job && $kernel == neon ]] && continue
    dis="$build/$object.dis"
    "$triple-objdump" -d --no-show-raw-insn "$build/runtime/CMakeFiles/lrc_runtime.dir/src/$object.cpp.o" > "$dis"
    if [[ $kernel == neon ]]; then
      neon=$(grep -cE '\s(fmul|fsub|fmls|fmla)\s+v[0-9]+\.4s|\sv(mul|sub|mls|mla)\.f32\s+q[0-9]' "$dis" || true)
      ((neon > 0)) || { echo "cross-arm: $target: no NEON .4s float arithmetic in $object.o" >&2; exit 1; }
      echo "machine code: $neon NEON .4s float multiply/subtract instructions in $object.o"
    else
      neon=$(grep -cE '\sq[0-9]+\b' "$dis" || true)
      ((neon == 0)) || { echo "cross-arm: $target: $neon instructions use NEON q registers in $object.o" >&2; exit 1; }
      echo "machine code: no NEON (q register) instruction in $object.o: the scalar kernel"
    fi
  done

  # ctest runs each test through CMAKE_CROSSCOMPILING_EMULATOR ($qemu -L /usr/$triple).
  ctest --test-dir "$build" --output-on-failure -j 1 -R 'lrc_portable_tests|lrc_thread_tests'
  out=$("$qemu" -L "/usr/$triple" "$build/tests/lrc_portable_tests" --no-intro=true --force-colors=false -s)
  grep -E "MESSAGE: (solve kernel|golden pose):" <<< "$out" | sed 's/^.*MESSAGE: */  /' || true
  grep -q "solve kernel: $kernel," <<< "$out" || { echo "cross-arm: $target: expected the $kernel kernel" >&2; exit 1; }
  c_out=$("$qemu" -L "/usr/$triple" "$build/c_api_test" "$root/tests/data/golden-bar-v1.lrc")
  tail -n 1 <<< "$c_out"
  tail -n 1 <<< "$c_out" | grep -Eq '^[1-9][0-9]* passed, 0 failed$' || { echo "$c_out"; exit 1; }
  echo "cross-arm: $target passed (build $((t1 - t0)) s, qemu tests $((SECONDS - t1)) s)"
  passed=$((passed + 1))
done
echo "cross-arm: total $((SECONDS - start)) s"
echo "cross-arm: $passed passed, 0 failed"
