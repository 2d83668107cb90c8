"""OpenSim 4.6's InverseKinematicsTool on the Gait2354 walking trial, as reference output.

Runs the tutorial's own set-up (`subject01_Setup_IK.xml`: its task set, time range
0.4-1.6 s, accuracy 1e-5) on the scaled subject model it names
(`ik_test_subject01_simbody.osim` in ../shared/data/opensim-core/gait2354) and writes
OpenSim's outputs, unchanged, to crates/upright-lab/tests/fixtures/opensim/:
`subject01_walk1_ik.mot` (joint angles in degrees) and
`subject01_walk1_ik_ik_marker_errors.sto` (per frame: total squared error, RMS and
maximum marker error). crates/upright-lab/tests/opensim.rs compares upright's IK with them.

    .venv-ref/bin/python tools/opensim-reference/run_ik.py
"""

import os
import shutil
import sys
import time

import opensim as osim

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
DATA = os.path.normpath(os.path.join(ROOT, "..", "shared", "data", "opensim-core", "gait2354"))
OUT = os.path.join(ROOT, "crates", "upright-lab", "tests", "fixtures", "opensim")


def main():
    osim.Logger.setLevelString("warn")
    os.makedirs(OUT, exist_ok=True)
    tool = osim.InverseKinematicsTool(os.path.join(DATA, "subject01_Setup_IK.xml"))
    model = osim.Model(os.path.join(DATA, "ik_test_subject01_simbody.osim"))
    tool.setModel(model)
    tool.set_marker_file(os.path.join(DATA, "subject01_walk1.trc"))
    tool.setResultsDir(OUT)
    tool.setOutputMotionFileName(os.path.join(OUT, "subject01_walk1_ik.mot"))
    tool.set_report_errors(True)
    start = time.perf_counter()
    ok = tool.run()
    wall = time.perf_counter() - start
    if not ok:
        sys.exit("OpenSim's IK failed")
    print(f"OpenSim IK: {wall:.3f} s -> {os.path.relpath(OUT, ROOT)}")


if __name__ == "__main__":
    main()
