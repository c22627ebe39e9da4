#!/usr/bin/env bash
# Proves scripts/check-format.sh works: it fails on an unformatted file (naming it, and only it)
# and passes on the same file after clang-format. Exit 77 (skipped) without clang-format.
set -euo pipefail
src="$1"
command -v "${CLANG_FORMAT:-clang-format}" >/dev/null || { echo "clang-format absent"; exit 77; }
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cp "$src/.clang-format" "$work/"
printf '#include <vector>\nint   f( int a ){return a+1;}\n' > "$work/bad.cpp"
printf 'int g(int a) { return a - 1; }\n' > "$work/good.cpp"
set +e
out="$("$src/scripts/check-format.sh" "$work/bad.cpp" "$work/good.cpp")"
rc=$?
set -e
echo "$out"
[ "$rc" -eq 1 ] || { echo "selftest: expected exit 1 on an unformatted file, got $rc"; exit 1; }
grep -qx "  $work/bad.cpp" <<<"$out" || { echo "selftest: the unformatted file is not named"; exit 1; }
! grep -q "good.cpp" <<<"$out" || { echo "selftest: a formatted file is named"; exit 1; }
"${CLANG_FORMAT:-clang-format}" -i "$work/bad.cpp"
"$src/scripts/check-format.sh" "$work/bad.cpp" "$work/good.cpp"
echo "selftest: check-format.sh fails on an unformatted file and passes once it is formatted"
