#!/usr/bin/env python3
"""The 3D baseline: scipy's solve_bvp on the full 3D Kirchhoff rod equations,
against `spanrod solve`, at equal accuracy (issue #25, item 1).

SI units throughout: m, N, N m, N m^2; times in seconds (s).

The equations, as a careful user writes them for solve_bvp. State along the
arc length s (13 unknowns): position r (m), a unit quaternion q = (w, x, y, z)
(body to inertial, the attitude of the director frame d1, d2, d3 with d3 the
tangent), the internal force n (N) and moment m (N m), both inertial:

    r' = d3,             d_i = R(q) e_i, R(q) the rotation of q / |q|
    q' = q (0, k) / 2 + c (1 - |q|^2) q,
         k = k0 + K^-1 R(q)^T m   (body curvature, K = diag(A, B, C))
    n' = -f,             m' = -d3 x n

q is not renormalised by hand: R(q) uses q / |q| (so the frame is a rotation
whatever |q| is), and the term c (1 - |q|^2) q (c = 1 / L) pulls |q| back to 1
(|q| = 1 is invariant, so the solution is unchanged). f is the weight and,
for the riser, Morison drag. The right-hand side is vectorised over the mesh;
the boundary conditions come with their Jacobian (clamped-free: r and q at the
clamp, n and m at the tip; the riser: PinnedRiser); the Jacobian of the
right-hand side is solve_bvp's own finite differences. The cold start, on 11
nodes: the stress-free shape (straight, or the stress-free arc; the riser's
straight chord), with n and m in equilibrium with the end loads and the
weight.

Each case: a tight reference (exact, or solve_bvp at tol 1e-10 from 401
nodes, at 1e-9 where 1e-10 needs more than 50000 nodes; checked against the
solve at ten times that tol and, clamped-free, by shooting from its clamp
state with solve_ivp DOP853 at rtol = atol = 1e-13); the loosest tol (1, 0.5,
0.2 times each decade 1 .. 1e-10, loosest first) whose position error (the
largest |r - r_ref| at the solver's own nodes, as for spanrod; the error of
its interpolant at 201 evenly spaced stations is printed beside it) is below
1e-6 of the rod length L; its wall time (median of --reps runs after one
warm-up). Then spanrod: for each scheme the coarsest
mesh (from MESHES) whose largest nodal position error meets the same goal, by
`spanrod solve SCENE --json FILE` on the scene of benches/baseline/scenes/
with `elements` and `scheme` replaced (a cold start: what `spanrod solve`
does, load path included); the fastest of those timed the same way, median of
--reps runs after one warm-up, two figures: the solve's own `seconds` from the
JSON (model to solution, the scene already read) and the whole process's wall
time (reading the scene, the solve, writing the JSON). The ratio is scipy over
the solve's `seconds`: each such solve is the first in its process (its code
and data not yet in cache), where scipy's are timed after a warm-up in this
one. Where the spanrod Python package is importable, each scheme's mesh is
also solved from this process as scipy is, `spanrod.solve(scene)` timed as
the median of --reps calls after one warm-up (the call's wall time: the
model built from the scene, the solve with its start strategy and load
path, the solution's arrays); the second ratio is scipy over that call.

Not run by CI. Needs numpy and scipy (and, for the in-process figures, the
package: `.ci/python` installs it in target/python-venv, then
`target/python-venv/bin/python -m pip install scipy`). Run from the
repository root after `cargo build --release`:

    python3 benches/baseline/run.py [--reps 11] [--json FILE] [--only NAME]
    target/python-venv/bin/python benches/baseline/run.py [...]
"""

import argparse
import json
import os
import re
import subprocess
import sys
import tempfile
import time

import numpy as np
from scipy.integrate import solve_bvp, solve_ivp

try:  # the package built from python/ (.ci/python leaves it in target/python-venv)
    import spanrod as spanrod_py
except ImportError:
    spanrod_py = None

