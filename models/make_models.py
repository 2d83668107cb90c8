#!/usr/bin/env python3
"""Write upright's own sit-to-stand models from the shared 2D_gait.osim.

Usage (from the repository root, with OpenSim 4.6 from PyPI in .venv-ref):

    .venv-ref/bin/python models/make_models.py

Writes models/sts_healthy_planar.osim, sts_amputee_left.osim and sts_amputee_right.osim.
Segment geometry, masses and inertias come from ../shared/models/2D_gait.osim; the
derivation, assumptions and sources are in models/README.md. OpenSim is used only to
place the seat (the sitting pose's pelvis height) and to check that each file loads.
"""

import math
import os
import xml.etree.ElementTree as ET

HERE = os.path.dirname(os.path.abspath(__file__))
SHARED = os.path.normpath(os.path.join(HERE, "..", "..", "shared", "models"))
SOURCE = os.path.join(SHARED, "2D_gait.osim")

# Contact parameters (2D_gait.osim, also upright's REFERENCE.md).
CONTACT = dict(
    stiffness=3067776.0,
    dissipation=2.0,
    static_friction=0.8,
    dynamic_friction=0.8,
    viscous_friction=0.5,
    transition_velocity=0.2,
    constant_contact_force=1e-5,
    hertz_smoothing=300.0,
    hunt_crossley_smoothing=50.0,
)
# Foot spheres on the calcaneus frame, heel (1) to toe tip (6): (x, lowest point y, radius) m.
# See README.md ("Foot contact") for the reasoning; measured with `upright equilibrium`.
FOOT_X = [0.02 + i * 0.038 for i in range(6)]  # heel (x = 0.02) to toe tip (0.21)
# Lowest point of 2D_gait's heel sphere (centre y 0.0104, radius 0.035): the heel's sole.
HEEL_SOLE_Y = 0.010435842527310599 - 0.035
HEEL_DROP = 0.010  # m: heel contact (1) below the forefoot contact (5), shod foot
ARCH_RISE = 0.004  # m: midfoot spheres 2-4 above the heel-forefoot line (foot arch)
FOOT_RADII = [0.030, 0.025, 0.025, 0.025, 0.025, 0.025]
# Angle of the heel-forefoot line in the calcaneus frame (rises towards the toes).
SOLE_ANGLE = math.atan(HEEL_DROP / (FOOT_X[4] - FOOT_X[0]))
FOOT_SPHERES = [
    (
        x,
        HEEL_SOLE_Y + math.tan(SOLE_ANGLE) * (x - FOOT_X[0]) + (ARCH_RISE if i in (1, 2, 3) else 0.0),
        FOOT_RADII[i],
    )
    for i, x in enumerate(FOOT_X)
]
SEAT_SPHERE_RADIUS = 0.05
# Ischial tuberosities in the pelvis frame (m): posterior-inferior of the hip centres.
SEAT_SPHERES = [("1", (-0.12, -0.10, 0.06)), ("2", (-0.12, -0.10, -0.06))]
# Sitting pose of the seed (rad): hip 60 deg and knee 85 deg flexion, lumbar 35 deg flexion,
# pelvis tilted 20 deg posteriorly (the seated pelvis height then matches the seed's
# 0.63 m and the seat is 0.46 m high), feet flat.
SIT = dict(hip=math.radians(60.0), knee=-math.radians(85.0), lumbar=-math.radians(35.0), tilt=math.radians(20.0))
ACTUATOR_LIMIT = 300.0  # N*m, |control| bound with optimal_force 1
SPRING_K = 400.0  # N*m/rad
SPRING_B = 0.5  # N*m*s/rad

