#!/usr/bin/env python3
"""Reference fixtures for muscle paths: lengths and moment arms from OpenSim itself.

Usage (from the repository root, OpenSim 4.6 from PyPI in .venv-ref, see README.md):

    .venv-ref/bin/python tools/opensim-reference/make_path_fixtures.py

For both shared models, and the synthetic tests/fixtures/paths_verification.osim, it
draws 60 random poses (seeded) with every independent
coordinate uniform in its range and each coupled coordinate set from its coupler
function, realizes position, and records for every muscle:

- `length`: `muscle.getLength(state)`;
- `speed`: `muscle.getLengtheningSpeed(state)` at random speeds `u` (uniform in [-2, 2],
  the coupled coordinate's speed by the chain rule);
- `moment_arms`: `muscle.computeMomentArm(state, coordinate)` about every independent
  coordinate (OpenSim's MomentArmSolver: forces of a unit tension along the current path,
  mapped to mobility forces, with the coupler's speed coupling);
- `wraps_active`: how many wraps OpenSim put on the path.

For muscles whose path has PathWraps it also records an exact-geodesic reference
(`geodesic_length`, `geodesic_moment_arms`), because OpenSim's WrapCylinder is not exact:
it finds the tangent points' heights by an iteration that stops within 0.1 degree of
tangency (or after 100 steps), so its wrapped lengths exceed the shortest path by up to a
few 1e-5 m and its moment arms (forces along its tangent lines) differ by more; and with
two wraps on one path (med_gas_r) `getLength` mixes wrap-point positions cached in its
first pass with arc lengths of its last (stale `getLocationInGround` of PathWrapPoints),
which can make it millimetres off its own current path. The reference takes body and
wrap-object poses from OpenSim at each pose and computes the shortest path over each
cylinder in closed form (straight line, helix, straight line), with OpenSim's decisions
of which segment wraps and on which side (WrapCylinder::wrapLine, quadrant rules), and
with two wraps alternates them until the length settles. Its moment arms are central
differences (h = 1e-6) of that length, with the coupled coordinate following its coupler.
`current_path_length` is the length of OpenSim's own final current path (segments from
the wrap points' fresh locations, plus its arc lengths), for reference. `same_wraps` says
whether the reference put the same wraps on the path, in the same order, as OpenSim did,
and `tangent_xy_error` is the largest distance (m) between its tangent points and
OpenSim's seen along the cylinder axis, where OpenSim places them exactly too (with two
wraps, OpenSim's stop after its last pass moves them slightly).

For muscles with a MovingPathPoint it records `fd_moment_arms`, central differences of
OpenSim's own `getLength`: `computeMomentArm` adds the moving point's own motion
(`GeometryPath::addInEquivalentForces`) with its derivative expressed in ground through
the body's rotation, leaving out the rotation of the point's offset frame in the body, so
on a rotated offset frame it is not the derivative of OpenSim's length.

Output: crates/upright-model/tests/fixtures/paths_<model>.json.
"""

import json
import math
import os
import random
import sys

import numpy as np
import opensim as osim

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.normpath(os.path.join(HERE, "..", ".."))
SHARED = os.path.normpath(os.path.join(REPO, "..", "shared", "models"))
OUT = os.path.join(REPO, "crates", "upright-model", "tests", "fixtures")
N_POSES = 60
SEED = 20261214
FD_STEP = 1e-6
MUSCLES = ("DeGrooteFregly2016Muscle", "Millard2012EquilibriumMuscle", "Thelen2003Muscle")


def vec(v):
    return np.array([v.get(0), v.get(1), v.get(2)])


def rot(X):
    return np.array([[X.R().get(i, j) for j in range(3)] for i in range(3)])


def body_xyz(a):
    """Body-fixed X-Y-Z rotation matrix (OpenSim's xyz_body_rotation)."""
    out = np.eye(3)
    for axis, t in enumerate(a):
        c, s = math.cos(t), math.sin(t)
        r = np.eye(3)
        i, j = [(1, 2), (2, 0), (0, 1)][axis]
        r[i, i], r[i, j], r[j, i], r[j, j] = c, -s, s, c
        out = out @ r
    return out


# ---------------------------------------------------------------------------
# Exact geodesic over a cylinder (axis z, centred), OpenSim's wrap decisions.

