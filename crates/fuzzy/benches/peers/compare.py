"""Evaluate the slip controllers with our exact defuzzifiers (`manip fuzzy --json`), with
pyfuzzylite (sampled, at several resolutions) and with scikit-fuzzy (sampled universe), on a
grid of points, and report the differences. Also: pyfuzzylite loads our .fll files, exports them
again, and our loader reads the export back with identical outputs.
"""
import argparse
import json
import subprocess
import sys
import tempfile
import os

import numpy as np
import fuzzylite as fl
import skfuzzy as fuzz
from skfuzzy import control as ctrl

RULES = [[4, 4, 4, 3, 2], [4, 4, 3, 2, 1], [4, 3, 2, 1, 0], [3, 2, 1, 0, 0], [2, 1, 0, 0, 0]]
NAMES = ["LN", "N", "Z", "P", "LP"]
RANGES = {"slip-ball": ((0.0, 4.0), (28.0, 31.0)), "slip-cube": ((0.0, 5.0), (29.0, 31.0))}


def ours(manip, controller, f, x, defuzz):
    cmd = [manip, "fuzzy", "--controller", controller, "--input", f"force={f!r}",
           "--input", f"x={x!r}", "--json"]
    if defuzz:
        cmd += ["--defuzzifier", defuzz]
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    return json.loads(out)["outputs"]["dx"]


def five(lo, hi):
    """(kind, peak, span) of the five sets, appendix C.11."""
    r = hi - lo
    return [("L", lo, r / 4)] + [("I", lo + i * r / 4, r / 2) for i in (1, 2, 3)] + [("R", hi, r / 4)]


def sk_mf(universe, kind, p, s):
    if kind == "L":
        return fuzz.trimf(universe, [p, p, p + s])
    if kind == "R":
        return fuzz.trimf(universe, [p - s, p, p])
    return fuzz.trimf(universe, [p - s / 2, p, p + s / 2])


def sk_system(name, n_out, method):
    (fr, xr) = RANGES[name]
    force = ctrl.Antecedent(np.linspace(fr[0], fr[1], 401), "force")
    x = ctrl.Antecedent(np.linspace(xr[0], xr[1], 401), "x")
    dx = ctrl.Consequent(np.linspace(-1.0, 1.0, n_out), "dx", defuzzify_method=method)
    for var, (lo, hi) in ((force, fr), (x, xr), (dx, (-1.0, 1.0))):
        for lab, (kind, p, s) in zip(NAMES, five(lo, hi)):
            var[lab] = sk_mf(var.universe, kind, p, s)
    rules = [ctrl.Rule(force[NAMES[i]] & x[NAMES[j]], dx[NAMES[RULES[i][j]]])
             for j in range(5) for i in range(5)]
    return ctrl.ControlSystemSimulation(ctrl.ControlSystem(rules))


def sk_eval(sim, f, x):
    sim.input["force"] = f
    sim.input["x"] = x
    sim.compute()
    return float(sim.output["dx"])


FL_DEF = {"centroid": fl.Centroid, "bisector": fl.Bisector, "mom": fl.MeanOfMaximum}


def fl_engine(path, defuzz, resolution):
    e = fl.FllImporter().from_file(path)
    e.output_variable("dx").defuzzifier = FL_DEF[defuzz](resolution)
    return e


def fl_eval(e, f, x):
    e.input_variable("force").value = f
    e.input_variable("x").value = x
    e.process()
    return float(np.atleast_1d(e.output_variable("dx").value)[0])


def stats(a, b):
    d = np.abs(np.asarray(a) - np.asarray(b))
    return float(d.max()), float(d.mean())


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--manip", required=True)
    ap.add_argument("--controllers", required=True)
    ap.add_argument("--quick", action="store_true")
    a = ap.parse_args()
    n = 5 if a.quick else 9
    rows = []
    worst_required = 0.0
    for name in ("slip-ball", "slip-cube"):
        path = os.path.join(a.controllers, name + ".fll")
        (fr, xr) = RANGES[name]
        # steps of range/8 hit every peak and foot of the sets (range/4 multiples) and the
        # half-way points
        pts = [(fr[0] + (fr[1] - fr[0]) * i / (n - 1), xr[0] + (xr[1] - xr[0]) * j / (n - 1))
               for i in range(n) for j in range(n)]
        # and points off that lattice, where clip levels are not multiples of 1/8 and the
        # peers' samples miss the set's corners
        rng = np.random.default_rng(6)
        pts += [(float(rng.uniform(*fr)), float(rng.uniform(*xr))) for _ in range(2 * n * n // 3)]
        for defuzz in ("centroid", "bisector", "mom"):
            mine = [ours(a.manip, name, f, x, defuzz) for f, x in pts]
            for res in (100, 1000, 10000):
                e = fl_engine(path, defuzz, res)
                theirs = [fl_eval(e, f, x) for f, x in pts]
                mx, mean = stats(mine, theirs)
                # midpoint sampling with step h = 2/res: the abscissa error is at most h/2 for
                # the maxima, and the centroid/bisector error is bounded by a few h.
                rows.append((name, defuzz, f"pyfuzzylite res={res}", mx, mean, 2.0 / res))
            for npts in (201, 2001):
                method = {"centroid": "centroid", "bisector": "bisector", "mom": "mom"}[defuzz]
                sim = sk_system(name, npts, method)
                theirs = [sk_eval(sim, f, x) for f, x in pts]
                mx, mean = stats(mine, theirs)
                rows.append((name, defuzz, f"scikit-fuzzy {npts} samples", mx, mean, 2.0 / (npts - 1)))
        # round trip through pyfuzzylite: load ours, export, load the export here
        e = fl.FllImporter().from_file(path)
        with tempfile.NamedTemporaryFile("w", suffix=".fll", delete=False) as t:
            t.write(fl.FllExporter().to_string(e))
            exported = t.name
        a_out = [ours(a.manip, name, f, x, "centroid") for f, x in pts]
        b_out = [ours(a.manip, exported, f, x, "centroid") for f, x in pts]
        mx, mean = stats(a_out, b_out)
        rows.append((name, "centroid", "ours on pyfuzzylite's export", mx, mean, 0.0))
        worst_required = max(worst_required, mx)
        os.unlink(exported)
    print(f"{'controller':<10} {'defuzzifier':<9} {'peer':<30} {'max|diff|':>10} {'mean|diff|':>10} {'peer step':>9}")
    for r in rows:
        print(f"{r[0]:<10} {r[1]:<9} {r[2]:<30} {r[3]:10.2e} {r[4]:10.2e} {r[5]:9.1e}")
    # the check: at the finest sampling every peer is within its sampling step of us
    bad = [r for r in rows if r[5] > 0 and r[5] <= 2e-3 and r[3] > 1.01 * r[5]]
    if worst_required != 0.0 or bad:
        print("DISAGREEMENT", bad, worst_required)
        sys.exit(1)
    print("agreement: every peer at its finest sampling is within one sampling step of the exact values;"
          " pyfuzzylite's export reloads with identical outputs")


if __name__ == "__main__":
    main()