# Joint ranges of motion (deg), the hard limits of data/normative/README.md ("Recommended
# plausibility ranges"), each cited in models/README.md ("Ranges of motion"). The coordinates
# not listed keep 2D_gait's ranges (pelvis translations; the prosthetic ankle, whose range
# is the prosthesis's, not a joint's).
RANGES_DEG = {
    "lumbar": (-72.0, 29.0),  # Troke et al. 2001/2005, youngest adults' mean flexion/extension
    "pelvis_tilt": (-45.0, 30.0),  # seated +20.8 deg + a few deg posterior; anterior <= trunk lean (ours)
    "hip_flexion": (-15.0, 125.0),  # Merck Manual: flexion 0-125, extension 0-15 deg
    "knee_angle": (-130.0, 10.0),  # Merck Manual flexion 130; hypermobility above 10 (Beighton)
    "ankle_angle": (-50.0, 30.0),  # Merck plantarflexion 50; Jung dorsiflexion sample max 31 deg
}
# Passive joint moments of ligaments and other non-muscle tissue (N*m, q in rad):
# tau = k1 exp(k2 (q - th2)) + k3 exp(k4 (q - th1)), Anderson's (1999) table G.2 as used by
# Falisse et al. (2019, J R Soc Interface 16:20190402). (k1, k2, k3, k4), (th1, th2).
PASSIVE = {
    "hip_flexion": ((-2.44, 5.05, 1.51, -21.88), (-0.6981, 1.81)),
    "knee_angle": ((-6.09, 33.94, 11.03, -11.33), (-2.4, 0.13)),
    "ankle_angle": ((-2.03, 38.11, 0.18, -12.12), (-0.74, 0.52)),
    "lumbar": ((-0.35, 30.72, 0.25, -20.36), (-0.5235987755982988, 0.17)),
}

# Transtibial amputation (see README.md for the reasoning and sources).
RESIDUAL_LENGTH = 0.16  # m below the knee centre
RESIDUAL_MASS_FRACTION = 0.5
SOCKET_MASS, SOCKET_DEPTH = 0.6, 0.14  # kg, m below the knee (lumped at the distal residuum)
PYLON_MASS, PYLON_TOP, PYLON_BOTTOM = 0.4, 0.20, 0.40  # kg, m below the knee
FOOT_MASS = 0.75  # kg, prosthetic foot with shoe


def fmt(*v):
    return " ".join(repr(float(x)) for x in v)


def numbers(node, tag):
    return [float(t) for t in node.find(tag).text.split()]


def read_source():
    root = ET.parse(SOURCE).getroot().find("Model")
    bodies = {}
    for b in root.find("BodySet/objects"):
        bodies[b.get("name")] = dict(
            mass=float(b.find("mass").text),
            com=numbers(b, "mass_center"),
            inertia=numbers(b, "inertia"),
        )
    joints = []
    for j in root.find("JointSet/objects"):
        frames = {}
        for f in j.find("frames"):
            frames[f.get("name")] = dict(
                parent=f.find("socket_parent").text.split("/")[-1],
                translation=numbers(f, "translation"),
                orientation=numbers(f, "orientation"),
            )
        coords = []
        cs = j.find("coordinates")
        if cs is not None:
            for c in cs:
                coords.append(dict(name=c.get("name"), range=numbers(c, "range")))
        p = frames[j.find("socket_parent_frame").text]
        c = frames[j.find("socket_child_frame").text]
        joints.append(dict(kind=j.tag, name=j.get("name"), parent=p, child=c, coords=coords))
    return bodies, joints


def body_xml(name, b):
    return (
        f'\t\t\t\t<Body name="{name}">\n'
        f"\t\t\t\t\t<mass>{b['mass']!r}</mass>\n"
        f"\t\t\t\t\t<mass_center>{fmt(*b['com'])}</mass_center>\n"
        f"\t\t\t\t\t<inertia>{fmt(*b['inertia'])}</inertia>\n"
        f"\t\t\t\t</Body>\n"
    )


def frame_xml(name, parent, translation, orientation=(0, 0, 0)):
    where = "/ground" if parent == "ground" else f"/bodyset/{parent}"
    return (
        f'\t\t\t\t\t\t<PhysicalOffsetFrame name="{name}">\n'
        f"\t\t\t\t\t\t\t<socket_parent>{where}</socket_parent>\n"
        f"\t\t\t\t\t\t\t<translation>{fmt(*translation)}</translation>\n"
        f"\t\t\t\t\t\t\t<orientation>{fmt(*orientation)}</orientation>\n"
        f"\t\t\t\t\t\t</PhysicalOffsetFrame>\n"
    )


