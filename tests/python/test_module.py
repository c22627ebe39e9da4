"""The Python module against the CLI: the same scenarios, paths, validation verdicts and one-line
error messages (docs/python.md)."""
import json
import os
import pathlib
import re
import shutil
import subprocess
import sys
import threading
import time
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest

import mortonplan
from conftest import SOLUTION_XSD, cli_error, run_cli, shared_scenario

# Planning runs bounded by iterations, not time, so that the CLI and the module plan the same path.
BOUNDED = dict(max_iterations=20000, time_limit=600)


def test_version_is_the_cli_version():
    _, out, _ = run_cli("--version", check=True)
    assert out.strip() == "mortonplan " + mortonplan.__version__


def test_load_scenario_from_a_file_a_path_and_an_xml_string(small_file):
    a = mortonplan.load_scenario(str(small_file))
    b = mortonplan.load_scenario(small_file)  # os.PathLike
    c = mortonplan.load_scenario(small_file.read_text())
    d = mortonplan.load_scenario("\n  " + a.to_xml())
    for s in (a, b, c, d):
        assert s.benchmark_id == "ZAM_Synthetic-l100_T10_N5_s2"
        assert s.obstacles == 5 and s.planning_problems == [1] and s.synthetic
        assert s.to_xml() == a.to_xml()
    assert a.source == str(small_file)
    assert "ZAM_Synthetic-l100_T10_N5_s2" in repr(a)


def test_load_scenario_errors_are_the_cli_messages(tmp_path):
    missing = tmp_path / "missing.xml"
    with pytest.raises(mortonplan.InputError) as e:
        mortonplan.load_scenario(str(missing))
    assert str(e.value) == cli_error("plan", missing)
    bad = tmp_path / "bad.xml"
    bad.write_text("<commonRoad commonRoadVersion='2020a' benchmarkID='x' timeStepSize='nan'/>")
    with pytest.raises(mortonplan.InputError) as e:
        mortonplan.load_scenario(bad)
    assert str(e.value) == cli_error("plan", bad)
    assert "\n" not in str(e.value)
    with pytest.raises(mortonplan.InputError) as e:
        mortonplan.load_scenario(bad.read_text())
    assert str(e.value).startswith("<xml string>")
    with pytest.raises(mortonplan.InputError):
        mortonplan.load_scenario(42)
    assert issubclass(mortonplan.InputError, ValueError)


def test_planners_list_the_cli_planners_and_their_parameters():
    _, help_text, _ = run_cli("plan", "--help", check=True)
    listed = re.search(r"planner name: ([^()]*)\(default rrt\)", help_text).group(1)
    cli_names = [n.strip() for n in listed.replace("\n", " ").split(",")]
    ps = mortonplan.planners()
    assert [p["name"] for p in ps] == [n for n in cli_names if n]
    for p in ps:
        names = [q["name"] for q in p["params"]]
        assert {"max-iterations", "time-limit", "refine"} <= set(names), p["name"]
        for q in p["params"]:
            assert "--" + q["name"] in help_text
            assert q["kind"] in ("real", "integer", "bool", "choice")
            if q["kind"] == "choice":
                assert q["default"] in q["choices"]


