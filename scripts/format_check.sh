#!/usr/bin/env bash
# Every C++ source and header of the repository as the repository's .clang-format has it
# (Debian's clang-format 14); the first file that differs is printed with its diff.
# Usage: scripts/format_check.sh  (scripts/format_check.sh --fix rewrites them instead)
set -euo pipefail
cd "$(dirname "$0")/.."
. scripts/install_packages.sh
install_packages clang-format-14 git
format=clang-format-14
mapfile -t files < <(git ls-files '*.cpp' '*.h')
if [[ "${1:-}" == "--fix" ]]; then
  "$format" -i "${files[@]}"
  exit 0
fi
"$format" --dry-run --Werror "${files[@]}"
echo "format: ${#files[@]} files as .clang-format has them"
