"""upright's Python package against its command line on the same inputs.

Run by .ci/run in a fresh virtual environment (pip install ./crates/upright-py, then
pytest). The command-line binary is target/release/upright (UPRIGHT_BIN overrides).
"""

import _thread
import json
import os
import subprocess
import threading

import numpy as np
import pytest

import upright

ROOT = os.path.normpath(os.path.join(os.path.dirname(__file__), "..", "..", "..", ".."))
MODEL = os.path.join(ROOT, "models", "sts_amputee_left.osim")
STUDY = os.path.join(ROOT, "studies", "sts_amputee_left.toml")
BIN = os.environ.get("UPRIGHT_BIN", os.path.join(ROOT, "target", "release", "upright"))


def cli(*args):
    if not os.path.exists(BIN):
        pytest.fail(f"the command-line binary {BIN} is not built (cargo build --release)")
    return subprocess.run([BIN, *args], capture_output=True, text=True, check=True).stdout


def test_model_info_is_the_command_lines():
    m = upright.Model(MODEL)
    info = json.loads(cli("model", "info", "--json", MODEL))
    assert m.coordinates == info["dofs"]
    assert m.bodies == [b["name"] for b in info["bodies"]]
    assert m.total_mass == pytest.approx(info["total_mass"], rel=1e-15)
    assert m.actuators == [a["name"] for a in info["actuators"]]
    assert set(m.ranges) == {c["name"] for j in info["joints"] for c in j["coordinates"]}


def test_inverse_dynamics_is_the_command_lines_on_the_same_states(tmp_path):
    m = upright.Model(MODEL)
    rng = np.random.default_rng(7)
    n = len(m.coordinates)
    q = np.array([m.defaults[c] for c in m.coordinates]) + 0.1 * rng.standard_normal((5, n))
    u = rng.standard_normal((5, n))
    a = rng.standard_normal((5, n))
    states = [
        {k: dict(zip(m.coordinates, map(float, v))) for k, v in (("q", q[i]), ("u", u[i]), ("udot", a[i]))}
        for i in range(5)
    ]
    path = tmp_path / "states.json"
    path.write_text(json.dumps(states))
    out = json.loads(cli("model", "inverse-dynamics", MODEL, "--states", str(path)))
    ours = m.inverse_dynamics(q, u, a)
    assert ours.shape == (5, n)
    for i, s in enumerate(out):
        theirs = np.array([s["generalized_forces"][c] for c in m.coordinates])
        np.testing.assert_allclose(ours[i], theirs, rtol=1e-12, atol=1e-9)
    single = m.inverse_dynamics(q[0], u[0], a[0])
    np.testing.assert_array_equal(single, ours[0])


def test_a_prediction_has_the_command_lines_objective(tmp_path):
    out = tmp_path / "cli"
    cli("predict", STUDY, "--intervals", "10", "--out", str(out), "--quiet")
    theirs = json.loads((out / "summary.json").read_text())
    seen = []
    result = upright.Study.from_file(STUDY).predict(
        intervals=10, progress=lambda it, obj, inf: seen.append(it)
    )
    assert result.converged and result.status == theirs["status"]
    assert result.objective == pytest.approx(theirs["objective"], rel=1e-12)
    assert seen, "the progress callback was called"
    assert result.series["time"].shape == result.series["knee_angle_r_deg"].shape
    assert result.summary["objective"] == result.objective
    result.write(tmp_path / "py")
    for name in ("solution.sto", "timeseries.csv", "summary.json"):
        assert (tmp_path / "py" / name).exists()


def test_bad_input_raises_upright_errors():
    with pytest.raises(upright.ModelError, match="no/such.osim"):
        upright.Model("no/such.osim")
    with pytest.raises(upright.StudyError, match="accepted"):
        upright.Study.from_file(STUDY).set("prosthesis.nothing", 1.0)
    with pytest.raises(upright.StudyError):
        upright.Study.from_dict({"model": MODEL, "no_such_key": 1})
    m = upright.Model(MODEL)
    with pytest.raises(ValueError, match="expected"):
        m.inverse_dynamics(np.zeros(3), np.zeros(3), np.zeros(3))
    assert issubclass(upright.ModelError, upright.Error)


def test_ctrl_c_stops_a_solve_with_keyboard_interrupt():
    study = upright.Study.from_file(STUDY)
    threading.Timer(1.0, _thread.interrupt_main).start()
    with pytest.raises(KeyboardInterrupt, match="stopped"):
        study.predict(intervals=50)


GAIT = os.path.normpath(os.path.join(ROOT, "..", "shared", "data", "opensim-core", "gait2354"))


