#!/usr/bin/env python3
"""Check that OpenSim Moco reads a .sto file written by upright.

Usage (from the repository root, with OpenSim 4.6 from PyPI in .venv-ref):

    .venv-ref/bin/python tools/opensim-reference/check_sto.py solution.sto [--model MODEL.osim]

Opens the file with opensim.MocoTrajectory and prints the numbers of states, controls
and derivatives and the times. With --model it also checks the file against the model as
Moco would: every state is one of the model's state variables and every model state is
in the file, every control is an actuator of the model, and MocoTrajectory.isCompatible
accepts it for a MocoProblem on that model with accelerations required (implicit mode);
it then prints the whole-body centre of mass at the first and last times, from OpenSim.

Exits 0 when every check passes, 1 otherwise.
"""

import argparse
import math
import sys

import opensim as osim


def fail(message):
    print(f"FAIL: {message}")
    sys.exit(1)


def names(array_str):
    return [array_str.get(i) for i in range(array_str.getSize())]


def check_model(traj, model_path):
    model = osim.Model(model_path)
    state = model.initSystem()
    model_states = set(names(model.getStateVariableNames()))
    file_states = set(traj.getStateNames())
    missing = sorted(model_states - file_states)
    extra = sorted(file_states - model_states)
    if missing:
        fail(f"model states missing from the file: {missing}")
    if extra:
        fail(f"states in the file that the model does not have: {extra}")
    actuators = {a.getAbsolutePathString() for a in model.getComponentsList()
                 if isinstance(osim.Actuator.safeDownCast(a), osim.Actuator)}
    for c in traj.getControlNames():
        if c not in actuators:
            fail(f"control {c} is not an actuator of the model")
    accels = set(traj.getAccelerationNames())
    for s in file_states:
        if s.endswith("/value") and s[: -len("value")] + "accel" not in accels:
            fail(f"no derivative (acceleration) for state {s}")
    study = osim.MocoStudy()
    problem = study.updProblem()
    problem.setModel(osim.Model(model_path))
    rep = problem.createRep()
    try:
        ok = traj.isCompatible(rep, True, True)
    except Exception as e:  # noqa: BLE001 - OpenSim raises its own exception types
        fail(f"MocoTrajectory.isCompatible: {e}")
    if not ok:
        fail("MocoTrajectory.isCompatible returned false")
    print(f"model {model.getName()}: {len(model_states)} state variables match; "
          f"{traj.getNumControls()} controls are actuators; isCompatible(accelerations) true")
    states = traj.exportToStatesTrajectory(model)
    for i in (0, states.getSize() - 1):
        s = states.get(i)
        model.realizePosition(s)
        com = model.calcMassCenterPosition(s)
        print(f"  t = {s.getTime():g} s: OpenSim centre of mass "
              f"({com.get(0):.12f}, {com.get(1):.12f}, {com.get(2):.12f}) m")


def main():
    # OpenSim would otherwise write opensim.log wherever a model is loaded from.
    osim.Logger.removeFileSink()
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("sto", help="the .sto file to open")
    parser.add_argument("--model", help="an .osim model to check the file against")
    args = parser.parse_args()
    try:
        traj = osim.MocoTrajectory(args.sto)
    except Exception as e:  # noqa: BLE001
        fail(f"opensim.MocoTrajectory({args.sto!r}): {e}")
    times = traj.getTimeMat()
    print(f"{args.sto}: opened by opensim.MocoTrajectory (OpenSim {osim.GetVersion()})")
    print(f"  num states      {traj.getNumStates()}")
    print(f"  num controls    {traj.getNumControls()}")
    print(f"  num derivatives {traj.getNumDerivatives()}")
    print(f"  num parameters  {traj.getNumParameters()}")
    print(f"  num times       {traj.getNumTimes()}: {', '.join(f'{t:g}' for t in times)}")
    if traj.getNumTimes() == 0:
        fail("no times")
    for block, matrix in (("states", traj.getStatesTrajectoryMat()),
                          ("controls", traj.getControlsTrajectoryMat()),
                          ("derivatives", traj.getDerivativesTrajectoryMat())):
        for row in matrix:
            if not all(math.isfinite(v) for v in row):
                fail(f"non-finite value among the {block}")
    if args.model:
        check_model(traj, args.model)
    print("OK")


if __name__ == "__main__":
    main()
