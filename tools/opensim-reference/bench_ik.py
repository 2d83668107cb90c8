"""Side by side in one run: OpenSim 4.6's InverseKinematicsTool and `upright ik` on the
Gait2354 walking trial (the tutorial's set-up, 73 frames), alternating, five times each.

OpenSim's time is `tool.run()` (model already loaded); upright's is the whole `upright
ik` command as a process (reading the model, set-up and markers, solving, writing), and
its own reported solve time. Build first: `cargo build --release`.

    .venv-ref/bin/python tools/opensim-reference/bench_ik.py [REPEATS]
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


if __name__ == "__main__":
    main()