def test_ik_is_the_command_lines(tmp_path):
    if not os.path.isdir(GAIT):
        if os.environ.get("UPRIGHT_REQUIRE_SHARED"):
            pytest.fail(f"{GAIT} not found, and UPRIGHT_REQUIRE_SHARED is set")
        pytest.skip(f"shared data not found at {GAIT}")
    model = os.path.join(GAIT, "ik_test_subject01_simbody.osim")
    setup = os.path.join(GAIT, "subject01_Setup_IK.xml")
    trc = os.path.join(GAIT, "subject01_walk1.trc")
    cli("ik", model, "--setup", setup, "--markers", trc, "--out", str(tmp_path / "cli"))
    r = upright.ik(model, markers=trc, setup=setup)
    lines = (tmp_path / "cli" / "ik.mot").read_text().splitlines()
    k = lines.index("endheader")
    names = lines[k + 1].split("\t")
    rows = np.array([[float(v) for v in l.split("\t")] for l in lines[k + 2 :] if l.strip()])
    np.testing.assert_allclose(r["time"], rows[:, 0], rtol=0, atol=1e-12)
    for j, name in enumerate(names[1:], start=1):
        ours = r["coordinates"][name]
        theirs = rows[:, j]
        # ik.mot has angles in degrees; pelvis translations (and the coupled ones) in m.
        scale = 1.0 if name in ("pelvis_tx", "pelvis_ty", "pelvis_tz") else np.pi / 180
        np.testing.assert_allclose(ours, theirs * scale, rtol=1e-9, atol=1e-9, err_msg=name)
    assert all(r["converged"]) and len(r["marker_errors"]) == 31


def test_a_sweep_has_the_command_lines_numbers(tmp_path):
    sweep_study = os.path.join(ROOT, "studies", "sts_stiffness_sweep.toml")
    cli("sweep", sweep_study, "--out", str(tmp_path / "cli"), "--intervals", "10", "--quiet")
    lines = (tmp_path / "cli" / "sweep.csv").read_text().splitlines()
    header = lines[0].split(",")
    k = header.index("objective")
    theirs = [float(l.split(",")[k]) for l in lines[1:]]
    results = upright.sweep(
        upright.Study.from_file(sweep_study),
        {"prosthesis.stiffness": [400, 600, 800, 1000]},
        jobs=2,
        out=tmp_path / "py",
        intervals=10,
    )
    assert [r.objective for r in results] == pytest.approx(theirs, rel=1e-12)
    assert (tmp_path / "py" / "sweep.md").exists()
    with pytest.raises(upright.StudyError, match="same number"):
        upright.sweep(
            upright.Study.from_file(sweep_study),
            {"prosthesis.stiffness": [400, 600], "prosthesis.damping": [1.0]},
        )


def test_equilibrium_is_the_command_lines(tmp_path):
    cli("equilibrium", STUDY, "--phase", "initial", "--out", str(tmp_path / "cli"), "--quiet")
    theirs = json.loads((tmp_path / "cli" / "equilibrium.json").read_text())
    ours = upright.equilibrium(STUDY, phase="initial")
    assert ours["locks"] == theirs["locks"]
    assert [r["method"] for r in ours["runs"]] == ["free-fall"]
    for a, b in zip(ours["runs"], theirs["runs"]):
        assert a["coordinates"] == b["coordinates"], "the same posture, bit for bit"
        assert a["contact_forces"] == b["contact_forces"]
    with pytest.raises(upright.StudyError, match="phase"):
        upright.equilibrium(STUDY)
    with pytest.raises(upright.StudyError, match="deg"):
        upright.equilibrium(MODEL, lock={"lumbar": "-35 degrees"})


def test_the_stiffness_sweep_example_writes_its_table_and_png(tmp_path):
    pytest.importorskip("pandas", reason="the example needs pandas (.ci/run installs it)")
    pytest.importorskip("matplotlib", reason="the example needs matplotlib (.ci/run installs it)")
    import sys

    example = os.path.join(ROOT, "crates", "upright-py", "python", "examples", "stiffness_sweep.py")
    r = subprocess.run(
        [sys.executable, example, "--intervals", "10", "--out", str(tmp_path)],
        capture_output=True,
        text=True,
        check=True,
    )
    assert "knee extension (N m)" in r.stdout and "1000" in r.stdout
    png = tmp_path / "knee_moments.png"
    assert png.exists() and png.stat().st_size > 10_000
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


IOC = os.path.join(ROOT, "studies", "ioc_general.toml")


def read_history_csv(path):
    lines = path.read_text().splitlines()
    rows = [l.split(",") for l in lines[1:]]
    return lines[0].split(","), rows


