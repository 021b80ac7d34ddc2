#!/usr/bin/env bash
# The house rules a compiler does not check (docs/style in issue 29's terms):
#   - every C/C++ file is formatted by .clang-format (clang-format 14);
#   - every function in the runtime/ and offline/ libraries is under 80 lines
#     (clang-tidy's readability-function-size, headers included).
# usage: scripts/lint.sh [BUILD_DIR]   (BUILD_DIR has compile_commands.json: configure
# with -DCMAKE_EXPORT_COMPILE_COMMANDS=ON; scripts/test.sh does). Exit 1 on a finding.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
status=0

mapfile -t sources < <(git ls-files '*.cpp' '*.hpp' '*.h' '*.c')
if ! clang-format --dry-run --Werror "${sources[@]}" 2> /tmp/lrc-lint-format.$$; then
  echo "lint: files not formatted by .clang-format (run: git ls-files '*.cpp' '*.hpp' '*.h' '*.c' | xargs clang-format -i):"
  grep -o '^[^:]*:[0-9]*' /tmp/lrc-lint-format.$$ | sort -u | head -40
  status=1
fi
rm -f /tmp/lrc-lint-format.$$

if [[ ! -f $build/compile_commands.json ]]; then
  echo "lint: $build/compile_commands.json is missing (configure with -DCMAKE_EXPORT_COMPILE_COMMANDS=ON)" >&2
  exit 2
fi
mapfile -t libraries < <(git ls-files 'runtime/src/*.cpp' 'offline/src/*.cpp')
config='{CheckOptions: [{key: readability-function-size.LineThreshold, value: 79}]}'
long=$(printf '%s\n' "${libraries[@]}" |
  xargs -P "${LRC_JOBS:-$(nproc)}" -n 4 clang-tidy -p "$build" --quiet \
    --extra-arg=-std=c++17 --extra-arg=-Wno-unknown-warning-option \
    --header-filter="$PWD/(runtime|offline)/.*" --checks='-*,readability-function-size' \
    --config="$config" 2> /dev/null |
  grep -E 'warning: function|error:' | sed "s|$PWD/||" | sort -u || true)
if [[ -n $long ]]; then
  echo "lint: functions of 80 lines or more in the libraries (or files clang-tidy cannot parse):"
  echo "$long"
  status=1
fi
((status == 0)) && echo "lint: formatted, and every library function is under 80 lines"
exit $status
