"""The seed's prosthetic-stiffness sweep from Python: its peak joint moments as a pandas
table, and the knee moments over the motion plotted with matplotlib into a PNG.

    pip install ./crates/upright-py pandas matplotlib
    python crates/upright-py/python/examples/stiffness_sweep.py [--intervals N] [--out DIR]

Run from anywhere; the study is the repository's studies/sts_stiffness_sweep.toml.
"""

import argparse
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import pandas as pd  # noqa: E402

import upright  # noqa: E402

ROOT = os.path.normpath(os.path.join(os.path.dirname(__file__), "..", "..", "..", ".."))
STUDY = os.path.join(ROOT, "studies", "sts_stiffness_sweep.toml")
STIFFNESS = [400, 600, 800, 1000]  # N m/rad, the seed's values


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--intervals", type=int, default=None, help="mesh intervals (default: the study's)")
    ap.add_argument("--out", default="results/stiffness_sweep_py", help="output folder")
    ap.add_argument("--jobs", type=int, default=None)
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    results = upright.sweep(
        upright.Study.from_file(STUDY),
        {"prosthesis.stiffness": STIFFNESS},
        jobs=args.jobs,
        out=args.out,
        intervals=args.intervals,
    )
    rows = []
    for k, r in zip(STIFFNESS, results):
        for side, peaks in r.summary["peaks"].items():
            rows.append(
                {
                    "stiffness (N m/rad)": k,
                    "side": side,
                    "hip extension (N m)": peaks["hip_extension_moment"],
                    "knee extension (N m)": peaks["knee_extension_moment"],
                    "ankle plantarflexion (N m)": peaks["ankle_plantarflexion_moment"],
                    "vertical GRF (BW)": peaks["grf_vertical_peak_bw"],
                }
            )
    table = pd.DataFrame(rows).set_index(["stiffness (N m/rad)", "side"])
    with pd.option_context("display.width", 160, "display.max_columns", None, "display.precision", 2):
        print(table)
    fig, axes = plt.subplots(1, 2, figsize=(10, 4), sharey=True)
    for k, r in zip(STIFFNESS, results):
        t = r.series["time"]
        percent = 100 * (t - t[0]) / (t[-1] - t[0])
        for ax, side in zip(axes, ("l", "r")):
            ax.plot(percent, r.series[f"knee_angle_{side}_moment_Nm"], label=f"k = {k}")
    for ax, title in zip(axes, ("left knee (amputated side)", "right knee (intact side)")):
        ax.set_title(title)
        ax.set_xlabel("motion (%)")
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("knee moment (N m)")
    axes[1].legend(title="prosthetic stiffness (N m/rad)")
    fig.tight_layout()
    png = os.path.join(args.out, "knee_moments.png")
    fig.savefig(png, dpi=120)
    print(f"objectives: {', '.join(f'{r.objective:.3f}' for r in results)}; plot: {png}")


if __name__ == "__main__":
    main()