GOAL = 1e-6  # position error over the rod length
HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))
BINARY = os.path.join(ROOT, "target", "release", "spanrod")
TOLS = [m * 10.0 ** -k for k in range(0, 11) for m in (1.0, 0.5, 0.2)]
MESHES = [1, 2, 3, 4, 5, 6, 8, 10, 12, 16, 20, 24, 32, 40, 48, 64, 80, 96, 128,
          160, 192, 256, 320, 384, 512, 640, 768, 1024, 1280, 1536, 2048, 2560,
          3072, 4096, 5120]
SCHEMES = ["hermite6", "hermite4", "midpoint"]
STATIONS = 201


# ---------------------------------------------------------------- the rod ---

def rotation(q):
    """R(q / |q|) for q of shape (4, m): shape (3, 3, m)."""
    w, x, y, z = q
    s = 2.0 / (w * w + x * x + y * y + z * z)
    return np.array([
        [1 - s * (y * y + z * z), s * (x * y - w * z), s * (x * z + w * y)],
        [s * (x * y + w * z), 1 - s * (x * x + z * z), s * (y * z - w * x)],
        [s * (x * z - w * y), s * (y * z + w * x), 1 - s * (x * x + y * y)],
    ])


def quat_of_matrix(rm):
    """A unit quaternion (w, x, y, z) of a rotation matrix (columns d1, d2, d3)."""
    t = np.trace(rm)
    w = 0.5 * np.sqrt(max(1.0 + t, 0.0))
    if w > 1e-3:
        return np.array([w, (rm[2, 1] - rm[1, 2]) / (4 * w),
                         (rm[0, 2] - rm[2, 0]) / (4 * w), (rm[1, 0] - rm[0, 1]) / (4 * w)])
    i = int(np.argmax(np.diag(rm)))
    j, k = (i + 1) % 3, (i + 2) % 3
    v = np.zeros(3)
    v[i] = 0.5 * np.sqrt(max(1.0 + rm[i, i] - rm[j, j] - rm[k, k], 0.0))
    v[j] = (rm[j, i] + rm[i, j]) / (4 * v[i])
    v[k] = (rm[k, i] + rm[i, k]) / (4 * v[i])
    w = (rm[k, j] - rm[j, k]) / (4 * v[i])
    return np.array([w, *v])