def side(v):
    return 1 if v >= 0.0 else -1


def tangent(x, y, r, ahead):
    rho2 = x * x + y * y
    d = math.sqrt(rho2 - r * r)
    k = r / rho2
    if ahead:
        return (k * (x * r - d * y), k * (y * r + d * x))
    return (k * (x * r + d * y), k * (y * r - d * x))


def turn(a, b, ccw):
    cross = a[0] * b[1] - a[1] * b[0]
    dot = a[0] * b[0] + a[1] * b[1]
    t = math.atan2(cross if ccw else -cross, dot)
    return t + 2 * math.pi if t < -1e-12 else t


def quadrant(text):
    if text in ("all", "ALL", "All", "Unassigned"):
        return None
    sign = -1 if text.startswith("-") else 1
    return ("xyz".index(text.lstrip("+-").lower()), sign)


def wrap_cylinder(p1, p2, r, length, quad):
    """None, "inside", or (t1, t2, arc, mandatory) in the cylinder frame."""
    if p1[0] ** 2 + p1[1] ** 2 < r * r or p2[0] ** 2 + p2[1] ** 2 < r * r:
        return "inside"
    dx, dy = p2[0] - p1[0], p2[1] - p1[1]
    den = dx * dx + dy * dy
    t12 = -(p1[0] * dx + p1[1] * dy) / den if den > 0 else float("nan")
    near = p1 + t12 * (p2 - p1)
    hit = near[0] ** 2 + near[1] ** 2 < r * r and 0.0 < t12 < 1.0
    c1_ccw, c1_cw = tangent(p1[0], p1[1], r, True), tangent(p1[0], p1[1], r, False)
    c2_cw, c2_ccw = tangent(p2[0], p2[1], r, True), tangent(p2[0], p2[1], r, False)
    if quad is None:
        if not hit:
            return None
        ccw = turn(c1_ccw, c2_ccw, True) <= turn(c1_cw, c2_cw, False)
        mandatory = True
    else:
        axis, sign = quad
        s1, s2 = side(p1[axis]), side(p2[axis])
        if s1 == sign or s2 == sign:
            if hit:
                mandatory = True
            elif s1 != s2 and side(near[axis]) != sign:
                mandatory = False
            else:
                return None
        else:
            mandatory = False

        def on(c, z):
            return side((c[0], c[1], z)[axis]) == sign

        o1a, o1b = on(c1_ccw, p1[2]), on(c1_cw, p1[2])
        o2a, o2b = on(c2_cw, p2[2]), on(c2_ccw, p2[2])
        if o1a and o1b:
            ccw = not o2a
        elif o1a:
            ccw = True
        elif o1b:
            ccw = False
        elif o2a:
            ccw = False
        elif o2b:
            ccw = True
        else:
            def ang(u, v):
                return math.acos(max(-1.0, min(1.0, (u[0] * v[0] + u[1] * v[1]) / (r * r))))
            ccw = ang(c1_ccw, c2_ccw) > ang(c1_cw, c2_cw)
    t1 = tangent(p1[0], p1[1], r, ccw)
    t2 = tangent(p2[0], p2[1], r, not ccw)
    theta = turn(t1, t2, ccw)
    d1 = math.sqrt(p1[0] ** 2 + p1[1] ** 2 - r * r)
    d2 = math.sqrt(p2[0] ** 2 + p2[1] ** 2 - r * r)
    around = r * theta
    slope = (p2[2] - p1[2]) / (d1 + around + d2)
    z1 = p1[2] + slope * d1
    z2 = p1[2] + slope * (d1 + around)
    if abs(z1) > 0.5 * length and abs(z2) > 0.5 * length:
        return None
    arc = around * math.sqrt(1 + slope * slope)
    return (np.array([t1[0], t1[1], z1]), np.array([t2[0], t2[1], z2]), arc, mandatory)


