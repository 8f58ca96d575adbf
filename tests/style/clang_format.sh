#!/bin/bash
# Every C++ source of the tree against the repository's .clang-format: the
# files that clang-format would change are named, and the test fails.
# usage: clang_format.sh SOURCE_DIR    (apply: clang-format-14 -i FILE...)
set -euo pipefail
cd "$1"
differ=0
checked=0
while IFS= read -r -d '' f; do
  checked=$((checked + 1))
  if ! clang-format-14 --dry-run --Werror "$f" >/dev/null 2>&1; then
    echo "not formatted: $f"
    differ=$((differ + 1))
  fi
done < <(find core sim eval tests bench \( -name '*.cc' -o -name '*.h' \) -not -path 'tests/fuzz/corpus/*' -print0)
echo "$differ of $checked files differ from .clang-format"
[ "$checked" -gt 0 ] && [ "$differ" -eq 0 ]