def coordinate_range(name, source_range, amputated):
    """The cited range (rad) of a coordinate, or the source's when none is cited."""
    if amputated and name == f"ankle_angle_{amputated}":
        return source_range
    key = name[:-2] if name[-2:] in ("_l", "_r") else name
    if key not in RANGES_DEG:
        return source_range
    return [math.radians(v) for v in RANGES_DEG[key]]


def joint_xml(j, defaults, amputated=None):
    pname = j["parent"]["parent"] + "_offset"
    cname = j["child"]["parent"] + "_offset"
    out = f'\t\t\t\t<{j["kind"]} name="{j["name"]}">\n'
    out += f"\t\t\t\t\t<socket_parent_frame>{pname}</socket_parent_frame>\n"
    out += f"\t\t\t\t\t<socket_child_frame>{cname}</socket_child_frame>\n"
    if j["coords"]:
        out += "\t\t\t\t\t<coordinates>\n"
        for c in j["coords"]:
            out += f'\t\t\t\t\t\t<Coordinate name="{c["name"]}">\n'
            out += f"\t\t\t\t\t\t\t<default_value>{defaults.get(c['name'], 0.0)!r}</default_value>\n"
            out += f"\t\t\t\t\t\t\t<range>{fmt(*coordinate_range(c['name'], c['range'], amputated))}</range>\n"
            out += "\t\t\t\t\t\t\t<clamped>false</clamped>\n\t\t\t\t\t\t\t<locked>false</locked>\n"
            out += "\t\t\t\t\t\t</Coordinate>\n"
        out += "\t\t\t\t\t</coordinates>\n"
    out += "\t\t\t\t\t<frames>\n"
    out += frame_xml(pname, j["parent"]["parent"], j["parent"]["translation"], j["parent"]["orientation"])
    out += frame_xml(cname, j["child"]["parent"], j["child"]["translation"], j["child"]["orientation"])
    out += "\t\t\t\t\t</frames>\n"
    out += f'\t\t\t\t</{j["kind"]}>\n'
    return out


def sphere_xml(name, frame, loc, radius):
    return (
        f'\t\t\t\t<ContactSphere name="{name}">\n'
        f"\t\t\t\t\t<socket_frame>/bodyset/{frame}</socket_frame>\n"
        f"\t\t\t\t\t<location>{fmt(*loc)}</location>\n"
        f"\t\t\t\t\t<orientation>0 0 0</orientation>\n"
        f"\t\t\t\t\t<radius>{radius!r}</radius>\n"
        f"\t\t\t\t</ContactSphere>\n"
    )


def half_space_xml(name, height):
    return (
        f'\t\t\t\t<ContactHalfSpace name="{name}">\n'
        f"\t\t\t\t\t<socket_frame>/ground</socket_frame>\n"
        f"\t\t\t\t\t<location>0 {height!r} 0</location>\n"
        f"\t\t\t\t\t<orientation>0 0 -1.5707963267948966</orientation>\n"
        f"\t\t\t\t</ContactHalfSpace>\n"
    )


def contact_xml(sphere, half_space):
    out = f'\t\t\t\t<SmoothSphereHalfSpaceForce name="contact_{sphere}">\n'
    out += f"\t\t\t\t\t<socket_sphere>/contactgeometryset/{sphere}</socket_sphere>\n"
    out += f"\t\t\t\t\t<socket_half_space>/contactgeometryset/{half_space}</socket_half_space>\n"
    for k, v in CONTACT.items():
        out += f"\t\t\t\t\t<{k}>{v!r}</{k}>\n"
    out += "\t\t\t\t</SmoothSphereHalfSpaceForce>\n"
    return out


def actuator_xml(coord):
    return (
        f'\t\t\t\t<CoordinateActuator name="{coord}_act">\n'
        f"\t\t\t\t\t<min_control>{-ACTUATOR_LIMIT!r}</min_control>\n"
        f"\t\t\t\t\t<max_control>{ACTUATOR_LIMIT!r}</max_control>\n"
        f"\t\t\t\t\t<coordinate>{coord}</coordinate>\n"
        f"\t\t\t\t\t<optimal_force>1</optimal_force>\n"
        f"\t\t\t\t</CoordinateActuator>\n"
    )


