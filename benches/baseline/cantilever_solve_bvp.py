#!/usr/bin/env python3
"""What a user would otherwise write: scipy's solve_bvp on the cantilever.

Planar elastica, SI units: L = 1 m, EI = 1 N m^2, clamped at s = 0 along x, a
dead tip force P = 5 N along -y at s = L (P L^2 / EI = 5). Unknowns along the
arc length s: position (x, y) (m), tangent angle theta (rad), bending moment
m (N m):

    x' = cos(theta), y' = sin(theta), theta' = m / EI, m' = P cos(theta)
    x(0) = y(0) = theta(0) = 0, m(L) = 0.

The reference tip is solve_ivp shooting at rtol = atol = 1e-13 (checked against
solve_bvp at tol 1e-10 on a fine mesh). For each tolerance, loosest first (5, 2 and 1
times each power of ten from 1e-1 to 1e-10), the script reports the tip error and the median solve time, and picks the loosest
tolerance whose tip error is below 1e-6 m: the time to compare spanrod with.

Not run by CI. Needs scipy (`pip install scipy`). Run:

    python3 benches/baseline/cantilever_solve_bvp.py [--json FILE]
"""

import argparse
import json
import time

import numpy as np
from scipy.integrate import solve_bvp, solve_ivp
from scipy.optimize import brentq

L, EI, P = 1.0, 1.0, 5.0
GOAL = 1e-6  # tip error, m


def rhs(s, u):
    x, y, th, m = u
    return np.vstack([np.cos(th), np.sin(th), m / EI, P * np.cos(th)])


def bc(ua, ub):
    return np.array([ua[0], ua[1], ua[2], ub[3]])


def shoot(m0):
    sol = solve_ivp(
        lambda s, u: rhs(s, u[:, None])[:, 0],
        (0.0, L),
        [0.0, 0.0, 0.0, m0],
        rtol=1e-13,
        atol=1e-13,
        method="DOP853",
    )
    return sol.y[:, -1]


def reference_tip():
    # m(0) = -P (horizontal reach at the tip) lies in [-P L, 0].
    m0 = brentq(lambda m0: shoot(m0)[3], -P * L, 0.0, xtol=1e-15, rtol=1e-15)
    tip = shoot(m0)
    return np.array([tip[0], tip[1]]), m0


def solve(tol, nodes=11):
    s = np.linspace(0.0, L, nodes)
    guess = np.zeros((4, nodes))
    guess[0] = s  # straight rod
    return solve_bvp(rhs, bc, s, guess, tol=tol, max_nodes=1_000_000)


def median_time(tol, reps):
    t = []
    for _ in range(reps):
        t0 = time.perf_counter()
        solve(tol)
        t.append(time.perf_counter() - t0)
    return float(np.median(t))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--json", help="write the results as JSON to this file")
    ap.add_argument("--reps", type=int, default=21)
    args = ap.parse_args()

    tip_ref, m0 = reference_tip()
    fine = solve(1e-10, nodes=201)
    check = np.hypot(*(fine.sol(L)[:2] - tip_ref))
    print(f"reference tip (m): x = {tip_ref[0]:.12f}, y = {tip_ref[1]:.12f}, m(0) = {m0:.12f} N m")
    print(f"solve_bvp at tol 1e-10 on 201 nodes differs by {check:.2e} m")
    rows = []
    chosen = None
    print(f"{'tol':>8} {'status':>6} {'nodes':>6} {'tip error m':>12} {'median s':>10}")
    # Loosest first, three tolerances a decade, so that the loosest one meeting
    # the goal is found to within a factor of 2.5.
    tols = [m * 10.0 ** -k for k in range(1, 11) for m in (5.0, 2.0, 1.0)]
    for tol in tols:
        r = solve(tol)
        err = float(np.hypot(*(r.sol(L)[:2] - tip_ref))) if r.success else float("nan")
        t = median_time(tol, args.reps)
        rows.append({"tol": tol, "success": bool(r.success), "nodes": int(r.x.size), "tip_error": err, "seconds": t})
        print(f"{tol:8.0e} {r.status:6d} {r.x.size:6d} {err:12.3e} {t:10.3e}")
        if chosen is None and r.success and err < GOAL:
            chosen = rows[-1]
    if chosen:
        print(f"loosest tolerance with tip error < {GOAL:g} m: tol = {chosen['tol']:g}, "
              f"{chosen['nodes']} nodes, {chosen['seconds']:.3e} s")
    else:
        print(f"no tolerance reached tip error < {GOAL:g} m")
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"reference_tip": tip_ref.tolist(), "runs": rows, "chosen": chosen}, f, indent=2)


if __name__ == "__main__":
    main()
