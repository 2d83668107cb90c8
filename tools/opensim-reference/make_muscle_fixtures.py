#!/usr/bin/env python3
"""Reference fixtures for upright's De Groote-Fregly 2016 muscles, from OpenSim itself.

Usage (from the repository root, with OpenSim 4.6 from PyPI in a venv outside git):

    .venv-ref/bin/python tools/opensim-reference/make_muscle_fixtures.py

Models: ../shared/models/2D_gait.osim (DeGrooteFregly2016Muscle as shipped),
../shared/models/squatToStand_3dof9musc.osim after
DeGrooteFregly2016Muscle.replaceMuscles(model) (it ships Millard2012EquilibriumMuscle),
and crates/upright-model/tests/fixtures/converted_muscles.osim, which this script writes
(Thelen2003Muscle and Millard2012EquilibriumMuscle with non-default values), also after
replaceMuscles.
Output: crates/upright-model/tests/fixtures/muscles_<model>.json with

- "muscles": every DGF property OpenSim holds for each muscle (after the conversion),
  so that a test can check upright's reading and conversion property by property;
- "variants": the model with some properties changed ("settings": tendon compliance on
  or off, tendon dynamics mode, a factor on max_isometric_force, active_force_width_scale,
  muscles with ignore_passive_fiber_force), and for each a list of samples per muscle:
  at N_POSES seeded random poses (coordinates uniform in their ranges, speeds uniform in
  [-1.5, 1.5] rad/s) OpenSim's muscle-tendon length and lengthening speed, the activation
  (and for compliant tendons the normalised tendon force and, implicit mode, its
  derivative) that were set, and OpenSim's outputs (see "columns"). For compliant tendons
  the normalised tendon force is redrawn (up to 30 times) until the normalised fibre
  length is within [0.2, 1.8] and, in explicit mode, the normalised fibre velocity
  within [-1, 1]; a muscle that never gets there at a pose is left out of that pose;
- "activation": da/dt from computeStateVariableDerivatives at random excitation and
  activation, for the file's activation_dynamics_smoothing and for 10. opensim-core 4.6
  keeps the time constants and the smoothing of the first muscle it evaluates in
  function-local statics for the rest of the process, so each such table comes from a
  fresh Python process (this script run with --activation) and the script checks that
  all muscles in it share those three values; where a model's muscles differ, each
  muscle gets its own process with the other muscles removed.
"""

import json
import math
import os
import random
import subprocess
import sys

import opensim as osim

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from make_fixtures import coupled_values, downcast_couplers  # noqa: E402

REPO = os.path.normpath(os.path.join(HERE, "..", ".."))
SHARED = os.path.normpath(os.path.join(REPO, "..", "shared", "models"))
OUT = os.path.join(REPO, "crates", "upright-model", "tests", "fixtures")
N_POSES = 50
N_ACTIVATION = 40
SEED = 20261213
DIGITS = 12

CONVERTED = os.path.join(OUT, "converted_muscles.osim")
MODELS = [
    ("2D_gait", os.path.join(SHARED, "2D_gait.osim"), False),
    ("squatToStand_3dof9musc", os.path.join(SHARED, "squatToStand_3dof9musc.osim"), True),
    # Written by make_converted_model: Thelen and Millard muscles with non-default values.
    ("converted_muscles", CONVERTED, True),
]