def spring_xml(coord):
    return (
        f'\t\t\t\t<SpringGeneralizedForce name="prosthetic_{coord}">\n'
        f"\t\t\t\t\t<coordinate>{coord}</coordinate>\n"
        f"\t\t\t\t\t<stiffness>{SPRING_K!r}</stiffness>\n"
        f"\t\t\t\t\t<rest_length>0</rest_length>\n"
        f"\t\t\t\t\t<viscosity>{SPRING_B!r}</viscosity>\n"
        f"\t\t\t\t</SpringGeneralizedForce>\n"
    )


def passive_xml(coord):
    key = coord[:-2] if coord[-2:] in ("_l", "_r") else coord
    (k1, k2, k3, k4), (th1, th2) = PASSIVE[key]
    expression = f"{k1!r}*exp({k2!r}*(q-{th2!r})) + {k3!r}*exp({k4!r}*(q-({th1!r})))"
    return (
        f'\t\t\t\t<ExpressionBasedCoordinateForce name="passive_{coord}">\n'
        f"\t\t\t\t\t<coordinate>{coord}</coordinate>\n"
        f"\t\t\t\t\t<expression>{expression}</expression>\n"
        f"\t\t\t\t</ExpressionBasedCoordinateForce>\n"
    )


def foot_spheres():
    """Six spheres on the calcaneus frame, heel to toe tip: [(centre, radius)]."""
    out = []
    for x, bottom, radius in FOOT_SPHERES:
        out.append(((x, bottom + radius, 0.0), radius))
    return out


def foot_complex(bodies, side):
    """Mass, centre of mass (calcn frame) and inertia about it of talus+calcn+toes."""
    # Offsets of talus and toes origins in the calcn frame (2D_gait: axes aligned).
    talus_in_calcn = (0.044572091911732101, 0.038339127654237401, 0.0072382810732195598 * (1 if side == "l" else -1))
    toes_in_calcn = (0.16340967877419901, -0.00182784875586352, -0.00098703832816630292 * (1 if side == "l" else -1))
    parts = []
    for name, off in ((f"talus_{side}", talus_in_calcn), (f"calcn_{side}", (0, 0, 0)), (f"toes_{side}", toes_in_calcn)):
        b = bodies[name]
        parts.append((b["mass"], [off[k] + b["com"][k] for k in range(3)], b["inertia"]))
    m = sum(p[0] for p in parts)
    c = [sum(p[0] * p[1][k] for p in parts) / m for k in range(3)]
    inertia = [0.0] * 6
    for mass, com, ii in parts:
        d = [com[k] - c[k] for k in range(3)]
        inertia[0] += ii[0] + mass * (d[1] ** 2 + d[2] ** 2)
        inertia[1] += ii[1] + mass * (d[0] ** 2 + d[2] ** 2)
        inertia[2] += ii[2] + mass * (d[0] ** 2 + d[1] ** 2)
        inertia[3] += ii[3] - mass * d[0] * d[1]
        inertia[4] += ii[4] - mass * d[0] * d[2]
        inertia[5] += ii[5] - mass * d[1] * d[2]
    return m, c, inertia, talus_in_calcn


