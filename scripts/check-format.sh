#!/usr/bin/env bash
# Checks, without changing anything, that C++ files are formatted as .clang-format says
# (clang-format --dry-run --Werror); names every file that is not and exits 1.
#   scripts/check-format.sh            every C++ file under include/ src/ tests/ bench/ fuzz/ hw/
#   scripts/check-format.sh FILE...    just these files
# Environment: CLANG_FORMAT (default clang-format; Debian 12's is version 14).
# To fix a file: clang-format -i FILE (the style is found from the file's folder upwards).
set -euo pipefail
cd "$(dirname "$0")/.."
clang_format="${CLANG_FORMAT:-clang-format}"
if ! command -v "$clang_format" >/dev/null; then
  echo "check-format: $clang_format not found (scripts/setup.sh installs Debian's clang-format)" >&2
  exit 2
fi
if (($#)); then
  files=("$@")
else
  mapfile -t files < <(find include src tests bench fuzz hw -type f \
    \( -name '*.cpp' -o -name '*.hpp' -o -name '*.h' -o -name '*.cc' -o -name '*.hh' \) | LC_ALL=C sort)
fi
if ((${#files[@]} == 0)); then
  echo "check-format: no files to check" >&2
  exit 2
fi
bad=()
for f in "${files[@]}"; do
  [ -f "$f" ] || { echo "check-format: $f: no such file" >&2; exit 2; }
  "$clang_format" --dry-run --Werror "$f" >/dev/null 2>&1 || bad+=("$f")
done
version="$("$clang_format" --version | sed -E 's/.*version ([0-9.]+).*/\1/')"
if ((${#bad[@]})); then
  echo "check-format: ${#bad[@]} of ${#files[@]} files are not clang-formatted (clang-format $version):"
  printf '  %s\n' "${bad[@]}"
  echo "check-format: fix with: clang-format -i FILE..."
  exit 1
fi
echo "check-format: all ${#files[@]} files are clang-formatted (clang-format $version)"
