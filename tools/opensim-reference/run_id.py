"""OpenSim 4.6's inverse dynamics of the Gait2354 walking trial with its measured ground
reaction forces, as reference output for crates/upright-lab/tests/id_opensim.rs.

1. `id_solver.sto`: OpenSim's InverseDynamicsSolver at exactly the kinematics upright
   used (`crates/upright-lab/tests/fixtures/id/kinematics.sto`, written by `upright
   inverse-dynamics ... --cutoff 6` on OpenSim's own IK of the trial), with the
   ExternalLoads of `subject01_walk1_grf.xml` added to the model; muscles disabled.
   The test holds upright's forces at the same states to 1e-6 relative.
2. `id_tool.sto`: OpenSim's InverseDynamicsTool on OpenSim's IK motion with the same
   6 Hz cut-off (its own filter and splines), for the column names and a looser
   comparison of the two pipelines.

    .venv-ref/bin/python tools/opensim-reference/run_id.py
"""

import os

import opensim as osim

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
DATA = os.path.normpath(os.path.join(ROOT, "..", "shared", "data", "opensim-core", "gait2354"))
FIX = os.path.join(ROOT, "crates", "upright-lab", "tests", "fixtures")
OUT = os.path.join(FIX, "id")


def read_sto(path):
    with open(path) as fh:
        lines = fh.read().splitlines()
    k = next(i for i, l in enumerate(lines) if l.strip() == "endheader")
    names = lines[k + 1].split("\t")
    rows = [[float(v) for v in l.split("\t")] for l in lines[k + 2 :] if l.strip()]
    return names, rows


def write_sto(path, title, names, rows):
    with open(path, "w") as fh:
        fh.write(f"{title}\nversion=1\nnRows={len(rows)}\nnColumns={len(names)}\ninDegrees=no\nendheader\n")
        fh.write("\t".join(names) + "\n")
        for r in rows:
            fh.write("\t".join(repr(v) for v in r) + "\n")


def solver_reference():
    model = osim.Model(os.path.join(DATA, "ik_test_subject01_simbody.osim"))
    loads = osim.ExternalLoads(os.path.join(DATA, "subject01_walk1_grf.xml"), True)
    model.addModelComponent(loads)
    state = model.initSystem()
    for i in range(model.getMuscles().getSize()):
        model.getMuscles().get(i).setAppliesForce(state, False)
    coords = model.getCoordinateSet()
    names, rows = read_sto(os.path.join(OUT, "kinematics.sto"))
    col = {n: i for i, n in enumerate(names)}
    solver = osim.InverseDynamicsSolver(model)
    # Mobility order of the coordinates, found by setting one speed at a time.
    cs = [coords.get(i) for i in range(coords.getSize())]
    order = {}
    for c in cs:
        for d in cs:
            d.setSpeedValue(state, 0.0)
        c.setSpeedValue(state, 1.0)
        u = state.getU()
        order[c.getName()] = [i for i in range(u.size()) if u.get(i) == 1.0][0]
    out = []
    for r in rows:
        state.setTime(r[0])
        for c in cs:
            c.setValue(state, r[col[c.getName()]], False)
        for c in cs:
            c.setSpeedValue(state, r[col[c.getName() + "_speed"]])
        model.realizeVelocity(state)
        udot = osim.Vector(len(cs), 0.0)
        for c in cs:
            udot.set(order[c.getName()], r[col[c.getName() + "_acceleration"]])
        tau = solver.solve(state, udot)
        out.append([r[0]] + [tau.get(order[c.getName()]) for c in cs])
    write_sto(os.path.join(OUT, "id_solver.sto"), "InverseDynamicsSolver at upright's kinematics",
              ["time"] + [c.getName() for c in cs], out)
    print(f"id_solver.sto: {len(out)} states")


def tool_reference():
    tool = osim.InverseDynamicsTool()
    model = osim.Model(os.path.join(DATA, "ik_test_subject01_simbody.osim"))
    tool.setModel(model)
    tool.setCoordinatesFileName(os.path.join(FIX, "opensim", "subject01_walk1_ik.mot"))
    tool.setExternalLoadsFileName(os.path.join(DATA, "subject01_walk1_grf.xml"))
    tool.setLowpassCutoffFrequency(6.0)
    tool.setStartTime(0.4)
    tool.setEndTime(1.6)
    tool.setResultsDir(OUT)
    tool.setOutputGenForceFileName("id_tool.sto")
    excluded = osim.ArrayStr()
    excluded.append("Muscles")
    tool.setExcludedForces(excluded)
    if not tool.run():
        raise SystemExit("OpenSim's ID tool failed")
    print("id_tool.sto written")


if __name__ == "__main__":
    osim.Logger.setLevelString("error")
    solver_reference()
    tool_reference()