@pytest.mark.parametrize("planner", ["rrt", "rrt-morton", "st-connect", "st-rrt-star"])
def test_plan_gives_the_cli_path(tmp_path, small, small_file, planner):
    r = mortonplan.plan(small, planner=planner, seed=3, **BOUNDED)
    assert r.solved and r.status == "solved" and r.message == ""
    assert isinstance(r.path, np.ndarray) and r.path.dtype == np.float64 and r.path.shape[1] == 3
    assert r.path[0].tolist() == [0.0, 0.0, 0.0]
    out = tmp_path / "r.json"
    run_cli("plan", small_file, "--planner", planner, "--seed", 3, "--max-iterations", 20000, "--time-limit", 600,
            "--json", out, check=True)
    cli = json.loads(out.read_text())
    assert r.path.tolist() == cli["path"]
    assert r.length == cli["length_xy"] and r.length_xyt == cli["length_xyt"]
    assert r.iterations == cli["iterations"] and r.tree_nodes == cli["tree_nodes"]
    assert r.params == cli["params"] and r.constraints == cli["constraints"]
    assert r.planner == planner and r.seed == 3 and r.planning_problem == 1
    assert r.time_ms > 0 and isinstance(r.stats, dict)
    assert json.loads(r.to_json())["path"] == cli["path"]
    assert r.to_dict()["status"] == "solved"
    assert mortonplan.validate(small, r)
    assert mortonplan.validate(small, r.path).valid
    assert mortonplan.validate(small, out).valid
    assert f"{planner} seed 3: solved" in repr(r)


def test_a_failed_run_has_an_empty_path(small):
    r = mortonplan.plan(small, max_iterations=1, goal_bias=0)
    assert not r.solved and r.status == "failed" and r.message
    assert r.path.shape == (0, 3)
    with pytest.raises(mortonplan.InputError):
        mortonplan.validate(small, r)


def test_parameter_and_constraint_errors_are_the_cli_messages(small, small_file):
    cases = [
        (dict(max_iterations=-5), ["--max-iterations", "-5"]),
        (dict(max_iterations=2.5), ["--max-iterations", "2.5"]),
        (dict(goal_bias=1.5), ["--goal-bias", "1.5"]),
        (dict(refine="maybe"), ["--refine", "maybe"]),
        (dict(radius=-1), ["--radius", "-1"]),
        (dict(lane_angle=181), ["--lane-angle", "181"]),
        (dict(mask_bits=12), ["--mask-bits", "12"]),  # a parameter of rrt-morton, not of rrt
    ]
    for kwargs, flags in cases:
        with pytest.raises(mortonplan.InputError) as e:
            mortonplan.plan(small, **kwargs)
        assert str(e.value) == cli_error("plan", small_file, *flags), kwargs
    with pytest.raises(mortonplan.InputError) as e:
        mortonplan.plan(small, planner="nope")
    assert str(e.value) == cli_error("plan", small_file, "--planner", "nope")
    with pytest.raises(mortonplan.InputError) as e:
        mortonplan.plan(small, seed=-1)
    assert str(e.value) == cli_error("plan", small_file, "--seed", "-1")
    with pytest.raises(mortonplan.InputError) as e:
        mortonplan.plan(mortonplan.load_scenario(str(small_file)), planning_problem=7)
    assert str(e.value) == cli_error("plan", small_file, "--planning-problem", "7")
    with pytest.raises(mortonplan.InputError, match=r"^--step: expected a number, a bool or a string, got list$"):
        mortonplan.plan(small, step=[1])


def test_constraint_options_reach_the_planner(small):
    r = mortonplan.plan(small, radius=0.5, clearance=0.25, max_speed=30, **BOUNDED)
    assert r.solved
    assert r.constraints["radius"] == 0.5 and r.constraints["clearance"] == 0.25
    assert r.constraints["max_speed_mps"] == 30
    # A path planned with a disc is valid for a point too, and validate reads the recorded constraints.
    assert mortonplan.validate(small, r) and mortonplan.validate(small, r.path)
    moving = np.diff(r.path[:, :2], axis=0)
    speeds = np.hypot(moving[:, 0], moving[:, 1]) / np.diff(r.path[:, 2])
    assert speeds.max() <= 30 + 1e-9
    assert not mortonplan.validate(small, r.path, max_speed=speeds.max() / 2)