# Per model: (variant name, settings). "ignore_tendon_compliance" None keeps the file's.
VARIANTS = {
    "2D_gait": [
        ("as_is", {}),
        ("explicit", {"ignore_tendon_compliance": False, "tendon_compliance_dynamics_mode": "explicit"}),
        (
            "implicit",
            {
                "ignore_tendon_compliance": False,
                "tendon_compliance_dynamics_mode": "implicit",
                "max_isometric_force_scale": 2.0,
                "active_force_width_scale": 1.5,
                "ignore_passive_fiber_force": ["hamstrings_r", "soleus_l"],
            },
        ),
    ],
    "converted_muscles": [
        ("as_converted", {}),
        ("implicit", {"ignore_tendon_compliance": False, "tendon_compliance_dynamics_mode": "implicit"}),
    ],
    "squatToStand_3dof9musc": [
        # As converted: some tendons rigid, the others compliant in explicit mode.
        ("as_converted", {}),
        # Moco's squat-to-stand example: rigid tendons.
        (
            "rigid",
            {
                "ignore_tendon_compliance": True,
                "max_isometric_force_scale": 2.0,
                "active_force_width_scale": 1.5,
            },
        ),
        ("explicit", {"ignore_tendon_compliance": False, "tendon_compliance_dynamics_mode": "explicit"}),
        # Moco's compliant-tendon variant: implicit tendons, soleus passive force off.
        (
            "implicit",
            {
                "ignore_tendon_compliance": False,
                "tendon_compliance_dynamics_mode": "implicit",
                "max_isometric_force_scale": 2.0,
                "active_force_width_scale": 1.5,
                "ignore_passive_fiber_force": ["soleus_r"],
            },
        ),
    ],
}

INPUTS = ["length", "lengthening_speed", "activation", "normalized_tendon_force",
          "normalized_tendon_force_derivative"]
OUTPUTS = [
    ("tendon_force", "getTendonForce"),
    ("normalized_tendon_force", "getNormalizedTendonForce"),
    ("tendon_length", "getTendonLength"),
    ("fiber_length", "getFiberLength"),
    ("normalized_fiber_length", "getNormalizedFiberLength"),
    ("fiber_velocity", "getFiberVelocity"),
    ("normalized_fiber_velocity", "getNormalizedFiberVelocity"),
    ("pennation_angle", "getPennationAngle"),
    ("active_force_length_multiplier", "getActiveForceLengthMultiplier"),
    ("passive_force_multiplier", "getPassiveForceMultiplier"),
    ("force_velocity_multiplier", "getForceVelocityMultiplier"),
    ("active_fiber_force", "getActiveFiberForce"),
    ("passive_fiber_force", "getPassiveFiberForce"),
    ("passive_fiber_elastic_force", "getPassiveFiberElasticForce"),
    ("passive_fiber_damping_force", "getPassiveFiberDampingForce"),
    ("fiber_force", "getFiberForce"),
    ("normalized_tendon_force_derivative", "getNormalizedTendonForceDerivative"),
    ("equilibrium_residual", "getEquilibriumResidual"),
]
NUMBER_PROPERTIES = [
    "max_isometric_force", "optimal_fiber_length", "tendon_slack_length",
    "pennation_angle_at_optimal", "max_contraction_velocity", "activation_time_constant",
    "deactivation_time_constant", "activation_dynamics_smoothing", "default_activation",
    "default_normalized_tendon_force", "active_force_width_scale", "fiber_damping",
    "passive_fiber_strain_at_one_norm_force", "tendon_strain_at_one_norm_force",
]
FLAG_PROPERTIES = ["ignore_tendon_compliance", "ignore_activation_dynamics",
                   "ignore_passive_fiber_force"]
IMPLICIT_DERIVATIVE = "implicitderiv_normalized_tendon_force"


def num(x):
    """An output, to DIGITS significant digits."""
    return float(f"{x:.{DIGITS}g}")


