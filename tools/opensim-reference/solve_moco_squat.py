#!/usr/bin/env python3
"""Solve a muscle-driven squat study's problem with OpenSim Moco itself.

Usage (from the repository root, with OpenSim 4.6 from PyPI in .venv-ref):

    .venv-ref/bin/python tools/opensim-reference/solve_moco_squat.py \
        studies/squat_to_stand_effort.toml moco_solution.sto [--intervals 25]

Builds the problem of Moco's squat-to-stand example from the study: its model with the
[muscles] section applied (as check_sto.py does), 1 s from the task's initial to its
final posture at rest, the coordinate bounds of its constraints, excitations within
[min_control, max_control], MocoControlGoal (weight 1), MocoCasADiSolver in implicit
mode, Hermite-Simpson, tolerances 1e-4. Writes Moco's solution, whose multiplier and slack
columns check_sto.py can then compare with OpenSim's inverse dynamics. Slow: 41 minutes
for 25 intervals on a shared 2-core machine.
"""

import argparse
import os
import sys
import tomllib

import opensim as osim

sys.path.insert(0, os.path.dirname(__file__))
from check_sto import study_model  # noqa: E402


def main():
    osim.Logger.removeFileSink()
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("study")
    parser.add_argument("out")
    parser.add_argument("--intervals", type=int, default=25)
    parser.add_argument("--max-iterations", type=int, default=3000,
                        help="IPOPT's iteration limit (the solution reached is written)")
    args = parser.parse_args()
    with open(args.study, "rb") as f:
        study_file = tomllib.load(f)
    task, spec = study_file["task"], study_file["muscles"]
    model = study_model(args.study)
    study = osim.MocoStudy()
    problem = study.updProblem()
    problem.setModel(model)
    problem.setTimeBounds(0, task["duration"])
    bounds = {c["coordinate"]: (c["min"], c["max"]) for c in study_file.get("constraints", [])
              if c.get("type") == "coordinate-bounds"}
    coords = model.getCoordinateSet()
    for name, start in task["initial"].items():
        c = coords.get(name)
        lo, hi = bounds.get(name, (c.getRangeMin(), c.getRangeMax()))
        problem.setStateInfo(c.getAbsolutePathString() + "/value", [lo, hi], start,
                             task["final"][name])
    problem.setStateInfoPattern("/jointset/.*/speed", [], 0, 0)
    for m in model.getMuscles():
        problem.setControlInfo("/forceset/" + m.getName(),
                               [spec.get("min_control", 0.0), spec.get("max_control", 1.0)])
    problem.addGoal(osim.MocoControlGoal("effort"))
    solver = study.initCasADiSolver()
    solver.set_num_mesh_intervals(args.intervals)
    solver.set_optim_convergence_tolerance(1e-4)
    solver.set_optim_constraint_tolerance(1e-4)
    solver.set_multibody_dynamics_mode("implicit")
    solver.set_optim_max_iterations(args.max_iterations)
    solution = study.solve()
    solution.unseal()
    solution.write(args.out)
    print(f"{solution.getStatus()}: objective {solution.getObjective():.6f}; written {args.out}")


if __name__ == "__main__":
    main()