class Rod:
    """A clamped-free Kirchhoff rod: stiffnesses (A, B, C), stress-free body
    curvature k0, clamp position r0 and attitude q0, dead tip force F and
    moment M (inertial), a constant force per length `weight` (N/m, inertial)
    and, optionally, a force per length `drag(r, d3)` that depends on the
    state (both of shape (3, m))."""

    def __init__(self, length, stiffness, k0, r0, q0, force, moment, weight=(0, 0, 0),
                 drag=None):
        self.L = length
        self.K = np.asarray(stiffness, float)
        self.k0 = np.asarray(k0, float)
        self.r0 = np.asarray(r0, float)
        self.q0 = np.asarray(q0, float) / np.linalg.norm(q0)
        self.F = np.asarray(force, float)
        self.M = np.asarray(moment, float)
        self.c = 1.0 / length
        self.weight = np.asarray(weight, float)
        self.drag = drag
        ja, jb = np.zeros((13, 13)), np.zeros((13, 13))
        ja[0:7, 0:7] = np.eye(7)
        jb[7:13, 7:13] = np.eye(6)
        self._bc_jac = (ja, jb)

    def rhs(self, s, u):
        # Component by component: numpy's cross, einsum and array-of-arrays
        # constructors cost more than the arithmetic on meshes this small.
        w, x, y, z = u[3], u[4], u[5], u[6]
        n1, n2, n3 = u[7], u[8], u[9]
        m1, m2, m3 = u[10], u[11], u[12]
        qq = w * w + x * x + y * y + z * z
        h = 2.0 / qq
        xx, yy, zz = h * x * x, h * y * y, h * z * z
        xy, xz, yz = h * x * y, h * x * z, h * y * z
        wx, wy, wz = h * w * x, h * w * y, h * w * z
        # R(q / |q|): columns d1, d2, d3.
        r11, r12, r13 = 1 - yy - zz, xy - wz, xz + wy
        r21, r22, r23 = xy + wz, 1 - xx - zz, yz - wx
        r31, r32, r33 = xz - wy, yz + wx, 1 - xx - yy
        a, b, c = self.K
        k1 = self.k0[0] + (r11 * m1 + r21 * m2 + r31 * m3) / a
        k2 = self.k0[1] + (r12 * m1 + r22 * m2 + r32 * m3) / b
        k3 = self.k0[2] + (r13 * m1 + r23 * m2 + r33 * m3) / c
        g = self.c * (1.0 - qq)
        out = np.empty_like(u)
        out[0], out[1], out[2] = r13, r23, r33
        out[3] = 0.5 * (-x * k1 - y * k2 - z * k3) + g * w
        out[4] = 0.5 * (w * k1 + y * k3 - z * k2) + g * x
        out[5] = 0.5 * (w * k2 + z * k1 - x * k3) + g * y
        out[6] = 0.5 * (w * k3 + x * k2 - y * k1) + g * z
        out[7:10] = -self.weight[:, None]
        if self.drag is not None:
            out[7:10] -= self.drag(u[0:3], out[0:3])
        out[10] = -(r23 * n3 - r33 * n2)
        out[11] = -(r33 * n1 - r13 * n3)
        out[12] = -(r13 * n2 - r23 * n1)
        return out

    def bc(self, ua, ub):
        return np.concatenate([ua[0:3] - self.r0, ua[3:7] - self.q0,
                               ub[7:10] - self.F, ub[10:13] - self.M])

    def bc_jac(self, ua, ub):
        return self._bc_jac

    def cold_guess(self, s):
        """The stress-free shape (integrated from the clamp at rtol 1e-12: the
        straight rod, or the stress-free arc), n = F, m in equilibrium with F
        and M about each point of that shape."""
        def free(_s, u):
            q = u[3:7, None]
            rm = rotation(q)
            k = self.k0[:, None]
            w, x, y, z = q[:, 0]
            k1, k2, k3 = k[:, 0]
            dq = 0.5 * np.array([-x * k1 - y * k2 - z * k3, w * k1 + y * k3 - z * k2,
                                 w * k2 + z * k1 - x * k3, w * k3 + x * k2 - y * k1])
            return np.concatenate([rm[:, 2, 0], dq])
        shape = solve_ivp(free, (0, self.L), np.concatenate([self.r0, self.q0]),
                          t_eval=s, rtol=1e-12, atol=1e-12).y
        r = shape[0:3]
        # n(s) = F + w (L - s); m(s) = M + (r(L) - r(s)) x F
        #        + (int_s^L r dt - (L - s) r(s)) x w, the integral by trapezoids.
        rest = (self.L - s)[None, :]
        n = self.F[:, None] + self.weight[:, None] * rest
        seg = 0.5 * (r[:, 1:] + r[:, :-1]) * np.diff(s)[None, :]
        tail = np.concatenate([np.cumsum(seg[:, ::-1], axis=1)[:, ::-1], np.zeros((3, 1))], axis=1)
        w = np.repeat(self.weight[:, None], s.size, axis=1)
        f = np.repeat(self.F[:, None], s.size, axis=1)
        m = (self.M[:, None] + np.cross(r[:, -1:] - r, f, axis=0)
             + np.cross(tail - rest * r, w, axis=0))
        return np.vstack([shape, n, m])

    def solve(self, tol, guess_nodes=11, guess=None, max_nodes=200_000):
        s = np.linspace(0.0, self.L, guess_nodes)
        u = self.cold_guess(s) if guess is None else guess(s)
        return solve_bvp(self.rhs, self.bc, s, u, tol=tol, bc_tol=tol,
                         bc_jac=self.bc_jac, max_nodes=max_nodes)

    def shoot(self, u0, s):
        """Positions from the clamp state u0 by solve_ivp (DOP853, 1e-13)."""
        return solve_ivp(lambda t, u: self.rhs(t, u[:, None])[:, 0], (0, self.L), u0,
                         t_eval=s, method="DOP853", rtol=1e-13, atol=1e-13).y[0:3]


