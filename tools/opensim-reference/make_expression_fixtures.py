#!/usr/bin/env python3
"""Record how OpenSim 4.6 (its Lepton parser) reads and evaluates formulas, as a fixture
for upright's own expression reader.

Usage (from the repository root, OpenSim 4.6 from PyPI in .venv-ref):

    .venv-ref/bin/python tools/opensim-reference/make_expression_fixtures.py

Each accepted formula becomes an ExpressionBasedCoordinateForce on the one coordinate of
a pendulum, evaluated with calcExpressionForce at a few (q, qdot); each rejected one is
put alone in a model whose initSystem must fail, and Lepton's message is kept. Output:
crates/upright-model/tests/fixtures/expressions.json (non-finite values as the strings
"nan", "inf", "-inf").

Formulas whose constant part is NaN (such as sqrt(-1)) are left out: Lepton's optimizer
never finishes on them.
"""

import json
import math
import os
import sys

import opensim as osim

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.normpath(os.path.join(HERE, "..", ".."))
OUT = os.path.join(REPO, "crates", "upright-model", "tests", "fixtures", "expressions.json")

POINTS = [(0.3, -0.7), (0.75, 1.3), (0.05, 0.0), (0.5, 2.2), (-0.4, -1.6), (0.0, 0.9)]

ACCEPTED = [
    # Precedence, associativity, unary minus.
    "1+2*3", "(1+2)*3", "2^3^2", "(2^3)^2", "-2^2", "-q^2", "2^-1*4", "2*-q", "q*-2^2",
    "q--qdot", "--q", "q+-qdot", "8/4/2", "8-4-2", "q-qdot-1", "q/qdot/2", "2^-q^2",
    "-(2+q)*2", "-q*qdot", "-q/qdot", "q^-qdot", "exp(-q)^2", "-exp(q)", "q^2^-1",
    # Numbers and whitespace.
    ".5*q", "3.*q", "3.e2*q", "1.5E+3*q", "2e-3*qdot", "0.25e1", " q  * 2 ", "q d o t",
    "1 e-1*q",
    # Every function.
    "sqrt(q+1)", "exp(q)", "log(q+1)", "sin(q)", "cos(qdot)", "sec(q)", "csc(q+1)",
    "tan(q)", "cot(q+1)", "asin(q/2)", "acos(q/2)", "atan(qdot)", "sinh(qdot)",
    "cosh(qdot)", "tanh(qdot)", "erf(qdot)", "erfc(qdot)", "step(q)", "step(qdot)",
    "step(-q)", "delta(qdot)", "delta(q)", "square(qdot)", "cube(qdot)", "recip(qdot+2)",
    "abs(qdot)", "min(q,qdot)", "max(q,qdot)", "min(qdot,q)", "max(-q,qdot*0)",
    # Powers.
    "q^2", "qdot^3", "qdot^-2", "q^0.5", "qdot^1.5", "q^qdot", "qdot^q", "(-2)^3",
    "2^qdot", "0^0", "q^0", "(q-1)^2.5", "qdot^-1",
    # Subexpressions.
    "a*q; a=2", "a*q; a=b; b=3", "a*q; a=2*q", "q;", "k*exp(s*(q-t)) - c*qdot; k=0.5; s=4; t=0.2; c=0.1",
    # Passive joint moments as written in models.
    "-0.35*exp(6.5*(q-0.6)) + 0.25*exp(-7.2*(q+0.5)) - 0.8*qdot",
    "-2500*q*(1 + 40*square(q)) - 30*qdot*(1 + erf(20*q))",
    "-150*(q-0.05) - max(-5, min(5, 12*qdot)) + 0.2*recip(2+q) - sqrt(1+square(qdot))",
    "1/qdot",
]

REJECTED = [
    "+q", "foo(q)", "EXP(q)", "atan2(q,qdot)", "floor(q)", "log10(q)", "q*", "(q", "q)",
    "2q", "1.2.3", "min(1)", "min(1,2,3)", "exp(1,2)", "sin()", "", "; a=2", "q; a",
    "q^^2", "q,qdot", "()", "q(2)",
]


def pendulum():
    m = osim.Model()
    b = osim.Body("b", 1.0, osim.Vec3(0), osim.Inertia(1, 1, 1))
    m.addBody(b)
    j = osim.PinJoint("pin", m.getGround(), b)
    j.updCoordinate().setName("theta")
    m.addJoint(j)
    return m


def encode(v):
    if math.isnan(v):
        return "nan"
    if math.isinf(v):
        return "inf" if v > 0 else "-inf"
    return v


def main():
    osim.Logger.setLevelString("error")
    m = pendulum()
    forces = []
    for i, e in enumerate(ACCEPTED):
        f = osim.ExpressionBasedCoordinateForce("theta", e)
        f.setName(f"f{i}")
        m.addForce(f)
        forces.append(f)
    s = m.initSystem()
    c = m.getCoordinateSet().get("theta")
    values = {e: [] for e in ACCEPTED}
    for q, qd in POINTS:
        c.setValue(s, q)
        c.setSpeedValue(s, qd)
        m.realizeVelocity(s)
        for e, f in zip(ACCEPTED, forces):
            values[e].append(encode(f.calcExpressionForce(s)))
    rejected = []
    for e in REJECTED:
        r = pendulum()
        r.addForce(osim.ExpressionBasedCoordinateForce("theta", e))
        try:
            r.initSystem()
        except Exception as ex:  # Lepton's parse error surfaces from initSystem
            msg = str(ex)
            rejected.append({"expression": e, "lepton": msg[msg.find("Parse error"):] or msg})
            continue
        raise SystemExit(f"OpenSim accepted {e!r}")
    data = {
        "opensim_version": osim.__version__,
        "notes": "accepted: ExpressionBasedCoordinateForce.calcExpressionForce at points "
        "(q, qdot); rejected: formulas whose initSystem fails, with Lepton's message.",
        "points": POINTS,
        "accepted": [{"expression": e, "values": values[e]} for e in ACCEPTED],
        "rejected": rejected,
    }
    with open(OUT, "w") as fh:
        json.dump(data, fh, indent=1)
    print(f"{len(ACCEPTED)} accepted, {len(rejected)} rejected -> {os.path.relpath(OUT, REPO)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
