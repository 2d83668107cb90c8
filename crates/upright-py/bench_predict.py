"""The nominal prediction through the command line and through Python, alternating.

    cargo build --release && pip install ./crates/upright-py
    python crates/upright-py/bench_predict.py [REPEATS]
"""

import os
import statistics
import subprocess
import sys
import tempfile
import time

import upright

ROOT = os.path.normpath(os.path.join(os.path.dirname(__file__), "..", ".."))
STUDY = os.path.join(ROOT, "studies", "sts_amputee_left.toml")
BIN = os.environ.get("UPRIGHT_BIN", os.path.join(ROOT, "target", "release", "upright"))


def main():
    repeats = int(sys.argv[1]) if len(sys.argv) > 1 else 3
    cli, py = [], []
    with tempfile.TemporaryDirectory() as tmp:
        for _ in range(repeats):
            t = time.perf_counter()
            subprocess.run([BIN, "predict", STUDY, "--out", tmp, "--quiet"], check=True, capture_output=True)
            cli.append(time.perf_counter() - t)
            t = time.perf_counter()
            r = upright.Study.from_file(STUDY).predict()
            py.append(time.perf_counter() - t)
    mc, mp = statistics.median(cli), statistics.median(py)
    print(f"upright predict (process)  {', '.join(f'{x:.2f}' for x in cli)} s, median {mc:.2f} s")
    print(f"Study.predict() (Python)   {', '.join(f'{x:.2f}' for x in py)} s, median {mp:.2f} s, objective {r.objective:.6f}")
    print(f"Python over the command line: {100 * (mp / mc - 1):+.1f} %")


if __name__ == "__main__":
    main()