def test_validate_names_what_is_wrong(small):
    bad = np.array([[1.0, 0.0, 0.0], [100.0, 100.0, 5.0]])
    v = mortonplan.validate(small, bad)
    assert not v and not v.valid and v.reason and v.goal_index is None
    assert "invalid" in repr(v)
    with pytest.raises(mortonplan.InputError, match="N x 3"):
        mortonplan.validate(small, np.zeros((2, 2)))
    with pytest.raises(mortonplan.InputError, match="finite"):
        mortonplan.validate(small, np.array([[0.0, 0.0, 0.0], [np.nan, 1.0, 1.0]]))
    with pytest.raises(mortonplan.InputError, match="not a constraint option"):
        mortonplan.validate(small, bad, step=2)


def test_validate_refuses_a_result_of_another_scenario(small):
    other = mortonplan.generate(seed=5)
    r = mortonplan.plan(small, **BOUNDED)
    with pytest.raises(mortonplan.InputError, match="a result for scenario 'ZAM_Synthetic-l100_T10_N5_s2'"):
        mortonplan.validate(other, r)


def test_generate_writes_what_the_cli_writes(tmp_path):
    for kwargs, flags in [
        (dict(seed=3), ["--seed", 3]),
        (dict(map_size=200, time_steps=100, obstacles=20, seed=4), ["--map-size", 200, "--time-steps", 100,
                                                                    "--obstacles", 20, "--seed", 4]),
        (dict(style="gate", gap=4, window=2, time_steps=20), ["--style", "gate", "--gap", 4, "--window", 2,
                                                              "--time-steps", 20]),
        (dict(style="mixed", exact_time_goal=True), ["--style", "mixed", "--exact-time-goal"]),
    ]:
        f = tmp_path / "g.xml"
        run_cli("generate", "-o", f, *flags, check=True)
        assert mortonplan.generate(**kwargs).to_xml() == f.read_text(), kwargs
    for kwargs, flags in [
        (dict(map_size=0), ["--map-size", 0]),
        (dict(time_steps=0), ["--time-steps", 0]),
        (dict(gap=3), ["--gap", 3]),
        (dict(style="round"), ["--style", "round"]),
    ]:
        with pytest.raises(mortonplan.InputError) as e:
            mortonplan.generate(**kwargs)
        assert str(e.value) == cli_error("generate", "-o", tmp_path / "x.xml", *flags), kwargs
    with pytest.raises(mortonplan.InputError, match="not an option of generate"):
        mortonplan.generate(planner="rrt")
    assert len(mortonplan.paper_suite_configs()) == 12


def test_threads_plan_in_parallel_and_agree_with_a_sequential_run():
    scenarios = [mortonplan.generate(map_size=200, time_steps=100, obstacles=20, seed=s) for s in range(1, 5)]
    jobs = [(s, p) for s in scenarios for p in ("rrt", "st-connect")]
    sequential = [mortonplan.plan(s, planner=p, seed=7, **BOUNDED).path.tolist() for s, p in jobs]
    with ThreadPoolExecutor(max_workers=4) as pool:
        parallel = list(pool.map(lambda job: mortonplan.plan(job[0], planner=job[1], seed=7, **BOUNDED).path.tolist(),
                                 jobs))
    assert parallel == sequential


def test_planning_releases_the_gil():
    # A long run in a thread: Python code in this thread must go on meanwhile. With the GIL held
    # for the whole run, the loop below could not run until the run returned.
    s = mortonplan.generate(map_size=200, time_steps=100, obstacles=20, seed=1)
    done = threading.Event()
    result = {}

    def worker():
        # Too slow to reach the goal: every one of the iterations runs.
        result["r"] = mortonplan.plan(s, max_iterations=50000, time_limit=600, max_speed=0.01)
        done.set()

    t = threading.Thread(target=worker)
    t.start()
    ticks = 0
    while not done.is_set():
        ticks += 1
        time.sleep(0.001)
    t.join()
    assert result["r"].time_ms > 50, "the run was too short to tell"
    assert ticks >= 10, f"this thread ran only {ticks} times during a {result['r'].time_ms:.0f} ms run"


