#!/usr/bin/env bash
# The assimp test models (Debian's assimp-testmodels) as an importer corpus: every
# OBJ, OFF, PLY and glTF file goes through `lrc-bake --inspect`, and one that is
# refused through `lrc-bake --inspect --repair`, each run within a time bound. Each
# file must import (ok), become bakeable by the repair (repair) or be refused with a
# named reason (refused: the first problem or error line, its path left out); a
# crash, a hang or a sanitizer report fails, and so does an outcome that differs
# from the expected list (tests/corpus/assimp-corpus.txt, one "FILE<TAB>OUTCOME" a line).
#   tests/corpus/assimp_corpus.sh LRC_BAKE EXPECTED [--write]   (--write: rewrite EXPECTED)
# Exit 0: all as expected; 1: a failure; 77: the package is absent (skipped).
# Env: LRC_ASSIMP_MODELS (default /usr/share/assimp/models), LRC_CORPUS_TIMEOUT (s, default 10).
set -uo pipefail
bake=$1 expected=$2 write=${3:-}
models=${LRC_ASSIMP_MODELS:-/usr/share/assimp/models}
limit=${LRC_CORPUS_TIMEOUT:-10}
if [ ! -d "$models" ]; then
  echo "skipped: $models is absent (apt-get install assimp-testmodels; scripts/setup-debian.sh --tests)"
  exit 77  # ctest: SKIP_RETURN_CODE
fi
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
failures=0 actual="$scratch/actual"
: > "$actual"

# run FILE ARGS...: exit code in $code; stdout and stderr in $scratch/out, $scratch/err.
run() {
  local file=$1; shift
  timeout "$limit" "$bake" "$@" "$models/$file" > "$scratch/out" 2> "$scratch/err"
  code=$?
  if [ $code -ge 2 ] || grep -qE 'Sanitizer|runtime error:' "$scratch/err"; then
    case $code in 124) why="no answer within ${limit} s" ;; *) why="exit code $code" ;; esac
    echo "FAIL $file ($*): $why"
    head -20 "$scratch/err"
    failures=$((failures + 1))
    return 1
  fi
}

# The reason FILE was refused: the first "problem:" line, else the first error line.
reason() {
  local line file=$1
  line=$(grep -m1 '^  problem: ' "$scratch/out" | sed 's/^  problem: //')
  [ -z "$line" ] && line=$(grep -m1 -v ': warning: ' "$scratch/err" | sed 's/^lrc-bake: //')
  [ -z "$line" ] && line="no reason given"
  line=${line//$models\//}
  printf '%s' "${line#"$file: "}"
}

start=$SECONDS
while IFS= read -r file; do
  run "$file" --inspect || continue
  if [ $code -eq 0 ]; then
    outcome=ok
  else
    outcome="refused: $(reason "$file")"
    run "$file" --inspect --repair || continue
    [ $code -eq 0 ] && outcome=repair
  fi
  printf '%s\t%s\n' "$file" "$outcome" >> "$actual"
done < <(cd "$models" && find . -type f \( -iname '*.obj' -o -iname '*.off' -o -iname '*.ply' -o -iname '*.gltf' \
  -o -iname '*.glb' \) | sed 's|^\./||' | LC_ALL=C sort)

total=$(wc -l < "$actual")
summary="$total files in $((SECONDS - start)) s: $(grep -c $'\tok$' "$actual") ok, \
$(grep -c $'\trepair$' "$actual") bakeable with --repair, $(grep -c $'\trefused: ' "$actual") refused"
if [ "$write" = --write ]; then
  cp "$actual" "$expected"
  echo "wrote $expected: $summary"
  exit $((failures > 0))
fi
if ! diff -u "$expected" "$actual" > "$scratch/diff"; then
  echo "FAIL: outcomes differ from $expected (- expected, + now):"
  cat "$scratch/diff"
  failures=$((failures + 1))
fi
echo "assimp corpus: $summary; $failures failures"
exit $((failures > 0))
