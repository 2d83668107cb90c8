#!/usr/bin/env python3
"""Check that OpenSim Moco reads a .sto file written by upright.

Usage (from the repository root, with OpenSim 4.6 from PyPI in .venv-ref):

    .venv-ref/bin/python tools/opensim-reference/check_sto.py solution.sto [--model MODEL.osim]
    .venv-ref/bin/python tools/opensim-reference/check_sto.py solution.sto --study STUDY.toml

Opens the file with opensim.MocoTrajectory and prints the numbers of states, controls
and derivatives and the times. With --model it also checks the file against the model as
Moco would: every state is one of the model's state variables and every model state is
in the file, every control is an actuator of the model, and MocoTrajectory.isCompatible
accepts it for a MocoProblem on that model with accelerations required (implicit mode);
it then prints the whole-body centre of mass at the first and last times, from OpenSim.

With --study (a muscle-driven study file) the model is the study's, with its [muscles]
section applied as Moco's examples do in code (replaceMuscles to De Groote-Fregly 2016,
max isometric force scale, active force width scale, rigid or implicit tendons, passive
fibre force off for named muscles, activation smoothing), and the same checks run on it.
Then each multiplier column (a CoordinateCouplerConstraint's lambda_cid<i>_p0) is
compared, at every time, with the generalised force OpenSim's InverseDynamicsSolver
(constraints ignored, every force of the model applied, muscles at the file's states)
needs on the constraint's dependent coordinate at the file's coordinates, speeds and
accelerations: in Moco's convention (M udot + G^T lambda = f, error
scale*f(q_independent) - q_dependent) the two are equal. It prints the largest
difference, at how many times the two agree to 1e-6 (relative to the largest |lambda|),
and fails above 1e-2 (--lambda-tolerance): where a muscle wraps, OpenSim's moment arms
are not those of the exact path upright computes (see the README).

Exits 0 when every check passes, 1 otherwise.
"""

import argparse
import math
import os
import sys
import tomllib

import opensim as osim


def fail(message):
    print(f"FAIL: {message}")
    sys.exit(1)


def names(array_str):
    return [array_str.get(i) for i in range(array_str.getSize())]


def study_model(study_path):
    """The model of a muscle-driven study with its [muscles] section applied."""
    with open(study_path, "rb") as f:
        study = tomllib.load(f)
    model_path = os.path.join(os.path.dirname(study_path), study["model"])
    model = osim.Model(model_path)
    model.finalizeConnections()
    spec = study.get("muscles")
    if spec is None:
        fail(f"{study_path}: no [muscles] section (not a muscle-driven study)")
    known = {"convert", "max_isometric_force_scale", "active_force_width_scale", "tendon",
             "ignore_passive_fiber_force", "min_control", "max_control",
             "activation_dynamics_smoothing"}
    unknown = sorted(set(spec) - known)
    if unknown:
        fail(f"{study_path}: [muscles] keys this script does not apply: {unknown}")
    if spec.get("convert", False):
        osim.DeGrooteFregly2016Muscle.replaceMuscles(model)
    for m in model.getMuscles():
        dgf = osim.DeGrooteFregly2016Muscle.safeDownCast(m)
        if dgf is None:
            fail(f"muscle {m.getName()} is a {m.getConcreteClassName()}, not DeGrooteFregly2016Muscle")
        dgf.set_max_isometric_force(dgf.get_max_isometric_force()
                                    * spec.get("max_isometric_force_scale", 1.0))
        if "active_force_width_scale" in spec:
            dgf.set_active_force_width_scale(spec["active_force_width_scale"])
        if spec["tendon"] == "rigid":
            dgf.set_ignore_tendon_compliance(True)
        else:
            dgf.set_ignore_tendon_compliance(False)
            dgf.set_tendon_compliance_dynamics_mode("implicit")
        if dgf.getName() in spec.get("ignore_passive_fiber_force", []):
            dgf.set_ignore_passive_fiber_force(True)
        if "activation_dynamics_smoothing" in spec:
            dgf.set_activation_dynamics_smoothing(spec["activation_dynamics_smoothing"])
    return model