def test_a_prepared_scenario_plans_as_the_scenario_does():
    s = mortonplan.generate(map_size=100, time_steps=100, obstacles=10, seed=3)
    p = mortonplan.prepare(s, radius=0.5, max_speed=30)
    assert p.scenario is s
    assert p.collision == "bvh"
    assert p.constraints["radius"] == 0.5
    assert repr(p) == "<mortonplan.Prepared " + s.benchmark_id + ", collision bvh, traffic rules: none>"
    solved = 0
    for planner in ("rrt", "rrt-morton", "st-connect", "st-rrt-star"):
        for seed in (1, 2):
            plain = mortonplan.plan(s, planner=planner, seed=seed, radius=0.5, max_speed=30, **BOUNDED)
            lent = mortonplan.plan(p, planner=planner, seed=seed, **BOUNDED)
            assert lent.path.tolist() == plain.path.tolist(), (planner, seed)
            assert lent.constraints == plain.constraints
            assert lent.iterations == plain.iterations
            solved += plain.solved
    assert solved >= 7
    # Threads share one Prepared.
    with ThreadPoolExecutor(max_workers=4) as pool:
        parallel = list(pool.map(lambda seed: mortonplan.plan(p, "st-connect", seed=seed, **BOUNDED).path.tolist(),
                                 range(1, 9)))
    assert parallel == [mortonplan.plan(p, "st-connect", seed=seed, **BOUNDED).path.tolist() for seed in range(1, 9)]
    fcl = mortonplan.prepare(s, collision="fcl")
    assert mortonplan.plan(fcl, "rrt", seed=1, **BOUNDED).params["collision"] == "fcl"


def test_a_prepared_scenario_validates_as_the_scenario_does(tmp_path):
    s = mortonplan.generate(map_size=100, time_steps=100, obstacles=10, seed=3)
    p = mortonplan.prepare(s, radius=0.5, max_speed=30)
    checked = 0
    for seed in range(1, 6):
        r = mortonplan.plan(p, "st-connect", seed=seed, **BOUNDED)
        if not r.solved:
            continue
        out = tmp_path / f"run{seed}.json"
        out.write_text(r.to_json())
        for what in (r, r.path, out):
            assert mortonplan.validate(p, what).valid == mortonplan.validate(s, what, radius=0.5, max_speed=30).valid
        assert mortonplan.validate(p, r)
        # A jump of 10 map units in a thousandth of a step: too fast, with the same reason either way.
        bad = r.path.copy()
        bad[1, 0] = bad[0, 0] + 10
        bad[1, 2] = bad[0, 2] + 1e-3
        v = mortonplan.validate(p, bad)
        assert not v and v.reason == mortonplan.validate(s, bad, radius=0.5, max_speed=30).reason
        checked += 1
    assert checked >= 3


def test_a_prepared_scenario_refuses_other_constraints(small):
    p = mortonplan.prepare(small, radius=0.5)
    r = mortonplan.plan(small, "rrt", seed=1, **BOUNDED)
    assert r.solved
    with pytest.raises(mortonplan.InputError, match=r"^--radius: a Prepared scenario validates under the constraints "
                                                    r"given to prepare\(\)$"):
        mortonplan.validate(p, r.path, radius=1.0)
    with pytest.raises(mortonplan.InputError, match=r"^result: planned under other constraints \(.*\) than the "
                                                    r"Prepared's \(.*\); validate it on the scenario instead$"):
        mortonplan.validate(p, r)