# ------------------------------------------------------------------ cases ---

def cantilever3d():
    rod = Rod(1.0, (1.0, 2.0, 0.8), (0, 0, 0), (0, 0, 0), (1, 0, 0, 0),
              (3.0, 2.0, -1.0), (0, 0, 0))
    return rod, None


def helix():
    # examples/helix.toml, rodcore::exact::helix: R = 5 m, th = 60 deg,
    # w3 = 0.05 1/m, A = B = 100, C = 80 N m^2, L = 40 m.
    big_r, th, w3, a, c, length = 5.0, np.radians(60.0), 0.05, 100.0, 80.0, 40.0
    om = np.sin(th) / big_r
    kappa = np.sin(th) ** 2 / big_r
    fz = c * om * w3 - a * om * om * np.cos(th)

    def frame(s):
        st, ct = np.sin(th), np.cos(th)
        sp, cp = np.sin(om * s), np.cos(om * s)
        t = np.array([-st * sp, st * cp, ct])
        nn = np.array([-cp, -sp, 0.0])
        return t, nn, np.cross(t, nn)

    t_l, _, b_l = frame(length)
    # The frame at the clamp, as in the scene: columns (-X, (0, -cos, sin), (0, sin, cos)).
    rm0 = np.array([[-1, 0, 0], [0, -np.cos(th), np.sin(th)], [0, np.sin(th), np.cos(th)]]).T
    q0 = quat_of_matrix(rm0)
    rod = Rod(length, (a, a, c), (0, 0, 0), (big_r, 0, 0), q0, (0, 0, fz),
              a * kappa * b_l + c * w3 * t_l)

    def exact(s):
        return np.array([big_r * np.cos(om * s), big_r * np.sin(om * s), s * np.cos(th)])
    return rod, exact


def bend45():
    radius, e = 100.0, 1e7
    a = e / 12.0
    rod = Rod(radius * np.pi / 4, (a, a, 705833.0), (0, 1 / radius, 0), (0, 0, 0),
              (0.5, 0.5, 0.5, 0.5), (0, 0, 600.0), (0, 0, 0))
    return rod, None


def curved():
    # A rod whose stress-free shape bends about both axes and twists, under
    # its weight: clamped at the origin with its tangent along +X
    # (d1 = Y, d2 = Z, d3 = X), free at the tip.
    rod = Rod(1.5, (1.0, 1.5, 0.8), (1.0, 0.5, 0.8), (0, 0, 0), (0.5, 0.5, 0.5, 0.5),
              (0, 0, 0), (0, 0, 0), weight=(0, 0, -1.0))
    return rod, None