def check_multipliers(traj, model, tolerance, verbose):
    """Each coupler multiplier against OpenSim's inverse dynamics on its coordinate."""
    names = list(traj.getMultiplierNames())
    if not names:
        return
    study = osim.MocoStudy()
    problem = study.updProblem()
    problem.setModel(model.clone())
    rep = problem.createRep()
    model = osim.Model(model)
    state = model.initSystem()
    coords = model.getCoordinateSet()
    # Mobility (u) index of each coordinate, and the multiplier of each coupler.
    u_index = {}
    for i in range(coords.getSize()):
        c = coords.get(i)
        state.setU(osim.Vector(state.getNU(), 0.0))
        c.setSpeedValue(state, 1.0)
        u_index[c.getAbsolutePathString()] = [state.getU().get(k)
                                               for k in range(state.getNU())].index(1.0)
    # Moco's kinematic constraints (named kinematic_constraint_cid<i>) are the enforced
    # ones, by Simbody constraint index, which follows the ConstraintSet's order.
    cids = sorted(int(n.rsplit("cid", 1)[1]) for n in rep.createKinematicConstraintNames())
    cset = model.getConstraintSet()
    enforced = [cset.get(i) for i in range(cset.getSize()) if cset.get(i).get_isEnforced()]
    if len(enforced) != len(cids):
        fail(f"{len(enforced)} enforced constraints but Moco has {len(cids)} kinematic ones")
    dependent = {}
    for cid, con in zip(cids, enforced):
        coupler = osim.CoordinateCouplerConstraint.safeDownCast(con)
        if coupler is not None:
            dep = coords.get(coupler.getDependentCoordinateName())
            dependent[f"lambda_cid{cid}_p0"] = dep.getAbsolutePathString()
    missing = sorted(set(names) - set(dependent))
    if missing:
        fail(f"multipliers that are not of an enforced coupler: {missing}")
    states = traj.exportToStatesTrajectory(model)
    accel_names = list(traj.getDerivativeNames())
    solver = osim.InverseDynamicsSolver(model)
    for name in names:
        lam = traj.getMultiplierMat(name)
        path = dependent[name]
        worst, at, scale, close = 0.0, 0.0, max(abs(v) for v in lam), 0
        for i in range(states.getSize()):
            s = states.get(i)
            udot = osim.Vector(s.getNU(), 0.0)
            for c, k in u_index.items():
                udot.set(k, traj.getDerivativeMat(c + "/accel")[i] if c + "/accel" in accel_names else 0.0)
            model.realizeVelocity(s)
            tau = solver.solve(s, udot)
            d = abs(tau.get(u_index[path]) - lam[i])
            if d <= 1e-6 * max(scale, 1.0):
                close += 1
            if verbose:
                print(f"    t = {s.getTime():g}: lambda {lam[i]:.9g}, OpenSim {tau.get(u_index[path]):.9g}")
            if d > worst:
                worst, at = d, s.getTime()
        print(f"  {name} ({path}): |lambda| up to {scale:.6g}; largest difference from "
              f"OpenSim's inverse dynamics {worst:.3g} (t = {at:g} s); within 1e-6 relative "
              f"at {close} of {states.getSize()} times")
        if worst > tolerance * max(scale, 1.0):
            fail(f"{name} differs from OpenSim's inverse dynamics on {path} by {worst:.3g}")


def check_model(traj, model_path, model=None):
    if model is None:
        model = osim.Model(model_path)
    else:
        model = osim.Model(model)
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
    problem.setModel(model.clone())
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
    parser.add_argument("--study", help="a muscle-driven study file whose model (with its "
                        "[muscles] section applied) to check the file against")
    parser.add_argument("--lambda-tolerance", type=float, default=1e-2,
                        help="largest multiplier difference, relative to max(1, max |lambda|) "
                        "(default 1e-2: OpenSim's WrapCylinder moment arms are approximate)")
    parser.add_argument("--verbose", action="store_true",
                        help="print each multiplier and OpenSim's value at every time")
    args = parser.parse_args()
    try:
        traj = osim.MocoTrajectory(args.sto)
    except Exception as e:  # noqa: BLE001
        fail(f"opensim.MocoTrajectory({args.sto!r}): {e}")
    times = traj.getTimeMat()
    print(f"{args.sto}: opened by opensim.MocoTrajectory (OpenSim {osim.GetVersion()})")
    print(f"  num states      {traj.getNumStates()}")
    print(f"  num controls    {traj.getNumControls()}")
    print(f"  num multipliers {traj.getNumMultipliers()}")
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
    if args.study:
        model = study_model(args.study)
        check_model(traj, args.study, model)
        check_multipliers(traj, model, args.lambda_tolerance, args.verbose)
    print("OK")


if __name__ == "__main__":
    main()