def test_prepared_scenario_errors_are_one_line(small):
    p = mortonplan.prepare(small)
    with pytest.raises(mortonplan.InputError, match=r"^--radius: a Prepared scenario plans under the constraints "
                                                    r"given to prepare\(\)$"):
        mortonplan.plan(p, radius=1.0)
    with pytest.raises(mortonplan.InputError, match=r"^plan request: the validator it lends was built for collision "
                                                    r"backend bvh, the request's collision parameter is fcl$"):
        mortonplan.plan(p, collision="fcl")
    with pytest.raises(mortonplan.InputError, match=r"^--step: not an option of prepare \(the constraint options "):
        mortonplan.prepare(small, step=2)
    with pytest.raises(mortonplan.InputError, match=r"^--collision: expected one of bvh\|fcl\|brute, got 'x'$"):
        mortonplan.prepare(small, collision="x")
    with pytest.raises(mortonplan.InputError, match=r"^--radius: "):
        mortonplan.prepare(small, radius=-1)


def test_a_shared_scenario_plans_and_validates():
    f = shared_scenario("USA_US101-20_1_T-1.xml")
    s = mortonplan.load_scenario(f)
    assert s.lanelets > 0 and not s.synthetic
    # A real scenario defaults to the point-mass vehicle; rrt-star plans the disc only (vehicle="none").
    with pytest.raises(mortonplan.InputError, match=r"^--vehicle: planner 'rrt-star' plans without vehicle dynamics"):
        mortonplan.plan(s, planner="rrt-star", seed=1)
    r = mortonplan.plan(s, planner="st-connect", seed=1, time_limit=60, vehicle="none")
    assert r.solved, r.message
    assert mortonplan.validate(s, r, vehicle="none")
    assert r.constraints["lane_direction"]
    r2 = mortonplan.plan(s, planner="st-connect", seed=1, time_limit=60, ignore_traffic_rules=True, vehicle="none")
    assert not r2.constraints["lane_direction"]
    for planner in ("rrt", "st-connect"):
        pm = mortonplan.plan(s, planner=planner, seed=1, time_limit=60)
        assert pm.solved, pm.message
        assert pm.constraints["point_mass"] and pm.constraints["vehicle_type"] == 1
        assert len(pm.velocity) == len(pm.path)
        assert mortonplan.validate(s, pm)


def test_a_solution_file_is_judged_as_the_vehicle_it_names(tmp_path):
    s = mortonplan.load_scenario(shared_scenario("USA_US101-20_1_T-1.xml"))
    out = tmp_path / "pm3.xml"
    r = mortonplan.plan(s, planner="st-connect", seed=1, time_limit=60, vehicle_type=3, solution=out)
    assert r.solved, r.message
    assert "PM3" in out.read_text()
    v = mortonplan.validate(s, out)
    assert v.valid, v.reason
    assert v.constraints["vehicle_type"] == 3, v.judged_under  # as the CLI: the file's PM3, not the default type 1
    assert mortonplan.validate(s, out, vehicle_type=2).constraints["vehicle_type"] == 2  # an option names another


def test_solution_files_validate_against_the_schema_and_back(tmp_path, small):
    out = tmp_path / "solution.xml"
    r = mortonplan.plan(small, seed=2, solution=out, **BOUNDED)
    assert r.solved and out.is_file()
    text = out.read_text()
    assert "CommonRoadSolution" in text and "pmTrajectory" in text
    if SOLUTION_XSD.is_file() and shutil.which("xmllint"):
        p = subprocess.run(["xmllint", "--noout", "--schema", str(SOLUTION_XSD), str(out)], capture_output=True,
                           text=True)
        assert p.returncode == 0, p.stderr
    # The module and the CLI give the integer-step trajectory the same verdict.
    v = mortonplan.validate(small, out)
    assert v.planning_problem == 1
    scenario_file = tmp_path / "small.xml"
    small.write(scenario_file)
    code, stdout, _ = run_cli("validate", scenario_file, out)
    assert code == (0 if v.valid else 1), stdout
    assert stdout.startswith("valid" if v.valid else "invalid")
    second = tmp_path / "again.xml"
    r.write_solution(small, second)
    assert second.read_text().split("date")[0] == text.split("date")[0]
    failed = mortonplan.plan(small, max_iterations=1, goal_bias=0)
    with pytest.raises(mortonplan.InputError, match="no solution"):
        failed.write_solution(small, tmp_path / "none.xml")


