#!/usr/bin/env python3
"""Generate reference fixtures for upright-model from OpenSim itself.

Usage (from the repository root, with OpenSim 4.6 from PyPI in a venv outside git):

    python3 -m venv .venv-ref && .venv-ref/bin/pip install opensim
    .venv-ref/bin/python tools/opensim-reference/make_fixtures.py

For every model (the shared models in ../shared/models and the project's own models in
models/) it draws random states within the coordinate ranges and records, per state:
total mass, centre of mass position and velocity, body origins in ground, generalised
forces from OpenSim's InverseDynamicsSolver (gravity and passive forces only, and with the
contact forces as well), the mass matrix, each contact pair's force on its sphere, and
the values of coupled (dependent) coordinates, and the value of each
ExpressionBasedCoordinateForce's formula. Muscles are disabled: upright's muscles
apply no force yet. Output: crates/upright-model/tests/fixtures/<model>.json.

When the model has a pelvis_ty coordinate and contact, half of the states set pelvis_ty so
that the lowest floor sphere is indented by 0-8 mm (contact forces active), the other half
so that every floor sphere is 5 mm to 20 cm clear of the floor.
"""

import json
import math
import os
import random
import sys

import opensim as osim

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.normpath(os.path.join(HERE, "..", ".."))
SHARED = os.path.normpath(os.path.join(REPO, "..", "shared", "models"))
DATA = os.path.normpath(os.path.join(REPO, "..", "shared", "data", "opensim-core"))
OUT = os.path.join(REPO, "crates", "upright-model", "tests", "fixtures")
N_STATES = 24
SEED = 20261213


def model_files():
    """(label, path) of every model with fixtures."""
    files = [
        ("2D_gait", os.path.join(SHARED, "2D_gait.osim")),
        ("squatToStand_3dof9musc", os.path.join(SHARED, "squatToStand_3dof9musc.osim")),
    ]
    for name in ("sts_healthy_planar", "sts_amputee_left", "sts_amputee_right"):
        files.append((name, os.path.join(REPO, "models", name + ".osim")))
    # Synthetic 3-D model exercising every joint, function and force type upright reads.
    files.append(("verification", os.path.join(OUT, "verification.osim")))
    # The same with ExpressionBasedCoordinateForces (nonlinear formulas in q and qdot).
    files.append(("expression", os.path.join(OUT, "expression.osim")))
    # 3-D models with markers, in OpenSim's pre-4.0 layouts (OpenSim upgrades them on
    # load): gait2354's scaled subject (CustomJoints, SimmSpline knee translations scaled
    # by MultiplierFunctions, 23 coordinates, 39 markers) and Moco's planar 10-DOF
    # marker-tracking model.
    files.append(("gait2354_subject01", os.path.join(DATA, "gait2354", "ik_test_subject01_simbody.osim")))
    files.append(("marker_tracking_10dof", os.path.join(DATA, "marker_tracking_10dof", "subject01.osim")))
    return [(label, path) for label, path in files if os.path.exists(path)]


# Models added after the first fixtures draw from a generator of their own (seeded with
# SEED and their label), so that adding one changes no other fixture: the others share
# one generator in the order of model_files().
OWN_GENERATOR = {"expression", "gait2354_subject01", "marker_tracking_10dof"}


def expression_forces(model):
    return components_of(
        model, "ExpressionBasedCoordinateForce", osim.ExpressionBasedCoordinateForce.safeDownCast
    )


def vec3(v):
    return [v.get(0), v.get(1), v.get(2)]


def downcast_couplers(model):
    out = []
    cs = model.getConstraintSet()
    for i in range(cs.getSize()):
        c = osim.CoordinateCouplerConstraint.safeDownCast(cs.get(i))
        if c is not None:
            out.append(c)
    return out


def components_of(model, class_name, cast):
    """Every component of a class, wherever it sits in the model (sets or components)."""
    out = []
    for c in model.getComponentsList():
        if c.getConcreteClassName() == class_name:
            out.append(cast(c))
    return out


def contact_pairs(model):
    return components_of(model, "SmoothSphereHalfSpaceForce", osim.SmoothSphereHalfSpaceForce.safeDownCast)


MUSCLES = ("DeGrooteFregly2016Muscle", "Millard2012EquilibriumMuscle", "Thelen2003Muscle")


