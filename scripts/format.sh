#!/usr/bin/env bash
# Formats the C++ sources with .clang-format (the house style), or with --check lists the files that
# differ from it and fails, as CI does.
# Usage: scripts/format.sh [--check]
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/apt-install.sh clang-format
# clang-format 14 (Debian 12) is the version the style was written for; a newer one may disagree.
# New files too (not yet added, not ignored): a file formatted only once it is added is easy to commit unformatted.
mapfile -t files < <(git ls-files --cached --others --exclude-standard '*.cpp' '*.h')
if [ "${1:-}" = "--check" ]; then
  bad=()
  for f in "${files[@]}"; do
    clang-format --style=file "$f" | cmp -s "$f" - || bad+=("$f")
  done
  if [ ${#bad[@]} -gt 0 ]; then
    printf 'not in the house style (scripts/format.sh formats them):\n' >&2
    printf '  %s\n' "${bad[@]}" >&2
    exit 1
  fi
  echo "format: ${#files[@]} files in the house style"
else
  clang-format --style=file -i "${files[@]}"
fi