def make_converted_model(path):
    """A shank on a pin knee with a Thelen2003Muscle at its defaults, one with other values
    for every property replaceMuscles carries over, and a Millard2012EquilibriumMuscle
    likewise (the squat model's Millard muscles keep most defaults)."""
    m = osim.Model()
    m.setName("converted_muscles")
    shank = osim.Body("shank", 3.0, osim.Vec3(0, -0.2, 0), osim.Inertia(0.05, 0.01, 0.05))
    m.addBody(shank)
    knee = osim.PinJoint("knee", m.getGround(), osim.Vec3(0), osim.Vec3(0), shank, osim.Vec3(0), osim.Vec3(0))
    knee.updCoordinate().setName("knee_angle")
    knee.updCoordinate().setRangeMin(-1.5)
    knee.updCoordinate().setRangeMax(1.0)
    m.addJoint(knee)

    def add(muscle, y):
        muscle.addNewPathPoint("origin", m.getGround(), osim.Vec3(0.05, 0.3, 0))
        muscle.addNewPathPoint("insertion", shank, osim.Vec3(0.04, y, 0))
        m.addForce(muscle)

    add(osim.Thelen2003Muscle("thelen_default", 800, 0.09, 0.25, 0.1), -0.05)
    t = osim.Thelen2003Muscle("thelen_custom", 1200, 0.07, 0.3, 0.2)
    t.set_FmaxTendonStrain(0.033)
    t.set_FmaxMuscleStrain(0.5)
    t.set_activation_time_constant(0.02)
    t.set_deactivation_time_constant(0.07)
    t.set_default_activation(0.2)
    t.set_ignore_tendon_compliance(True)
    t.setMinControl(0.02)
    t.setMaxControl(0.95)
    t.setMaxContractionVelocity(8)
    add(t, -0.08)
    mi = osim.Millard2012EquilibriumMuscle("millard_custom", 1500, 0.1, 0.3, 0.15)
    mi.set_fiber_damping(0.05)
    mi.set_activation_time_constant(0.012)
    mi.set_deactivation_time_constant(0.05)
    mi.set_default_activation(0.1)
    mi.upd_FiberForceLengthCurve().set_strain_at_one_norm_force(0.6)
    mi.upd_TendonForceLengthCurve().set_strain_at_one_norm_force(0.04)
    mi.set_ignore_activation_dynamics(True)
    add(mi, -0.1)
    m.finalizeConnections()
    m.printToXML(path)


def load(path, convert):
    model = osim.Model(path)
    if convert:
        osim.DeGrooteFregly2016Muscle.replaceMuscles(model)
    return model


def dgf_muscles(model):
    """Every muscle, wherever it sits in the model (sets or components); all must be DGF."""
    out = []
    for c in model.getComponentsList():
        m = osim.Muscle.safeDownCast(c)
        if m is None:
            continue
        d = osim.DeGrooteFregly2016Muscle.safeDownCast(c)
        assert d is not None, f"{c.getName()} is a {c.getConcreteClassName()}"
        out.append(d)
    return out


def properties(d):
    p = {name: getattr(d, "get_" + name)() for name in NUMBER_PROPERTIES}
    p.update({name: bool(getattr(d, "get_" + name)()) for name in FLAG_PROPERTIES})
    p["tendon_compliance_dynamics_mode"] = d.get_tendon_compliance_dynamics_mode()
    p["min_control"] = d.getMinControl()
    p["max_control"] = d.getMaxControl()
    return p


def apply(model, settings):
    for d in dgf_muscles(model):
        if settings.get("ignore_tendon_compliance") is not None:
            d.set_ignore_tendon_compliance(settings["ignore_tendon_compliance"])
        if "tendon_compliance_dynamics_mode" in settings:
            d.set_tendon_compliance_dynamics_mode(settings["tendon_compliance_dynamics_mode"])
        if "max_isometric_force_scale" in settings:
            d.set_max_isometric_force(d.get_max_isometric_force() * settings["max_isometric_force_scale"])
        if "active_force_width_scale" in settings:
            d.set_active_force_width_scale(settings["active_force_width_scale"])
        if d.getName() in settings.get("ignore_passive_fiber_force", []):
            d.set_ignore_passive_fiber_force(True)
    model.finalizeFromProperties()


def draw_poses(model, rng):
    coords = [model.getCoordinateSet().get(i) for i in range(model.getCoordinateSet().getSize())]
    couplers = downcast_couplers(model)
    dependent = {c.getDependentCoordinateName() for c in couplers}
    poses = []
    for _ in range(N_POSES):
        values, speeds, accels = {}, {}, {}
        for c in coords:
            name = c.getName()
            if name in dependent:
                continue
            values[name] = rng.uniform(c.getRangeMin(), c.getRangeMax())
            speeds[name] = rng.uniform(-1.5, 1.5)
            accels[name] = 0.0
        coupled_values(couplers, values, speeds, accels)
        poses.append((values, speeds))
    return poses