class Reference:
    """Exact-geodesic path lengths on OpenSim's kinematics."""

    def __init__(self, model):
        self.wraps = {}
        for c in model.getComponentsList():
            if c.getConcreteClassName() == "WrapCylinder":
                w = osim.WrapCylinder.safeDownCast(c)
                self.wraps[w.getName()] = w

    def length(self, state, muscle):
        path = osim.GeometryPath.safeDownCast(muscle.getPath())
        pps = path.getPathPointSet()
        active = [pps.get(i).isActive(state) for i in range(pps.getSize())]
        nodes = []  # [position in ground, kind, wrap index, arc]
        for i in range(pps.getSize()):
            if active[i]:
                p = pps.get(i)
                g = p.getParentFrame().findStationLocationInGround(state, p.getLocation(state))
                nodes.append([vec(g), "point", i, 0.0])
        pws = path.getWrapSet()
        n = pws.getSize()
        self.names = [pws.get(i).get_wrap_object() for i in range(n)]
        self.nodes = nodes
        order = list(range(n))
        last = float("inf")
        for k in range(1 if n < 2 else 50):
            tried = [None] * n
            for slot in range(n):
                w = order[slot]
                nodes = [nd for nd in nodes if not (nd[1] != "point" and nd[2] == w)]
                ok = self.wrap_one(state, pws.get(w), w, active, nodes, tried, slot)
                self.nodes = nodes
                if not ok:
                    return self.total(nodes)
            total = self.total(nodes)
            self.nodes = nodes
            if abs(total - last) < 1e-12:
                break
            last = total
            if k == 0 and n > 1 and tried[0] is None and tried[1] == "inside":
                order = [1, 0]
                nodes = [nd for nd in nodes if not (nd[1] != "point" and nd[2] == 0)]
        return self.total(nodes)

    @staticmethod
    def total(nodes):
        out = 0.0
        for a, b in zip(nodes, nodes[1:]):
            if a[1] == "start" and b[1] == "end" and a[2] == b[2]:
                out += b[3]
            else:
                out += float(np.linalg.norm(b[0] - a[0]))
        return out

    def wrap_one(self, state, pw, w, active, nodes, tried, slot):
        wo = self.wraps[pw.get_wrap_object()]
        if not wo.get_active():
            return True
        npts = len(active)
        first = 0 if pw.getStartPoint() < 1 else pw.getStartPoint() - 1
        last = npts - 1 if pw.getEndPoint() < 1 else pw.getEndPoint() - 1
        jf = next((j for j in range(first, last + 1) if active[j]), None)
        jr = next((j for j in range(last, first - 1, -1) if active[j]), None)
        if jf is None or jr is None:
            return False
        start = next(i for i, nd in enumerate(nodes) if nd[1] == "point" and nd[2] == jf)
        end = next(i for i, nd in enumerate(nodes) if nd[1] == "point" and nd[2] == jr)
        x = wo.getFrame().getTransformInGround(state)
        r_gb, p_gb = rot(x), vec(x.p())
        r_gw = r_gb @ body_xyz([wo.get_xyz_body_rotation().get(i) for i in range(3)])
        p_gw = p_gb + r_gb @ vec(wo.get_translation())
        quad = quadrant(wo.get_quadrant())
        best, least = None, float("inf")
        for a in range(start, end):
            na, nb = nodes[a], nodes[a + 1]
            if na[1] != "point" and nb[1] != "point" and na[2] == nb[2]:
                continue
            res = wrap_cylinder(r_gw.T @ (na[0] - p_gw), r_gw.T @ (nb[0] - p_gw),
                                wo.get_radius(), wo.get_length(), quad)
            tried[slot] = res if res in (None, "inside") else "wrapped"
            if res is None or res == "inside":
                continue
            t1, t2, arc, mandatory = res
            g1, g2 = p_gw + r_gw @ t1, p_gw + r_gw @ t2
            if mandatory:
                best = (a, g1, g2, arc)
                break
            change = (np.linalg.norm(g1 - na[0]) + arc + np.linalg.norm(nb[0] - g2)
                      - np.linalg.norm(nb[0] - na[0]))
            if change < least:
                best, least = (a, g1, g2, arc), change
        if best is not None:
            a, g1, g2, arc = best
            nodes.insert(a + 1, [g1, "start", w, 0.0])
            nodes.insert(a + 2, [g2, "end", w, arc])
        return True


# ---------------------------------------------------------------------------