def test_the_docs_example_runs(tmp_path):
    doc = (pathlib.Path(__file__).resolve().parents[2] / "docs" / "python.md").read_text()
    blocks = re.findall(r"```python\n(.*?)```", doc, re.S)
    example = next(b for b in blocks if "ThreadPoolExecutor" in b)
    folder = tmp_path / "scenarios"
    folder.mkdir()
    for seed in (1, 2, 3):
        mortonplan.generate(seed=seed).write(folder / f"s{seed}.xml")
    script = tmp_path / "example.py"
    script.write_text(example)
    env = dict(os.environ, PYTHONPATH=os.path.dirname(os.path.abspath(mortonplan.__file__)))
    p = subprocess.run([sys.executable, str(script), str(folder)], capture_output=True, text=True, cwd=tmp_path,
                       timeout=600, env=env)
    assert p.returncode == 0, p.stderr
    assert (tmp_path / "path.png").stat().st_size > 1000
    assert p.stdout.count("solved") == 3, p.stdout


def test_arguments_of_the_wrong_type_are_one_line_type_errors(small, tmp_path):
    r = mortonplan.plan(small, "rrt", seed=1, **BOUNDED)
    cases = [
        (lambda: mortonplan.plan(5), r"^plan\(\): scenario: expected a mortonplan\.Scenario or a mortonplan\.Prepared, "
                                     r"got int$"),
        (lambda: mortonplan.plan(small, 3), r"^plan\(\): planner: expected a str, got int$"),
        (lambda: mortonplan.plan(small, planning_problem="1"),
         r"^plan\(\): planning_problem: expected None or an int \(a planning problem's id\), got str$"),
        (lambda: mortonplan.plan(small, planning_problem=True), r"^plan\(\): planning_problem: .*, got bool$"),
        (lambda: mortonplan.validate("x.xml", r), r"^validate\(\): scenario: expected a mortonplan\.Scenario or a "
                                                 r"mortonplan\.Prepared, got str$"),
        (lambda: mortonplan.validate(small, r, planning_problem=1.0), r"^validate\(\): planning_problem: .*, got float$"),
        (lambda: mortonplan.prepare(None), r"^prepare\(\): scenario: expected a mortonplan\.Scenario, got NoneType$"),
        (lambda: r.write_solution(r, tmp_path / "s.xml"),
         r"^write_solution\(\): scenario: expected a mortonplan\.Scenario, got Result$"),
    ]
    for call, message in cases:
        with pytest.raises(TypeError, match=message):
            call()
    with pytest.raises(mortonplan.InputError, match=r"^planning_problem: 18446744073709551616 is not a planning "
                                                    r"problem id$"):
        mortonplan.plan(small, planning_problem=2**64)


def test_odd_arguments_are_one_line_errors(small, tmp_path):
    with pytest.raises(TypeError) as e:
        mortonplan.generate(5)
    assert str(e.value).startswith("generate(): takes keyword arguments only") and "\n" not in str(e.value)
    # A str that is not Unicode text (a lone surrogate) names what it was, in one line.
    for call, start in [(lambda: mortonplan.plan(small, "\ud800"), "plan(): planner: the text holds a lone surrogate"),
                        (lambda: mortonplan.load_scenario("<\ud800/>"), "load_scenario: the text holds a lone surrogate"),
                        (lambda: mortonplan.plan(small, store="\ud800"), "--store: the text holds a lone surrogate"),
                        (lambda: mortonplan.load_scenario("/tmp/\ud800.xml"), "load_scenario: not a file name")]:
        with pytest.raises(mortonplan.InputError) as e:
            call()
        assert str(e.value).startswith(start), str(e.value)
    # A NUL byte in a file name is named as such, and the name is not cut at it.
    with pytest.raises(mortonplan.InputError, match=r"^/tmp/a\\0b\.xml: the file name holds a NUL byte$"):
        mortonplan.load_scenario("/tmp/a\x00b.xml")
    # A directory is a directory, not a missing file.
    with pytest.raises(mortonplan.InputError, match=r": is a directory, expected a result JSON file or a CommonRoad "
                                                    r"solution file$"):
        mortonplan.validate(small, str(tmp_path))
    # An undecodable byte of a file name (os.fsencode's surrogate escape) is that byte again.
    odd = tmp_path / os.fsdecode(b"odd\xff.xml")
    small.write(odd)
    assert mortonplan.load_scenario(odd).benchmark_id == small.benchmark_id