def amputate(bodies, joints, side):
    """Replace the shank and foot of `side` by residual tibia, socket-pylon and prosthetic foot."""
    tib = bodies[f"tibia_{side}"]
    shank_length = 0.41569482537490499
    ratio = RESIDUAL_MASS_FRACTION * (RESIDUAL_LENGTH / shank_length) ** 2
    residual = dict(
        mass=tib["mass"] * RESIDUAL_MASS_FRACTION,
        com=[0.0, -0.45 * RESIDUAL_LENGTH, 0.0],
        inertia=[tib["inertia"][0] * ratio, tib["inertia"][1] * RESIDUAL_MASS_FRACTION, tib["inertia"][2] * ratio, 0, 0, 0],
    )
    m_sp = SOCKET_MASS + PYLON_MASS
    y_p = -(PYLON_TOP + PYLON_BOTTOM) / 2
    y_c = (SOCKET_MASS * -SOCKET_DEPTH + PYLON_MASS * y_p) / m_sp
    lp = PYLON_BOTTOM - PYLON_TOP
    i_t = (
        SOCKET_MASS * (0.10 ** 2) / 12
        + SOCKET_MASS * (-SOCKET_DEPTH - y_c) ** 2
        + PYLON_MASS * lp ** 2 / 12
        + PYLON_MASS * (y_p - y_c) ** 2
    )
    i_l = SOCKET_MASS * 0.05 ** 2 / 2 + PYLON_MASS * 0.015 ** 2 / 2
    socket = dict(mass=m_sp, com=[0.0, y_c, 0.0], inertia=[i_t, i_l, i_t, 0, 0, 0])
    m_f, c_f, i_f, talus_in_calcn = foot_complex(bodies, side)
    scale = FOOT_MASS / m_f
    foot = dict(mass=FOOT_MASS, com=c_f, inertia=[v * scale for v in i_f])
    for name in (f"tibia_{side}", f"talus_{side}", f"calcn_{side}", f"toes_{side}"):
        del bodies[name]
    bodies[f"residual_tibia_{side}"] = residual
    bodies[f"socket_pylon_{side}"] = socket
    bodies[f"prosthetic_foot_{side}"] = foot
    out = []
    for j in joints:
        if j["name"] in (f"subtalar_{side}", f"mtp_{side}"):
            continue
        if j["name"] == f"knee_{side}":
            j = dict(j, child=dict(j["child"], parent=f"residual_tibia_{side}"))
            out.append(j)
            out.append(
                dict(
                    kind="WeldJoint",
                    name=f"socket_{side}",
                    parent=dict(parent=f"residual_tibia_{side}", translation=[0, 0, 0], orientation=[0, 0, 0]),
                    child=dict(parent=f"socket_pylon_{side}", translation=[0, 0, 0], orientation=[0, 0, 0]),
                    coords=[],
                )
            )
            continue
        if j["name"] == f"ankle_{side}":
            j = dict(
                j,
                parent=dict(j["parent"], parent=f"socket_pylon_{side}"),
                child=dict(parent=f"prosthetic_foot_{side}", translation=list(talus_in_calcn), orientation=[0, 0, 0]),
            )
        out.append(j)
    return bodies, out


def build(name, amputated, seat_height, defaults):
    bodies, joints = read_source()
    if amputated:
        bodies, joints = amputate(bodies, joints, amputated)
    intact = {"l": "r", "r": "l"}.get(amputated)
    text = '<?xml version="1.0" encoding="UTF-8" ?>\n<OpenSimDocument Version="40000">\n'
    text += f'\t<Model name="{name}">\n'
    text += "\t\t<credits>upright: derived from OpenSim's 2D_gait.osim (example2DWalking) by models/make_models.py; see models/README.md.</credits>\n"
    text += "\t\t<gravity>0 -9.80665 0</gravity>\n"
    text += '\t\t<Ground name="ground" />\n'
    text += '\t\t<BodySet name="bodyset">\n\t\t\t<objects>\n'
    for bname, b in bodies.items():
        text += body_xml(bname, b)
    text += "\t\t\t</objects>\n\t\t\t<groups />\n\t\t</BodySet>\n"
    text += '\t\t<JointSet name="jointset">\n\t\t\t<objects>\n'
    for j in joints:
        text += joint_xml(j, defaults, amputated)
    text += "\t\t\t</objects>\n\t\t\t<groups />\n\t\t</JointSet>\n"
    # Forces.
    text += '\t\t<ForceSet name="forceset">\n\t\t\t<objects>\n'
    driven = ["lumbar", "hip_flexion_l", "hip_flexion_r", "knee_angle_l", "knee_angle_r", "ankle_angle_l", "ankle_angle_r"]
    for c in driven:
        if amputated and c == f"ankle_angle_{amputated}":
            continue
        text += actuator_xml(c)
    if amputated:
        text += spring_xml(f"ankle_angle_{amputated}")
    for c in driven:
        if amputated and c == f"ankle_angle_{amputated}":
            continue
        text += passive_xml(c)
    spheres = []
    for side in ("l", "r"):
        if amputated is None:
            label, frame = ("LF" if side == "l" else "RF"), f"calcn_{side}"
        elif side == amputated:
            label, frame = "PF", f"prosthetic_foot_{side}"
        else:
            label, frame = "IF", f"calcn_{side}"
        for i, (loc, radius) in enumerate(foot_spheres()):
            spheres.append((f"{label}{i + 1}", frame, loc, radius, "floor"))
    seat_label = "S" if amputated else "B"
    for k, loc in SEAT_SPHERES:
        spheres.append((f"{seat_label}{k}", "pelvis", loc, SEAT_SPHERE_RADIUS, "seat"))
    for s in spheres:
        text += contact_xml(s[0], s[4])
    text += "\t\t\t</objects>\n\t\t\t<groups />\n\t\t</ForceSet>\n"
    text += '\t\t<ContactGeometrySet name="contactgeometryset">\n\t\t\t<objects>\n'
    for s in spheres:
        text += sphere_xml(s[0], s[1], s[2], s[3])
    text += half_space_xml("floor", 0.0)
    text += half_space_xml("seat", seat_height)
    text += "\t\t\t</objects>\n\t\t\t<groups />\n\t\t</ContactGeometrySet>\n"
    text += "\t</Model>\n</OpenSimDocument>\n"
    return text