class PinnedRiser(Rod):
    """Pinned at the bottom r0 (m(0) = 0), held laterally at the top with a
    vertical tension there (x(L), y(L) and n_z(L) given, m(L) = 0), free to
    roll: A = B and no distributed moment keep the torque m . d3 constant, so
    m(L) = 0 and m_x(0) = m_y(0) = 0 give m(0) = 0 while the tangent is not
    horizontal; the freed condition closes the roll instead (the gauge
    q_z(0) = 0, a rotation without a component about Z), and |q(0)| = 1 the
    quaternion's length."""

    def __init__(self, length, stiffness, r0, top_xy, tension, weight, drag):
        super().__init__(length, stiffness, (0, 0, 0), r0, (1, 0, 0, 0), (0, 0, tension),
                         (0, 0, 0), weight=weight, drag=drag)
        self.top_xy = np.asarray(top_xy, float)
        self.tension = tension

    def bc(self, ua, ub):
        q = ua[3:7]
        return np.array([ua[0] - self.r0[0], ua[1] - self.r0[1], ua[2] - self.r0[2],
                         ua[10], ua[11], q @ q - 1.0, q[3],
                         ub[0] - self.top_xy[0], ub[1] - self.top_xy[1], ub[9] - self.tension,
                         ub[10], ub[11], ub[12]])

    def bc_jac(self, ua, ub):
        ja, jb = np.zeros((13, 13)), np.zeros((13, 13))
        ja[0, 0] = ja[1, 1] = ja[2, 2] = ja[3, 10] = ja[4, 11] = 1.0
        ja[5, 3:7] = 2.0 * ua[3:7]
        ja[6, 6] = 1.0
        jb[7, 0] = jb[8, 1] = jb[9, 9] = jb[10, 10] = jb[11, 11] = jb[12, 12] = 1.0
        return ja, jb

    def cold_guess(self, s):
        """The straight chord from the bottom to the top's lateral position at
        the rod's length, the shortest rotation of e_z onto it, n in
        equilibrium with the top tension and the weight, no moment."""
        top = np.array([*self.top_xy, 0.0])
        lat = top[:2] - self.r0[:2]
        d = np.array([*lat, np.sqrt(self.L ** 2 - lat @ lat)]) / self.L
        r = self.r0[:, None] + d[:, None] * s[None, :]
        half = np.array([0.0, 0.0, 1.0]) + d
        half /= np.linalg.norm(half)
        q = np.concatenate([[half[2]], np.cross([0.0, 0.0, 1.0], half)])
        rest = (self.L - s)[None, :]
        n = self.F[:, None] + self.weight[:, None] * rest
        return np.vstack([r, np.repeat(q[:, None], s.size, axis=1), n, np.zeros((3, s.size))])

    def shoot(self, u0, s):
        return solve_ivp(lambda t, u: self.rhs(t, u[:, None])[:, 0], (0, self.L), u0,
                         t_eval=s, method="DOP853", rtol=1e-13, atol=1e-13).y[0:3]


def riser():
    rho, cd, dia, depth, us, um = 1025.0, 1.2, 0.5, 110.0, 1.0, 0.2
    k = 0.5 * rho * cd * dia

    def drag(r, d3):
        # Current along +X, linear in z from the mudline (z = -depth) to the
        # still water line (z = 0); the riser stays below the line.
        speed = um + (us - um) * (r[2] + depth) / depth
        un = -d3 * (speed * d3[0])[None, :]
        un[0] += speed
        return k * np.sqrt((un * un).sum(0))[None, :] * un

    rod = PinnedRiser(100.0, (1e5, 1e5, 8e4), (0.0, 0.0, -110.0), (0.0, 3.0), 1e5,
                      (0.0, 0.0, -500.0), drag)
    return rod, None


CASES = {
    "cantilever3d": (cantilever3d, "cantilever3d.toml",
                     "3D cantilever, A = 1, B = 2, C = 0.8 N m^2, L = 1 m, tip force (3, 2, -1) N"),
    "helix": (helix, "helix.toml",
              "force-loaded helix of spanrod verify (examples/helix.toml), L = 40 m"),
    "bend45": (bend45, "bend45.toml",
               "45-degree bend, R = 100 m, tip force 600 N out of plane"),
    "curved": (curved, "curved.toml",
               "3D intrinsic curvature (1, 0.5, 0.8) 1/m under weight 1 N/m, "
               "A = 1, B = 1.5, C = 0.8 N m^2, L = 1.5 m"),
    "riser": (riser, "riser.toml",
              "pinned-pinned riser, L = 100 m, top tension 1e5 N, top offset 3 m across "
              "a sheared current 1.0 -> 0.2 m/s"),
}


# ---------------------------------------------------------------- helpers ---

def median_seconds(fn, reps):
    fn()  # warm-up
    t = []
    for _ in range(reps):
        t0 = time.perf_counter()
        fn()
        t.append(time.perf_counter() - t0)
    return float(np.median(t))


def spanrod_run(template, scheme, elements, workdir):
    text = re.sub(r"(?m)^elements = .*$", f"elements = {elements}", template)
    text = re.sub(r"(?m)^scheme = .*$", f'scheme = "{scheme}"', text)
    scene = os.path.join(workdir, "scene.toml")
    out = os.path.join(workdir, "out.json")
    with open(scene, "w") as f:
        f.write(text)
    if os.path.exists(out):
        os.remove(out)
    t0 = time.perf_counter()
    p = subprocess.run([BINARY, "solve", scene, "--json", out], capture_output=True, text=True)
    wall = time.perf_counter() - t0
    if p.returncode != 0 or not os.path.exists(out):
        return p.stderr.strip(), wall
    with open(out) as f:
        return json.load(f), wall