def disable_muscles(model, state):
    for cls in MUSCLES:
        for m in components_of(model, cls, osim.Muscle.safeDownCast):
            m.setAppliesForce(state, False)


def mobility_order(model, state, coords):
    """Mobility (u) index of each coordinate, found by setting one speed at a time."""
    order = {}
    for c in coords:
        for d in coords:
            d.setSpeedValue(state, 0.0)
        c.setSpeedValue(state, 1.0)
        u = state.getU()
        hits = [i for i in range(u.size()) if u.get(i) == 1.0]
        assert len(hits) == 1, c.getName()
        order[c.getName()] = hits[0]
    for d in coords:
        d.setSpeedValue(state, 0.0)
    return order


def coupled_values(couplers, values, speeds, accels):
    """Fill dependent coordinates from their coupler functions (chain rule)."""
    for c in couplers:
        ind = c.getIndependentCoordinateNames().get(0)
        dep = c.getDependentCoordinateName()
        f = c.getFunction()
        x = osim.Vector(1, values[ind])
        scale = osim.PropertyHelper.getValueDouble(c.getPropertyByName("scale_factor"))
        d1 = f.calcDerivative(osim.StdVectorInt([0]), x)
        d2 = f.calcDerivative(osim.StdVectorInt([0, 0]), x)
        values[dep] = scale * f.calcValue(x)
        speeds[dep] = scale * d1 * speeds[ind]
        accels[dep] = scale * (d2 * speeds[ind] ** 2 + d1 * accels[ind])


def lowest_sphere_gap(model, state, pairs):
    """Smallest clearance (m) of a sphere surface above a floor half-space."""
    gap = None
    for p in pairs:
        sph = osim.ContactSphere.safeDownCast(p.getConnectee("sphere"))
        hs = osim.ContactHalfSpace.safeDownCast(p.getConnectee("half_space"))
        if sph is None or hs is None:
            continue
        if hs.getFrame().getName() != model.getGround().getName() or hs.getName() == "seat":
            continue  # the floor only: ground half-spaces other than the STS models' seat
        centre = sph.getFrame().findStationLocationInGround(state, sph.get_location())
        # The half-space frame in ground; its x axis is the normal, the solid on its side.
        x_gh = hs.getFrame().getTransformInGround(state).compose(hs.getTransform())
        loc = x_gh.p()
        n = [x_gh.R().get(i, 0) for i in range(3)]
        d = sum((centre.get(i) - loc.get(i)) * n[i] for i in range(3))
        # d is negative above the floor; the sphere surface is at -d - R above it.
        g = -d - sph.getRadius()
        gap = g if gap is None else min(gap, g)
    return gap


def set_state(model, state, coords, values, speeds):
    for c in coords:
        c.setValue(state, values[c.getName()], False)
    for c in coords:
        c.setSpeedValue(state, speeds[c.getName()])