def test_a_bad_solution_destination_is_refused_before_planning(small, small_file, tmp_path):
    for solution, message in [(tmp_path / "nodir" / "s.xml", "--solution: cannot write"),
                              (tmp_path, "(it is a directory)"),
                              ("", "--solution: expected a file name")]:
        for kwargs in (BOUNDED, dict(max_iterations=1, goal_bias=0)):  # solved, and not
            with pytest.raises(mortonplan.InputError) as e:
                mortonplan.plan(small, solution=solution, **kwargs)
            assert message in str(e.value), str(e.value)
    s = mortonplan.load_scenario(small_file)
    with pytest.raises(mortonplan.InputError, match="is the scenario too: refusing to overwrite it"):
        mortonplan.plan(s, solution=small_file, **BOUNDED)
    assert mortonplan.load_scenario(small_file).to_xml() == s.to_xml()


def test_inputs_are_bounded(small_file, tmp_path):
    with pytest.raises(mortonplan.InputError, match=r"over the input limit of 100 bytes \(--max-input-bytes\)$"):
        mortonplan.load_scenario(small_file, max_input_bytes=100)
    with pytest.raises(mortonplan.InputError, match=r"^/dev/zero:0: file: a NUL byte at offset 0"):
        mortonplan.load_scenario("/dev/zero")
    with pytest.raises(mortonplan.InputError, match=r"over the input limit of 10 bytes \(max_input_bytes\)$"):
        mortonplan.load_scenario(small_file.read_text(), max_input_bytes=10)
    with pytest.raises(mortonplan.InputError, match=r"^--max-input-bytes: 0 is out of range"):
        mortonplan.load_scenario(small_file, max_input_bytes=0)
    s = mortonplan.load_scenario(small_file)
    with pytest.raises(mortonplan.InputError, match=r"^/dev/zero: a NUL byte at offset 0: not a result JSON file$"):
        mortonplan.validate(s, "/dev/zero")


def test_validate_trusts_only_constraints_as_strict_as_the_scenarios(small, tmp_path):
    off = mortonplan.plan(small, off_road=True, **BOUNDED)
    with pytest.raises(mortonplan.InputError, match=r"^result: planned under weaker constraints than the scenario's "
                                                    r"defaults \(road keeping off\)"):
        mortonplan.validate(small, off)
    v = mortonplan.validate(small, off, trust_result_constraints=True)
    assert v.valid and v.constraints["road_keeping"] is False
    assert v.judged_under.startswith("the result's, trusted (weaker than the scenario's defaults: road keeping off)")
    assert mortonplan.validate(small, off, off_road=True).judged_under.startswith("the result's: radius 0")
    disc = mortonplan.plan(small, radius=0.5, **BOUNDED)
    v = mortonplan.validate(small, disc)
    assert v.valid and v.constraints["radius"] == 0.5 and v.judged_under.startswith("the result's: radius 0.5")
    # A result file names its scenario: without benchmark_id it is refused.
    f = tmp_path / "r.json"
    doc = json.loads(disc.to_json())
    del doc["benchmark_id"]
    f.write_text(json.dumps(doc))
    with pytest.raises(mortonplan.InputError, match=r"r\.json: no \"benchmark_id\": a result names the scenario"):
        mortonplan.validate(small, f)