def current_path_length(state, muscle):
    """Length of OpenSim's final current path from fresh point locations."""
    path = osim.GeometryPath.safeDownCast(muscle.getPath())
    cp = path.getCurrentPath(state)
    pts = []
    for j in range(cp.getSize()):
        p = cp.get(j)
        x = p.getParentFrame().getTransformInGround(state)
        pts.append((p, rot(x) @ vec(p.getLocation(state)) + vec(x.p())))
    out, wraps = 0.0, 0
    for (a, pa), (b, pb) in zip(pts, pts[1:]):
        wa, wb = osim.PathWrapPoint.safeDownCast(a), osim.PathWrapPoint.safeDownCast(b)
        if wa is not None and wb is not None and a.getParentFrame().getName() == b.getParentFrame().getName():
            out += wb.getWrapLength(state)
            wraps += 1
        else:
            out += float(np.linalg.norm(pb - pa))
    return out, wraps


def has_moving_point(muscle):
    pps = osim.GeometryPath.safeDownCast(muscle.getPath()).getPathPointSet()
    return any(pps.get(i).getConcreteClassName() == "MovingPathPoint" for i in range(pps.getSize()))


def wrap_frame(state, wo):
    x = wo.getFrame().getTransformInGround(state)
    r_gb, p_gb = rot(x), vec(x.p())
    r_gw = r_gb @ body_xyz([wo.get_xyz_body_rotation().get(i) for i in range(3)])
    return r_gw, p_gb + r_gb @ vec(wo.get_translation())


def tangent_check(state, muscle, ref):
    """Compare the reference's tangent points with OpenSim's: the same wraps in the same
    order (the wrap decisions agree), and the largest distance between corresponding
    tangent points seen along the cylinder axis (both place them exactly there; only
    their heights differ)."""
    cp = osim.GeometryPath.safeDownCast(muscle.getPath()).getCurrentPath(state)
    theirs = []
    for j in range(cp.getSize()):
        p = cp.get(j)
        w = osim.PathWrapPoint.safeDownCast(p)
        if w is None:
            continue
        x = p.getParentFrame().getTransformInGround(state)
        theirs.append((w.getWrapObject().getName(), rot(x) @ vec(p.getLocation(state)) + vec(x.p())))
    ours = [(ref.names[nd[2]], nd[0]) for nd in ref.nodes if nd[1] != "point"]
    if [a for a, _ in theirs] != [a for a, _ in ours]:
        return False, None
    err = 0.0
    for (name, a), (_, b) in zip(theirs, ours):
        r_gw, p_gw = wrap_frame(state, ref.wraps[name])
        d = r_gw.T @ (a - b)
        err = max(err, math.hypot(d[0], d[1]))
    return True, err


def couplers_of(model):
    out = []
    cs = model.getConstraintSet()
    for i in range(cs.getSize()):
        c = osim.CoordinateCouplerConstraint.safeDownCast(cs.get(i))
        if c is not None:
            scale = osim.PropertyHelper.getValueDouble(c.getPropertyByName("scale_factor"))
            out.append((c.getIndependentCoordinateNames().get(0), c.getDependentCoordinateName(),
                        c.getFunction(), scale))
    return out


def set_pose(model, state, coords, couplers, values):
    full = dict(values)
    for ind, dep, f, scale in couplers:
        full[dep] = scale * f.calcValue(osim.Vector(1, full[ind]))
    for name, v in full.items():
        coords[name].setValue(state, v, False)
    model.realizePosition(state)
    return full


def set_speeds(model, state, coords, couplers, full, speeds):
    """Independent speeds as given, coupled ones by the chain rule; realize velocity."""
    u = dict(speeds)
    for ind, dep, f, scale in couplers:
        d1 = f.calcDerivative(osim.StdVectorInt([0]), osim.Vector(1, full[ind]))
        u[dep] = scale * d1 * u[ind]
    for name, v in u.items():
        coords[name].setSpeedValue(state, v)
    model.realizeVelocity(state)