def set_pose(model, state, values, speeds):
    cs = model.getCoordinateSet()
    for i in range(cs.getSize()):
        c = cs.get(i)
        c.setValue(state, values[c.getName()], False)
    for i in range(cs.getSize()):
        c = cs.get(i)
        c.setSpeedValue(state, speeds[c.getName()])


def acceptable(d, state):
    """Normalised fibre length in [0.2, 1.8] (and velocity in [-1, 1] in explicit mode)."""
    lf = d.getNormalizedFiberLength(state)
    if not (0.2 <= lf <= 1.8):
        return False
    if d.get_tendon_compliance_dynamics_mode() == "explicit":
        v = d.getNormalizedFiberVelocity(state)
        return math.isfinite(v) and -1.0 <= v <= 1.0
    return True


def sample_variant(path, convert, settings, poses, rng):
    model = load(path, convert)
    apply(model, settings)
    state = model.initSystem()
    muscles = dgf_muscles(model)
    samples = {d.getName(): [] for d in muscles}
    for values, speeds in poses:
        set_pose(model, state, values, speeds)
        model.realizeVelocity(state)
        inputs = {}
        todo = []
        for d in muscles:
            compliant = not d.get_ignore_tendon_compliance()
            implicit = compliant and d.get_tendon_compliance_dynamics_mode() == "implicit"
            a = num(rng.uniform(0.02, 1.0))
            ft = num(rng.uniform(0.02, 1.2)) if compliant else 0.0
            dft = num(rng.uniform(-3.0, 3.0)) if implicit else 0.0
            inputs[d.getName()] = [a, ft, dft]
            d.setActivation(state, a)
            if compliant:
                d.setNormalizedTendonForce(state, ft)
                todo.append(d)
            if implicit:
                d.setDiscreteVariableValue(state, IMPLICIT_DERIVATIVE, dft)
        # Redraw compliant muscles' tendon forces until the fibre is in range.
        dropped = set()
        for _ in range(30):
            model.realizeDynamics(state)
            bad = [d for d in todo if not acceptable(d, state)]
            if not bad:
                break
            for d in bad:
                ft = num(rng.uniform(0.02, 1.2))
                inputs[d.getName()][1] = ft
                d.setNormalizedTendonForce(state, ft)
        else:
            model.realizeDynamics(state)
            dropped = {d.getName() for d in todo if not acceptable(d, state)}
        model.realizeAcceleration(state)
        for d in muscles:
            name = d.getName()
            if name in dropped:
                continue
            a, ft, dft = inputs[name]
            # Inputs in full: fibre length is a difference of path and tendon lengths.
            row = [d.getLength(state), d.getLengtheningSpeed(state), a, ft, dft]
            compliant = not d.get_ignore_tendon_compliance()
            for key, getter in OUTPUTS:
                if key == "equilibrium_residual" and not compliant:
                    row.append(0.0)
                    continue
                row.append(num(getattr(d, getter)(state)))
            samples[name].append(row)
        # Last (it changes the state): the equilibrium normalised tendon force at the
        # same length, speed and activation, as computeInitialFiberEquilibrium finds it.
        for d in muscles:
            name = d.getName()
            if name in dropped:
                continue
            if d.get_ignore_tendon_compliance():
                samples[name][-1].append(0.0)
                continue
            try:
                d.computeInitialFiberEquilibrium(state)
                samples[name][-1].append(num(d.getNormalizedTendonForce(state)))
            except RuntimeError as e:
                # "Function has same sign at bounds of 0 and 5": no equilibrium.
                assert "same sign" in str(e), str(e)
                samples[name][-1].append(None)
    return samples


