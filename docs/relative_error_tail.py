"""Evidence for the relative-error cells of scenarios 3 and 4 (Tables B.21, B.22, B.35, B.36):
they depend on how the sphere is sampled, beyond the 3-standard-error level.

A relative error averages |e_j| / |T_j| over components, so it is dominated by the components
close to 0. On a sphere each component is uniform on [-r, r] (Archimedes' hat-box theorem) for
uniform random directions (tmf), but not for the vertices of an icosahedron triangulation (the
thesis, section 2.5.5: "triangulation of a unit sphere based on icosahedron face
partitioning"), which are denser near the 12 corners and hold components exactly 0. This
computes the relative torque error of PI2 (u = 2 B^+ T, eq. 2.11, clipped and cut at u_dead;
pure numpy, no LPs) on scenario 4's torque sphere for independent uniform samples, nested
uniform samples up to 2,000,000, and the icosahedron subdivided k = 127 times (about 161,300
vertices, "over 160,000"), in tmf's definition (non-zero components only) and in the thesis'
(every component: 0/0 skipped, x/0 = Inf, which is where its tables' Inf come from). Usage
(seconds):

    .venv/bin/python docs/relative_error_tail.py [--column 1]
"""
import argparse
import itertools

import numpy as np

from qp_sign_constraints import B, F_CTRL, T_MIB, U_MAX

PINV2 = 2.0 * np.linalg.pinv(B)


def pi2_errors(t, u_dead):
    """|T - B u| per component for PI2 after clipping and the dead-zone cut, rows = wrenches."""
    u = np.clip(t @ PINV2.T, 0.0, U_MAX)
    u = np.where(u < u_dead, 0.0, u)
    return np.abs(t - u @ B.T)


def relative(t, e, rows):
    """tmf's definition: mean of |e_j| / |T_j| over non-zero commanded components, with the
    delta-method standard error of the pooled ratio [%]."""
    tj, ej = t[:, rows], e[:, rows]
    mask = tj != 0.0
    s = np.where(mask, ej / np.where(mask, np.abs(tj), 1.0), 0.0).sum(axis=1)
    c = mask.sum(axis=1)
    ratio = s.sum() / c.sum()
    se = np.sqrt(((s - ratio * c) ** 2).sum()) / c.sum()
    return 100 * ratio, 100 * se


def thesis_relative(t, e, rows):
    """The thesis' reading: |e_j| / |T_j| over all components, 0/0 skipped (NaN), x/0 = Inf."""
    with np.errstate(divide="ignore", invalid="ignore"):
        r = e[:, rows] / np.abs(t[:, rows])
    return 100 * np.nanmean(r)


def torque_sphere(n, rng):
    v = rng.normal(size=(n, 3))
    v = 10 * v / np.linalg.norm(v, axis=1, keepdims=True)
    return np.hstack([np.zeros((n, 3)), v])


def icosahedron_vertices(k):
    """Vertices of the k-fold subdivided icosahedron projected on the unit sphere."""
    phi = (1 + 5 ** 0.5) / 2
    corners = np.array([[-1, phi, 0], [1, phi, 0], [-1, -phi, 0], [1, -phi, 0],
                        [0, -1, phi], [0, 1, phi], [0, -1, -phi], [0, 1, -phi],
                        [phi, 0, -1], [phi, 0, 1], [-phi, 0, -1], [-phi, 0, 1]], float)
    faces = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4),
             (11, 10, 2), (10, 7, 6), (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8),
             (3, 8, 9), (4, 9, 5), (2, 4, 11), (6, 2, 10), (8, 6, 7), (9, 8, 1)]
    points = {}
    for a, b, c in faces:
        pa, pb, pc = corners[a], corners[b], corners[c]
        for i, j in itertools.product(range(k + 1), repeat=2):
            if i + j > k:
                continue
            p = pa + (pb - pa) * i / k + (pc - pa) * j / k
            p = p / np.linalg.norm(p)
            points[tuple(np.round(p, 12))] = p
    return np.array(list(points.values()))


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--column", type=int, default=1, help="f_ctrl index 0-3 (1 = 3.33 Hz)")
    args = parser.parse_args()
    u_dead = F_CTRL[args.column] * T_MIB * U_MAX
    torque = [3, 4, 5]
    print(f"PI2, scenario 4 (torque sphere 10 N m), f_ctrl = {F_CTRL[args.column]:.2f} Hz, "
          "relative torque error after the cut [%]\n")
    print("| sample | N | tmf's definition (delta-method SE) | thesis' definition |")
    print("|---|---:|---:|---:|")
    for seed in range(1, 6):
        t = torque_sphere(20000, np.random.default_rng(seed))
        e = pi2_errors(t, u_dead)
        r, se = relative(t, e, torque)
        print(f"| uniform, seed {seed} | 20000 | {r:.2f} ({se:.2f}) | {thesis_relative(t, e, torque):.2f} |")
    t = torque_sphere(2_000_000, np.random.default_rng(99))
    e = pi2_errors(t, u_dead)
    for n in (1000, 10000, 100000, 1_000_000, 2_000_000):
        r, se = relative(t[:n], e[:n], torque)
        print(f"| uniform, nested, seed 99 | {n} | {r:.2f} ({se:.2f}) | {thesis_relative(t[:n], e[:n], torque):.2f} |")
    v = icosahedron_vertices(127)
    t = np.hstack([np.zeros((len(v), 3)), 10 * v])
    e = pi2_errors(t, u_dead)
    r, se = relative(t, e, torque)
    zeros = int((t[:, torque] == 0.0).sum())
    print(f"| icosahedron, k = 127 ({zeros} zero components) | {len(v)} | {r:.2f} ({se:.2f}) | "
          f"{thesis_relative(t, e, torque):.2f} |")


if __name__ == "__main__":
    main()