def sitting_pose():
    # Feet flat: the heel-forefoot line of the sole horizontal.
    ankle = -(SIT["tilt"] + SIT["hip"] + SIT["knee"]) - SOLE_ANGLE
    pose = {"pelvis_tilt": SIT["tilt"], "lumbar": SIT["lumbar"]}
    for s in ("l", "r"):
        pose[f"hip_flexion_{s}"] = SIT["hip"]
        pose[f"knee_angle_{s}"] = SIT["knee"]
        pose[f"ankle_angle_{s}"] = ankle
    return pose


def place_seat(path):
    """pelvis_ty with the feet resting on the floor, and the seat height under the pelvis
    spheres, in the sitting pose (pelvis_ty = 0 first, then shifted)."""
    import opensim as osim

    osim.Logger.setLevelString("error")
    model = osim.Model(path)
    state = model.initSystem()
    pose = sitting_pose()
    for c in model.getCoordinateSet():
        c.setValue(state, pose.get(c.getName(), 0.0), False)
    model.realizePosition(state)

    def bottom(name):
        g = osim.ContactSphere.safeDownCast(model.getContactGeometrySet().get(name))
        p = g.getFrame().findStationLocationInGround(state, g.get_location())
        return p.get(1) - g.getRadius()

    feet = min(bottom(g.getName()) for g in model.getContactGeometrySet() if g.getName()[:2] in ("LF", "RF", "IF", "PF"))
    seat = min(bottom(g.getName()) for g in model.getContactGeometrySet() if g.getName()[0] in ("B", "S"))
    return -feet, seat - feet


def check(path):
    import opensim as osim

    osim.Logger.setLevelString("error")
    model = osim.Model(path)
    state = model.initSystem()
    print(f"{os.path.basename(path)}: loads in OpenSim {osim.__version__}; "
          f"mass {model.getTotalMass(state):.4f} kg, {model.getNumCoordinates()} coordinates, "
          f"{model.getForceSet().getSize()} forces")


def main():
    out = {
        "sts_healthy_planar": None,
        "sts_amputee_left": "l",
        "sts_amputee_right": "r",
    }
    # Seat height from the healthy model (all three share segment and foot geometry).
    tmp = os.path.join(HERE, "sts_healthy_planar.osim")
    with open(tmp, "w") as fh:
        fh.write(build("sts_healthy_planar", None, 0.5, sitting_pose()))
    pelvis_ty, seat = place_seat(tmp)
    defaults = dict(sitting_pose(), pelvis_ty=pelvis_ty)
    print(f"sitting pose: pelvis_ty {pelvis_ty:.4f} m, seat height {seat:.4f} m")
    for name, side in out.items():
        path = os.path.join(HERE, name + ".osim")
        with open(path, "w") as fh:
            fh.write(build(name, side, round(seat, 4), defaults))
        check(path)


if __name__ == "__main__":
    main()
