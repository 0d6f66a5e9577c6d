#!/usr/bin/env bash
# Checks that every C++ file of the project is formatted as .clang-format says (clang-format
# 14 from Debian 12). Lists the files that are not and exits 1; fix them with
#   clang-format -i FILE...
#   bash scripts/check_format.sh [--fix]     (--fix formats them in place)
set -euo pipefail
cd "$(dirname "$0")/.."
mapfile -t files < <(git ls-files --cached --others --exclude-standard '*.cpp' '*.h' '*.inc' | grep -v '^tests/data/')
if [ "${1:-}" = "--fix" ]; then
  clang-format -i "${files[@]}"
  exit 0
fi
bad=()
for f in "${files[@]}"; do
  clang-format --dry-run --Werror "$f" > /dev/null 2>&1 || bad+=("$f")
done
if [ ${#bad[@]} -gt 0 ]; then
  echo "check_format: not formatted as .clang-format says (clang-format -i FILE, or bash scripts/check_format.sh --fix):"
  printf '  %s\n' "${bad[@]}"
  exit 1
fi
echo "check_format: ${#files[@]} files formatted"