def sample(model, label, path, rng):
    state = model.initSystem()
    disable_muscles(model, state)
    coords = [model.getCoordinateSet().get(i) for i in range(model.getCoordinateSet().getSize())]
    couplers = downcast_couplers(model)
    dependent = {c.getDependentCoordinateName() for c in couplers}
    pairs = contact_pairs(model)
    order = mobility_order(model, state, coords)
    n = len(coords)
    by_u = sorted(coords, key=lambda c: order[c.getName()])
    names_u = [c.getName() for c in by_u]
    solver = osim.InverseDynamicsSolver(model)
    bodies = [model.getBodySet().get(i) for i in range(model.getBodySet().getSize())]
    states = []
    for k in range(N_STATES):
        values, speeds, accels = {}, {}, {}
        for c in coords:
            name = c.getName()
            if name in dependent:
                continue
            lo, hi = c.getRangeMin(), c.getRangeMax()
            if name.endswith("_tx") or name.endswith("_ty"):
                lo, hi = max(lo, -1.0), min(hi, 1.0)
            values[name] = rng.uniform(lo, hi)
            speeds[name] = rng.uniform(-2.0, 2.0)
            accels[name] = rng.uniform(-5.0, 5.0)
        coupled_values(couplers, values, speeds, accels)
        if "pelvis_ty" in values and pairs:
            set_state(model, state, coords, values, {c.getName(): 0.0 for c in coords})
            model.realizePosition(state)
            gap = lowest_sphere_gap(model, state, pairs)
            if gap is not None:
                if k % 2 == 0:
                    # Indent the lowest foot sphere by 0 to 8 mm.
                    values["pelvis_ty"] -= gap + rng.uniform(0.0, 0.008)
                    speeds["pelvis_ty"] = rng.uniform(-0.3, 0.3)
                else:
                    # Every foot sphere 5 mm to 20 cm clear of the floor.
                    values["pelvis_ty"] -= gap - rng.uniform(0.005, 0.2)
        set_state(model, state, coords, values, speeds)
        model.realizeAcceleration(state)
        udot = osim.Vector(n, 0.0)
        for c in coords:
            udot.set(order[c.getName()], accels[c.getName()])
        entry = {
            "q": values,
            "u": speeds,
            "udot": accels,
            "com_position": vec3(model.calcMassCenterPosition(state)),
            "com_velocity": vec3(model.calcMassCenterVelocity(state)),
            "body_origins": {b.getName(): vec3(b.getPositionInGround(state)) for b in bodies},
            "coupled": {d: values[d] for d in dependent},
        }
        markers = model.getMarkerSet()
        if markers.getSize() > 0:
            entry["markers"] = {
                markers.get(i).getName(): vec3(markers.get(i).getLocationInGround(state))
                for i in range(markers.getSize())
            }
        tau = solver.solve(state, udot)
        entry["id_with_contact"] = {names_u[i]: tau.get(i) for i in range(n)}
        forces = {}
        for p in pairs:
            rec = p.getRecordValues(state)
            forces[p.getName()] = [rec.get(0), rec.get(1), rec.get(2)]
        entry["contact_forces"] = forces
        # Each enabled formula's value (Lepton's evaluation of the expression).
        formulas = [f for f in expression_forces(model) if f.get_appliesForce()]
        if formulas:
            entry["expression_forces"] = {f.getName(): f.calcExpressionForce(state) for f in formulas}
        for p in pairs:
            p.setAppliesForce(state, False)
        model.realizeVelocity(state)
        tau = solver.solve(state, udot)
        entry["id_no_contact"] = {names_u[i]: tau.get(i) for i in range(n)}
        for p in pairs:
            p.setAppliesForce(state, True)
        model.realizeVelocity(state)
        mm = osim.Matrix()
        model.getMatterSubsystem().calcM(state, mm)
        entry["mass_matrix"] = [[mm.get(i, j) for j in range(n)] for i in range(n)]
        states.append(entry)
    labels = pairs[0].getRecordLabels() if pairs else None
    return {
        "model": label,
        "source": os.path.relpath(path, REPO),
        "opensim_version": osim.__version__,
        "seed": SEED,
        "total_mass": model.getTotalMass(state),
        "gravity": vec3(model.getGravity()),
        "mobility_order": names_u,
        "contact_record_labels": [labels.get(i) for i in range(3)] if labels else [],
        "notes": "id_*: InverseDynamicsSolver.solve (constraints ignored; muscles disabled). "
        "mass_matrix: SimbodyMatterSubsystem.calcM, rows/columns in mobility_order. "
        "contact_forces: first three record values (force on the sphere body, ground)."
        + (
            " expression_forces: ExpressionBasedCoordinateForce.calcExpressionForce of each "
            "enabled one."
            if expression_forces(model)
            else ""
        )
        + (" markers: Marker.getLocationInGround." if model.getMarkerSet().getSize() else ""),
        "states": states,
    }


def main():
    osim.Logger.setLevelString("error")
    os.makedirs(OUT, exist_ok=True)
    rng = random.Random(SEED)
    # Labels on the command line write only those fixtures (models with a generator of
    # their own, so that the others' draws do not change).
    only = set(sys.argv[1:])
    if only - OWN_GENERATOR:
        sys.exit(f"only models with their own generator can be written alone: {sorted(OWN_GENERATOR)}")
    for label, path in model_files():
        if only and label not in only:
            continue
        model = osim.Model(path)
        gen = random.Random(f"{SEED}:{label}") if label in OWN_GENERATOR else rng
        data = sample(model, label, path, gen)
        out = os.path.join(OUT, label + ".json")
        with open(out, "w") as fh:
            json.dump(data, fh, indent=1)
        print(f"{label}: {len(data['states'])} states -> {os.path.relpath(out, REPO)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