def spanrod_in_process(template, scheme, elements, workdir, reps):
    """The same solve called from this Python process through the spanrod
    package, timed as scipy is (median of reps calls after one warm-up): the
    call's wall time (the model built from the scene, the solve, the
    solution's arrays) and the solve's own `seconds`. None without the
    package."""
    if spanrod_py is None:
        return None
    text = re.sub(r"(?m)^elements = .*$", f"elements = {elements}", template)
    text = re.sub(r"(?m)^scheme = .*$", f'scheme = "{scheme}"', text)
    scene_path = os.path.join(workdir, "in_process.toml")
    with open(scene_path, "w") as f:
        f.write(text)
    scene = spanrod_py.Scene.from_toml(scene_path)
    spanrod_py.solve(scene)  # warm-up
    calls, solves = [], []
    for _ in range(reps):
        t0 = time.perf_counter()
        sol = spanrod_py.solve(scene)
        calls.append(time.perf_counter() - t0)
        solves.append(sol.seconds)
    return {"call_seconds": float(np.median(calls)), "solve_seconds": float(np.median(solves))}


def nodal_error(result, ref):
    s = np.array([nd["s"] for nd in result["nodes"]])
    r = np.array([nd["r"] for nd in result["nodes"]]).T
    return float(np.max(np.linalg.norm(r - ref(s), axis=0)))


# ------------------------------------------------------------------- main ---