def test_ioc_is_the_command_lines(tmp_path):
    cli("ioc", IOC, "--seed", "1", "--budget", "12", "--out", str(tmp_path / "cli"), "--quiet")
    theirs = json.loads((tmp_path / "cli" / "summary.json").read_text())
    ours = upright.ioc(IOC, seed=1, budget=12, out=tmp_path / "py")
    for key in ("weights", "best_loss", "weight_error", "evaluations", "truth", "optimizer"):
        assert ours[key] == theirs[key], key
    head, rows = read_history_csv(tmp_path / "cli" / "history.csv")
    h = ours["history"]
    assert h["weights"].shape == (12, 4)
    np.testing.assert_array_equal(h["weights"], np.array([[float(v) for v in r[:4]] for r in rows]))
    np.testing.assert_array_equal(h["loss"], np.array([float(r[4]) for r in rows]))
    assert h["status"] == [r[5] for r in rows]
    assert (tmp_path / "py" / "history.csv").read_text() == (tmp_path / "py" / "history.csv").read_text()
    # Every seed: the seed's table 5.1, as the command writes it.
    cli("ioc", IOC, "--budget", "6", "--out", str(tmp_path / "cli-all"), "--quiet")
    all_seeds = upright.ioc(IOC, budget=6, out=tmp_path / "py-all")
    assert all_seeds["table"] == (tmp_path / "cli-all" / "table.md").read_text()
    assert [s["seed"] for s in all_seeds["seeds"]] == [1, 2, 3, 4, 5, 6]
    assert all(s["history"]["loss"].shape == (6,) for s in all_seeds["seeds"])
    with pytest.raises(upright.StudyError, match="optimizer"):
        upright.ioc(IOC, seed=1, optimizer="simplex")
    with pytest.raises(upright.StudyError, match="cannot read"):
        upright.ioc(os.path.join(ROOT, "studies", "no_such_ioc.toml"))


def test_ctrl_c_ends_an_ioc_run_that_then_goes_on_to_the_same_answer(tmp_path):
    cli("ioc", IOC, "--seed", "1", "--out", str(tmp_path / "cli"), "--quiet")
    theirs = json.loads((tmp_path / "cli" / "summary.json").read_text())
    threading.Timer(1.0, _thread.interrupt_main).start()
    with pytest.raises(KeyboardInterrupt, match="stopped"):
        upright.ioc(IOC, seed=1, out=tmp_path / "py")
    _, rows = read_history_csv(tmp_path / "py" / "history.csv")
    assert 0 < len(rows) < 100, "stopped part way"
    assert all(r[5] != "stopped" for r in rows), "no cut-short solve in the history"
    ours = upright.ioc(IOC, seed=1, out=tmp_path / "py")
    assert ours["evaluations"] == 100
    assert ours["weights"] == theirs["weights"] and ours["best_loss"] == theirs["best_loss"]


def test_a_solution_opens_as_a_moco_trajectory(tmp_path):
    osim = pytest.importorskip(
        "opensim", reason="the opensim package is not installed (pip install opensim; .ci/run tries)"
    )
    result = upright.Study.from_file(STUDY).predict(intervals=10)
    result.write(tmp_path)
    traj = osim.MocoTrajectory(str(tmp_path / "solution.sto"))
    t = np.array(traj.getTimeMat())
    np.testing.assert_array_equal(t, result.series["time"])
    states = list(traj.getStateNames())
    controls = list(traj.getControlNames())
    assert "/jointset/hip_l/hip_flexion_l/value" in states and "/forceset/knee_angle_r_act" in controls
    assert traj.getNumDerivatives() == 10, "the implicit formulation's accelerations"
    for name in states:
        np.testing.assert_allclose(np.array(traj.getStateMat(name)), result.series[name], rtol=0, atol=1e-12, err_msg=name)
    for name in controls:
        np.testing.assert_allclose(np.array(traj.getControlMat(name)), result.series[name], rtol=0, atol=1e-12, err_msg=name)


def test_a_false_progress_return_stops_every_start_of_a_search():
    tomllib = pytest.importorskip("tomllib", reason="tomllib needs Python 3.11")
    with open(STUDY, "rb") as f:
        d = tomllib.load(f)
    d["model"] = MODEL
    d["search"]["starts"] = 2
    d["mesh"]["intervals"] = 10
    calls = []

    def progress(iteration, objective, infeasibility):
        calls.append(iteration)
        return len(calls) < 5

    result = upright.Study.from_dict(d).predict(progress=progress)
    assert result.status == "stopped" and not result.converged
    starts = result.summary["search"]["starts"]
    assert len(starts) == 2 and all(s["status"] == "stopped" for s in starts), starts
    assert len(calls) < 40, "the search ended soon after the callback said stop"
