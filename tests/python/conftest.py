"""Fixtures of the Python module's tests: the module from the build tree, the CLI binary beside it,
and the shared CommonRoad data (tests that need it skip when ../shared is absent)."""
import os
import pathlib
import subprocess

import pytest

import mortonplan

CLI = os.environ.get("MORTONPLAN_CLI", "")
SHARED = pathlib.Path(os.environ.get("MORTONPLAN_SHARED_DATA", "/nonexistent"))
SOURCE = pathlib.Path(os.environ.get("MORTONPLAN_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
SOLUTION_XSD = SHARED / "commonroad" / "schema" / "commonroad-io" / "CommonRoadSolution_schema.xsd"


def run_cli(*args, check=False):
    """Runs the CLI; returns (exit code, stdout, stderr)."""
    if not CLI:
        pytest.skip("MORTONPLAN_CLI not set")
    p = subprocess.run([CLI, *map(str, args)], capture_output=True, text=True, timeout=600)
    if check and p.returncode != 0:
        raise AssertionError(f"{args}: exit {p.returncode}: {p.stderr}")
    return p.returncode, p.stdout, p.stderr


def cli_error(*args):
    """The CLI's one-line error for args (exit code 2), without the 'mortonplan: ' prefix."""
    code, _, err = run_cli(*args)
    assert code == 2, (args, code, err)
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("mortonplan: ")
    return lines[0][len("mortonplan: "):]


def shared_scenario(name):
    for version in ("2020a", "2018b"):
        p = SHARED / "commonroad" / "scenarios" / version / name
        if p.is_file():
            return p
    pytest.skip(f"{name} not in {SHARED} (../shared absent)")


@pytest.fixture
def small():
    """A paper-style synthetic scenario that every planner solves quickly."""
    return mortonplan.generate(map_size=100, time_steps=10, obstacles=5, seed=2)


@pytest.fixture
def small_file(tmp_path, small):
    f = tmp_path / "small.xml"
    small.write(f)
    return f
