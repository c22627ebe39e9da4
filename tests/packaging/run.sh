#!/usr/bin/env bash
# The Debian package of a build: cpack -G DEB, its control fields and contents, then unpacked with
# dpkg -x into a scratch root (nothing is installed on the machine): the CLI there runs `demo` and
# the Python module there imports and plans.
#   run.sh BUILD_DIR [PYTHON]   PYTHON: the interpreter the module was built for ("" = no module)
# Exit 77 (skipped) when dpkg-deb or dpkg-shlibdeps is missing.
set -euo pipefail
build="$(cd "$1" && pwd)"; python="${2:-}"; work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
for tool in dpkg-deb dpkg-shlibdeps cpack; do
  command -v "$tool" >/dev/null || { echo "run.sh: $tool missing, skipped"; exit 77; }
done
fail() { echo "run.sh: FAILED: $*" >&2; exit 1; }

cpack -G DEB --config "$build/CPackConfig.cmake" -B "$work/pkg" >"$work/cpack.log" 2>&1 || { cat "$work/cpack.log"; fail "cpack"; }
deb="$(ls "$work"/pkg/mortonplan_*.deb)"
echo "run.sh: built $(basename "$deb") ($(du -k "$deb" | cut -f1) KiB)"

# Control fields: the run-time libraries dpkg-shlibdeps found, and the declared ones.
depends="$(dpkg-deb -f "$deb" Depends)"
echo "run.sh: Depends: $depends"
for d in libc6 libstdc++6 libpugixml1v5 libfcl0.7 libpugixml-dev nlohmann-json3-dev libnanoflann-dev libfcl-dev; do
  grep -q "\b$d\b" <<<"$depends" || fail "Depends lacks $d"
done
[ -z "$python" ] || grep -q "python3-numpy" <<<"$depends" || fail "Depends lacks python3-numpy"
[ "$(dpkg-deb -f "$deb" Package)" = mortonplan ] || fail "package name"

# Contents: CLI, libraries, headers, CMake package, tools, Python module.
dpkg-deb -c "$deb" | awk '{print $6}' >"$work/contents"
for f in ./usr/bin/mortonplan ./usr/include/mortonplan/version.hpp ./usr/include/mortonplan/planner/planner.hpp \
  ./usr/share/mortonplan/tools/plot.py; do
  grep -qx "$f" "$work/contents" || fail "package lacks $f"
done
grep -q '^./usr/lib/.*libmortonplan_planner\.a$' "$work/contents" || fail "package lacks the planner library"
grep -q '^./usr/lib/.*cmake/mortonplan/mortonplanConfig\.cmake$' "$work/contents" || fail "package lacks the CMake package"
! grep -q 'include/mortonplan/peers' "$work/contents" || fail "package holds the peer's headers"
if [ -n "$python" ]; then
  grep -q '^./usr/lib/python3[.0-9]*/dist-packages/mortonplan\..*\.so$' "$work/contents" || fail "package lacks the Python module"
fi

# Unpacked into a scratch root: the CLI's demo, with the package's own tools for the plot.
dpkg -x "$deb" "$work/root"
"$work/root/usr/bin/mortonplan" --version
(cd "$work" && "$work/root/usr/bin/mortonplan" demo --out "$work/demo") || fail "mortonplan demo"
test -s "$work/demo/result.json" || fail "demo wrote no result.json"
"$work/root/usr/bin/mortonplan" validate "$work/demo/scenario.xml" "$work/demo/result.json" || fail "validate"
if "$python" -c "import matplotlib" 2>/dev/null || /usr/bin/python3 -c "import matplotlib" 2>/dev/null; then
  test -s "$work/demo/path.png" || fail "demo drew no path.png"
fi

# The Python module from the scratch root.
if [ -n "$python" ]; then
  site="$(dirname "$(ls "$work"/root/usr/lib/python3*/dist-packages/mortonplan.*.so)")"
  PYTHONPATH="$site" "$python" - "$site" <<'PY'
import sys
import mortonplan
assert mortonplan.__file__.startswith(sys.argv[1]), mortonplan.__file__
r = mortonplan.plan(mortonplan.generate(seed=3), max_iterations=20000)
assert r.solved and r.path.shape[1] == 3, r
print("run.sh: python module from the package:", r)
PY
fi
echo "run.sh: passed"
