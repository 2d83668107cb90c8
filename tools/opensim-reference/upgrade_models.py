"""Re-save OpenSim's pre-4.0 model files with OpenSim 4.6 itself.

OpenSim upgrades an old document (versions 20303, 30000) when it loads it; `print`
writes the upgraded model in the 4.x layout. upright reads both, and the tests in
crates/upright-model/tests/legacy.rs check that the two give the same model.

    .venv-ref/bin/python tools/opensim-reference/upgrade_models.py
"""

import os
import sys

import opensim as osim

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
DATA = os.path.normpath(os.path.join(ROOT, "..", "shared", "data", "opensim-core"))
OUT = os.path.join(ROOT, "crates", "upright-model", "tests", "fixtures", "legacy")

MODELS = [
    ("gait2354/gait2354_simbody.osim", "gait2354_simbody_v4.osim"),
    ("gait2354/ik_test_subject01_simbody.osim", "ik_test_subject01_simbody_v4.osim"),
    ("marker_tracking_10dof/subject01.osim", "marker_tracking_10dof_v4.osim"),
]


def main():
    if not os.path.isdir(DATA):
        sys.exit(f"no data folder {DATA}")
    os.makedirs(OUT, exist_ok=True)
    for src, dst in MODELS:
        model = osim.Model(os.path.join(DATA, src))
        model.initSystem()
        path = os.path.join(OUT, dst)
        model.printToXML(path)
        print(f"{src} -> {os.path.relpath(path, ROOT)} ({os.path.getsize(path)} bytes)")


if __name__ == "__main__":
    main()