def sample(label, path, rng):
    model = osim.Model(path)
    state = model.initSystem()
    cset = model.getCoordinateSet()
    coords = {cset.get(i).getName(): cset.get(i) for i in range(cset.getSize())}
    couplers = couplers_of(model)
    dependent = {dep for _, dep, _, _ in couplers}
    independent = [n for n in coords if n not in dependent]
    muscles = []
    for cls in MUSCLES:
        for c in model.getComponentsList():
            if c.getConcreteClassName() == cls:
                muscles.append(osim.Muscle.safeDownCast(c))
    ref = Reference(model)
    wrapped = [m for m in muscles if osim.GeometryPath.safeDownCast(m.getPath()).getWrapSet().getSize() > 0]
    moving = [m for m in muscles if has_moving_point(m)]
    poses = []
    for _ in range(N_POSES):
        values = {}
        for n in independent:
            c = coords[n]
            lo, hi = c.getRangeMin(), c.getRangeMax()
            if n.endswith("_tx") or n.endswith("_ty"):
                lo, hi = max(lo, -1.0), min(hi, 1.0)
            values[n] = rng.uniform(lo, hi)
        speeds = {n: rng.uniform(-2.0, 2.0) for n in independent}
        full = set_pose(model, state, coords, couplers, values)
        set_speeds(model, state, coords, couplers, full, speeds)
        entry = {"q": values, "u": speeds, "coupled": {d: full[d] for d in dependent},
                 "muscles": {}}
        for m in muscles:
            rec = {
                "length": m.getLength(state),
                "speed": m.getLengtheningSpeed(state),
                "moment_arms": {n: m.computeMomentArm(state, coords[n]) for n in independent},
            }
            entry["muscles"][m.getName()] = rec
        for m in wrapped:
            rec = entry["muscles"][m.getName()]
            rec["current_path_length"], rec["wraps_active"] = current_path_length(state, m)
            rec["geodesic_length"] = ref.length(state, m)
            rec["same_wraps"], rec["tangent_xy_error"] = tangent_check(state, m, ref)
        # Central differences of the reference, and of OpenSim's own length for paths
        # with moving points, one coordinate at a time.
        for n in independent:
            lengths, own = {}, {}
            for sgn in (1, -1):
                v = dict(values)
                v[n] += sgn * FD_STEP
                set_pose(model, state, coords, couplers, v)
                lengths[sgn] = {m.getName(): ref.length(state, m) for m in wrapped}
                own[sgn] = {m.getName(): m.getLength(state) for m in moving}
            for m in wrapped:
                rec = entry["muscles"][m.getName()]
                rec.setdefault("geodesic_moment_arms", {})[n] = -(
                    lengths[1][m.getName()] - lengths[-1][m.getName()]) / (2 * FD_STEP)
            for m in moving:
                rec = entry["muscles"][m.getName()]
                rec.setdefault("fd_moment_arms", {})[n] = -(
                    own[1][m.getName()] - own[-1][m.getName()]) / (2 * FD_STEP)
        set_pose(model, state, coords, couplers, values)
        poses.append(entry)
    return {
        "model": label,
        "source": os.path.relpath(path, REPO),
        "opensim_version": osim.__version__,
        "seed": SEED,
        "fd_step": FD_STEP,
        "independent_coordinates": independent,
        "notes": "length: Muscle.getLength; speed: Muscle.getLengtheningSpeed at speeds u; moment_arms: Muscle.computeMomentArm about each "
        "independent coordinate; geodesic_*: exact shortest path over the wrap cylinders on "
        "OpenSim's kinematics (see make_path_fixtures.py), moment arms by central "
        "differences; current_path_length: OpenSim's final current path from fresh "
        "locations; wraps_active: wraps on OpenSim's current path; fd_moment_arms: central "
        "differences of getLength (muscles with moving points); same_wraps, "
        "tangent_xy_error: the reference's wraps and tangent points against OpenSim's.",
        "poses": poses,
    }


def main():
    osim.Logger.setLevelString("error")
    rng = random.Random(SEED)
    models = [(label, os.path.join(SHARED, label + ".osim"))
              for label in ("2D_gait", "squatToStand_3dof9musc")]
    # Synthetic: moving and conditional points on rotated offset frames, a wrap range,
    # +x / -x / all quadrants on cylinders at 3-D angles, two wraps on one path.
    models.append(("verification", os.path.join(OUT, "paths_verification.osim")))
    for label, path in models:
        data = sample(label, path, rng)
        out = os.path.join(OUT, "paths_" + label + ".json")
        with open(out, "w") as fh:
            json.dump(data, fh, indent=1)
        print(f"{label}: {len(data['poses'])} poses -> {os.path.relpath(out, REPO)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
