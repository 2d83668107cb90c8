"""Side by side in one run, alternating, five times each: OpenSim 4.6's
InverseKinematicsTool and `upright ik` on the Gait2354 walking trial (the tutorial's
set-up, 73 frames), then OpenSim's InverseDynamicsTool and `upright inverse-dynamics` on
OpenSim's IK motion with the two measured ground reaction forces, 6 Hz cut-off.

OpenSim's times are `tool.run()` (model already loaded); upright's are the whole command
as a process (reading, solving, writing) and its own reported solve or dynamics time.
Build first: `cargo build --release`.

    .venv-ref/bin/python tools/opensim-reference/bench_lab.py [REPEATS]
"""

import os
import re
import statistics
import subprocess
import sys
import tempfile
import time

import opensim as osim

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
DATA = os.path.normpath(os.path.join(ROOT, "..", "shared", "data", "opensim-core", "gait2354"))
UPRIGHT = os.path.join(ROOT, "target", "release", "upright")


def opensim_once(out):
    tool = osim.InverseKinematicsTool(os.path.join(DATA, "subject01_Setup_IK.xml"))
    model = osim.Model(os.path.join(DATA, "ik_test_subject01_simbody.osim"))
    tool.setModel(model)
    tool.set_marker_file(os.path.join(DATA, "subject01_walk1.trc"))
    tool.setResultsDir(out)
    tool.setOutputMotionFileName(os.path.join(out, "ik.mot"))
    start = time.perf_counter()
    if not tool.run():
        sys.exit("OpenSim's IK failed")
    return time.perf_counter() - start


def upright_once(out):
    cmd = [
        UPRIGHT, "ik", os.path.join(DATA, "ik_test_subject01_simbody.osim"),
        "--setup", os.path.join(DATA, "subject01_Setup_IK.xml"),
        "--markers", os.path.join(DATA, "subject01_walk1.trc"), "--out", out,
    ]
    start = time.perf_counter()
    p = subprocess.run(cmd, capture_output=True, text=True, check=True)
    wall = time.perf_counter() - start
    solve = float(re.search(r"solve ([0-9.]+) s", p.stdout).group(1))
    return wall, solve


def opensim_id_once(out, ik):
    tool = osim.InverseDynamicsTool()
    model = osim.Model(os.path.join(DATA, "ik_test_subject01_simbody.osim"))
    tool.setModel(model)
    tool.setCoordinatesFileName(ik)
    tool.setExternalLoadsFileName(os.path.join(DATA, "subject01_walk1_grf.xml"))
    tool.setLowpassCutoffFrequency(6.0)
    tool.setStartTime(0.4)
    tool.setEndTime(1.6)
    tool.setResultsDir(out)
    tool.setOutputGenForceFileName("id.sto")
    excluded = osim.ArrayStr()
    excluded.append("Muscles")
    tool.setExcludedForces(excluded)
    start = time.perf_counter()
    if not tool.run():
        sys.exit("OpenSim's ID failed")
    return time.perf_counter() - start


def upright_id_once(out, ik):
    cmd = [
        UPRIGHT, "inverse-dynamics", os.path.join(DATA, "ik_test_subject01_simbody.osim"),
        "--coordinates", ik, "--external-loads", os.path.join(DATA, "subject01_walk1_grf.xml"),
        "--cutoff", "6", "--out", out,
    ]
    start = time.perf_counter()
    p = subprocess.run(cmd, capture_output=True, text=True, check=True)
    wall = time.perf_counter() - start
    dyn = float(re.search(r"dynamics ([0-9.]+) ms", p.stdout).group(1)) / 1e3
    return wall, dyn


def main():
    repeats = int(sys.argv[1]) if len(sys.argv) > 1 else 5
    osim.Logger.setLevelString("error")
    os_t, up_t, up_s = [], [], []
    with tempfile.TemporaryDirectory() as tmp:
        for _ in range(repeats):
            os_t.append(opensim_once(tmp))
            wall, solve = upright_once(tmp)
            up_t.append(wall)
            up_s.append(solve)
    m_os, m_up, m_s = (statistics.median(v) for v in (os_t, up_t, up_s))
    print(f"OpenSim 4.6 IK tool.run()  median {1e3 * m_os:8.1f} ms  ({', '.join(f'{1e3 * t:.0f}' for t in os_t)})")
    print(f"upright ik, whole command  median {1e3 * m_up:8.1f} ms  ({', '.join(f'{1e3 * t:.1f}' for t in up_t)})")
    print(f"upright ik, solve only     median {1e3 * m_s:8.1f} ms")
    print(f"ratio OpenSim / upright: {m_os / m_up:.0f}x (whole command), {m_os / m_s:.0f}x (solve)")
    ik = os.path.join(ROOT, "crates", "upright-lab", "tests", "fixtures", "opensim", "subject01_walk1_ik.mot")
    os_d, up_d, up_dyn = [], [], []
    with tempfile.TemporaryDirectory() as tmp:
        for _ in range(repeats):
            os_d.append(opensim_id_once(tmp, ik))
            wall, dyn = upright_id_once(tmp, ik)
            up_d.append(wall)
            up_dyn.append(dyn)
    m_od, m_ud, m_dy = (statistics.median(v) for v in (os_d, up_d, up_dyn))
    print(f"OpenSim 4.6 ID tool.run()  median {1e3 * m_od:8.1f} ms  ({', '.join(f'{1e3 * t:.0f}' for t in os_d)})")
    print(f"upright inverse-dynamics   median {1e3 * m_ud:8.1f} ms  ({', '.join(f'{1e3 * t:.1f}' for t in up_d)})")
    print(f"upright, dynamics only     median {1e3 * m_dy:8.2f} ms")
    print(f"ratio OpenSim / upright: {m_od / m_ud:.0f}x (whole command), {m_od / m_dy:.0f}x (dynamics)")


if __name__ == "__main__":
    main()