def run_case(name, reps, workdir):
    make, scene_file, label = CASES[name]
    rod, exact = make()
    goal = GOAL * rod.L
    stations = np.linspace(0.0, rod.L, STATIONS)
    print(f"\n== {name}: {label}; goal {goal:.3e} m (1e-6 of L = {rod.L:g} m)")

    # The reference: exact where there is one; else solve_bvp at tol 1e-10
    # from 401 nodes (at 1e-9 where 1e-10 needs more than 50000 nodes: the
    # collocation residual then stalls at rounding), checked against the
    # solve at ten times that tol and, for the clamped-free cases, by shooting.
    if exact is not None:
        ref, ref_kind = exact, "exact"
        # The equations as written reproduce it (a check of this script), at
        # tol 1e-10 from the scan's cold start on 11 nodes (from the straight
        # rod on 401 nodes the helix's solve does not converge).
        fine = rod.solve(1e-10, max_nodes=50_000)
        check = (float(np.max(np.linalg.norm(fine.sol(stations)[0:3] - ref(stations), axis=0)))
                 if fine.success else float("nan"))
        print(f"reference: exact; solve_bvp at tol 1e-10 from 11 nodes: status {fine.status}, "
              f"{fine.x.size} nodes, differs by {check:.2e} m")
        checks = {"solve_bvp_1e-10": check}
    else:
        for ref_tol in (1e-10, 1e-9):
            fine = rod.solve(ref_tol, guess_nodes=401, max_nodes=50_000)
            if fine.success:
                break
        else:
            raise SystemExit(f"{name}: the reference solve failed: {fine.message}")
        ref = lambda s, fine=fine: fine.sol(s)[0:3]
        ref_kind = f"solve_bvp tol {ref_tol:.0e}, {fine.x.size} nodes"
        looser = rod.solve(10 * ref_tol, guess_nodes=401, max_nodes=50_000)
        checks = {"looser_tol": float(np.max(np.linalg.norm(
            looser.sol(stations)[0:3] - ref(stations), axis=0)))}
        msg = f"at tol {10 * ref_tol:.0e} it differs by {checks['looser_tol']:.2e} m"
        if not isinstance(rod, PinnedRiser):  # shooting a tensioned riser is ill-conditioned
            shot = rod.shoot(fine.sol(0.0), stations)
            checks["shooting"] = float(np.max(np.linalg.norm(shot - ref(stations), axis=0)))
            msg += f"; shooting from its clamp state (DOP853, 1e-13): {checks['shooting']:.2e} m"
        print(f"reference: {ref_kind}; {msg}")
    check = checks
    tip = ref(np.array([rod.L]))[:, 0]
    print(f"reference tip (m): {tip[0]:.9f} {tip[1]:.9f} {tip[2]:.9f}")

    # scipy: the loosest tol that meets the goal.
    scan = []
    chosen = None
    for tol in TOLS:
        r = rod.solve(tol)
        # The error at the solver's own nodes, as for spanrod; beside it the
        # error of its interpolant at the stations.
        err = (float(np.max(np.linalg.norm(r.y[0:3] - ref(r.x), axis=0)))
               if r.success else float("nan"))
        err_st = (float(np.max(np.linalg.norm(r.sol(stations)[0:3] - ref(stations), axis=0)))
                  if r.success else float("nan"))
        scan.append({"tol": tol, "status": int(r.status), "nodes": int(r.x.size), "error": err,
                     "stations_error": err_st})
        print(f"  scipy tol {tol:7.1e}: status {r.status}, {r.x.size:5d} nodes, error {err:.3e} m "
              f"(at {STATIONS} stations {err_st:.3e} m)")
        if r.success and err < goal:
            chosen = dict(scan[-1])
            break
    if chosen is None:
        print("  scipy: no tol met the goal")
    else:
        chosen["seconds"] = median_seconds(lambda: rod.solve(chosen["tol"]), reps)
        print(f"  scipy: tol {chosen['tol']:.1e}, {chosen['nodes']} nodes, "
              f"median {chosen['seconds']:.3e} s")

    # spanrod: the coarsest mesh of each scheme that meets the goal.
    with open(os.path.join(HERE, "scenes", scene_file)) as f:
        template = f.read()
    per_scheme = []
    refused = []
    for scheme in SCHEMES:
        found = None
        for n in MESHES:
            res, _ = spanrod_run(template, scheme, n, workdir)
            if isinstance(res, str):
                if "does not implement" in res:
                    print(f"  spanrod {scheme}: refused: {res.splitlines()[-1]}")
                    refused.append(scheme)
                    break
                print(f"  spanrod {scheme} n = {n}: failed: {res.splitlines()[-1] if res else ''}")
                continue
            err = nodal_error(res, ref)
            if err < goal:
                found = {"scheme": scheme, "elements": n, "error": err,
                         "iterations": res["iterations"],
                         "iterations_all_starts": res["iterations_all_starts"],
                         "load_steps": res["load_steps"]}
                break
        if found is None:
            if scheme not in refused:
                print(f"  spanrod {scheme}: no mesh up to {MESHES[-1]} met the goal")
            continue
        secs, walls = [], []
        spanrod_run(template, scheme, found["elements"], workdir)  # warm-up
        for _ in range(reps):
            res, wall = spanrod_run(template, scheme, found["elements"], workdir)
            secs.append(res["seconds"])
            walls.append(wall)
        found["seconds"] = float(np.median(secs))
        found["process_seconds"] = float(np.median(walls))
        found["in_process"] = spanrod_in_process(template, scheme, found["elements"], workdir,
                                                 reps)
        per_scheme.append(found)
        inp = found["in_process"]
        inp_text = (f", in-process call {inp['call_seconds']:.3e} s (solve {inp['solve_seconds']:.3e} s)"
                    if inp else "")
        print(f"  spanrod {scheme}: n = {found['elements']}, error {found['error']:.3e} m, "
              f"{found['iterations']} iterations ({found['iterations_all_starts']} all starts), "
              f"{found['load_steps']} load steps, solve {found['seconds']:.3e} s, "
              f"process {found['process_seconds']:.3e} s{inp_text}")
    best = min(per_scheme, key=lambda r: r["seconds"]) if per_scheme else None
    ratio = chosen["seconds"] / best["seconds"] if chosen and best else None
    timed = [r for r in per_scheme if r["in_process"]]
    best_in_process = min(timed, key=lambda r: r["in_process"]["call_seconds"]) if timed else None
    ratio_in_process = (chosen["seconds"] / best_in_process["in_process"]["call_seconds"]
                        if chosen and best_in_process else None)
    return {"case": name, "label": label, "length": rod.L, "goal": goal,
            "reference": ref_kind, "reference_check": check, "reference_tip": tip.tolist(),
            "scipy_scan": scan, "scipy": chosen, "spanrod": per_scheme, "refused": refused,
            "fastest": best,
            "ratio": ratio, "fastest_in_process": best_in_process,
            "ratio_in_process": ratio_in_process}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--reps", type=int, default=11)
    ap.add_argument("--json", help="write the results as JSON to this file")
    ap.add_argument("--only", choices=sorted(CASES), action="append")
    args = ap.parse_args()
    if not os.path.exists(BINARY):
        sys.exit(f"{BINARY} not found: run `cargo build --release` first")
    names = args.only or list(CASES)
    import scipy
    versions = {"python": sys.version.split()[0], "numpy": np.__version__,
                "scipy": scipy.__version__,
                "spanrod_package": "imported" if spanrod_py else "absent"}
    print("versions: " + ", ".join(f"{k} {v}" for k, v in versions.items()))
    with tempfile.TemporaryDirectory() as workdir:
        results = [run_case(n, args.reps, workdir) for n in names]
    print("\n| case | goal (m) | reference | scipy tol | scipy nodes | scipy error (m) | scipy (s) "
          "| spanrod scheme, n | spanrod error (m) | iterations | spanrod solve (s) "
          "| spanrod process (s) | scipy / spanrod |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for r in results:
        sp, b = r["scipy"], r["fastest"]
        scipy_cols = (f"{sp['tol']:.0e} | {sp['nodes']} | {sp['error']:.2e} | {sp['seconds']:.3e}"
                      if sp else "– | – | – | –")
        span_cols = (f"{b['scheme']}, {b['elements']} | {b['error']:.2e} | {b['iterations']} "
                     f"| {b['seconds']:.3e} | {b['process_seconds']:.3e}" if b else "– | – | – | – | –")
        ratio = f"{r['ratio']:.2f}" if r["ratio"] else "–"
        print(f"| {r['case']} | {r['goal']:.2e} | {r['reference']} | {scipy_cols} | {span_cols} | {ratio} |")
    ratios = [r["ratio"] for r in results if r["ratio"]]
    if ratios:
        print(f"\ngeometric mean of scipy / spanrod over {len(ratios)} cases: "
              f"{float(np.exp(np.mean(np.log(ratios)))):.2f}")
    if any(r["fastest_in_process"] for r in results):
        print("\nIn one process, both sides timed alike (median of the calls after one warm-up):\n")
        print("| case | scipy (s) | spanrod scheme, n | spanrod call (s) | its solve's seconds (s) "
              "| scipy / spanrod call |")
        print("|---|---|---|---|---|---|")
        for r in results:
            sp, b = r["scipy"], r["fastest_in_process"]
            if not (sp and b):
                print(f"| {r['case']} | – | – | – | – | – |")
                continue
            inp = b["in_process"]
            print(f"| {r['case']} | {sp['seconds']:.3e} | {b['scheme']}, {b['elements']} "
                  f"| {inp['call_seconds']:.3e} | {inp['solve_seconds']:.3e} "
                  f"| {r['ratio_in_process']:.2f} |")
        ratios = [r["ratio_in_process"] for r in results if r["ratio_in_process"]]
        print(f"\ngeometric mean of scipy / spanrod call over {len(ratios)} cases: "
              f"{float(np.exp(np.mean(np.log(ratios)))):.2f}")
    else:
        print("\n(the spanrod Python package is not importable here: no in-process figures)")
    if args.json:
        with open(args.json, "w") as f:
            json.dump([dict(r, versions=versions) for r in results], f, indent=2)


if __name__ == "__main__":
    main()