def activation_table(label, path, convert, smoothing, only=None):
    """Run in a fresh process: da/dt at random (e, a) for every muscle (or only the muscle
    `only`, the others removed from the model)."""
    model = load(path, convert)
    if only is not None:
        forces = model.updForceSet()
        for i in reversed(range(forces.getSize())):
            if osim.Muscle.safeDownCast(forces.get(i)) is not None and forces.get(i).getName() != only:
                forces.remove(i)
        model.finalizeFromProperties()
    muscles = dgf_muscles(model)
    if smoothing is not None:
        for d in muscles:
            d.set_activation_dynamics_smoothing(smoothing)
    consts = {(d.get_activation_time_constant(), d.get_deactivation_time_constant(),
               d.get_activation_dynamics_smoothing()) for d in muscles}
    assert len(consts) == 1, f"{label}: muscles differ in activation constants {consts}"
    state = model.initSystem()
    rng = random.Random(SEED + (0 if smoothing is None else int(smoothing)))
    out = {d.getName(): [] for d in muscles}
    for _ in range(N_ACTIVATION):
        controls = model.updControls(state)
        chosen = []
        for d in muscles:
            e, a = num(rng.uniform(0.0, 1.0)), num(rng.uniform(0.01, 1.0))
            d.setActivation(state, a)
            d.setControls(osim.Vector(1, e), controls)
            chosen.append((d, e, a))
        model.setControls(state, controls)
        model.realizeAcceleration(state)
        for d, e, a in chosen:
            assert d.getExcitation(state) == e
            out[d.getName()].append([e, a, num(d.getStateVariableDerivativeValue(state, "activation"))])
    return {"smoothing": consts.pop()[2], "samples": out}


def main():
    osim.Logger.setLevelString("error")
    if len(sys.argv) in (4, 5) and sys.argv[1] == "--activation":
        label, smoothing = sys.argv[2], sys.argv[3]
        only = sys.argv[4] if len(sys.argv) == 5 else None
        label, path, convert = next(m for m in MODELS if m[0] == label)
        b = None if smoothing == "file" else float(smoothing)
        json.dump(activation_table(label, path, convert, b, only), sys.stdout)
        return 0
    make_converted_model(CONVERTED)
    rng = random.Random(SEED)
    for label, path, convert in MODELS:
        model = load(path, convert)
        model.initSystem()
        poses = draw_poses(model, rng)
        data = {
            "model": label,
            "source": os.path.relpath(path, REPO),
            "converted_with_replace_muscles": convert,
            "opensim_version": osim.__version__,
            "seed": SEED,
            "poses": N_POSES,
            "columns": INPUTS + [k for k, _ in OUTPUTS] + ["equilibrium_normalized_tendon_force"],
            "notes": "Rows: inputs set (length and lengthening_speed from OpenSim's path), then "
            "DeGrooteFregly2016Muscle getters after realizeAcceleration. Unused inputs are 0; "
            "equilibrium_residual (getEquilibriumResidual: over max_isometric_force in 4.6) is 0 for rigid tendons. "
            "equilibrium_normalized_tendon_force: getNormalizedTendonForce after "
            "computeInitialFiberEquilibrium at the same length, speed and activation (0 if rigid, null where OpenSim finds no sign change of the residual over [0, 5]). "
            "Outputs to 12 significant digits, inputs in full.",
            "muscles": {d.getName(): properties(d) for d in dgf_muscles(model)},
            "variants": [],
            "activation": [],
        }
        for name, settings in VARIANTS[label]:
            samples = sample_variant(path, convert, settings, poses, rng)
            data["variants"].append({"name": name, "settings": settings, "samples": samples})
            print(f"{label}/{name}: {sum(len(s) for s in samples.values())} samples")
        # One process per table; per muscle where the muscles' constants differ.
        consts = {(p["activation_time_constant"], p["deactivation_time_constant"],
                   p["activation_dynamics_smoothing"]) for p in data["muscles"].values()}
        groups = [[]] if len(consts) == 1 else [
            [name] for name, p in data["muscles"].items() if not p["ignore_activation_dynamics"]]
        for smoothing in ("file", "10"):
            for group in groups:
                out = subprocess.run([sys.executable, __file__, "--activation", label, smoothing] + group,
                                     check=True, capture_output=True, text=True).stdout
                data["activation"].append(json.loads(out))
        out = os.path.join(OUT, f"muscles_{label}.json")
        with open(out, "w") as fh:
            json.dump(data, fh, separators=(",", ":"))
            fh.write("\n")
        print(f"{label} -> {os.path.relpath(out, REPO)} ({os.path.getsize(out) // 1024} KiB)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
