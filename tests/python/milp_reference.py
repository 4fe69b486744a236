"""Independent reference for the MILP allocation methods of thesis section 2.3.3.

Builds the thesis' own formulation -- x = [u, z, y, w] (eq. 2.15), cost f (eq. 2.16), bounds
(eq. 2.17) and the stacked rows A1..A8, b1..b8 of eqs. 2.20, 2.26, 2.29 and 2.32 (MILP2: b5 of
eq. 2.33; MILP3: p_upper/p_lower of eq. 2.19) -- and solves it with HiGHS through
``scipy.optimize.milp``. Nothing here uses the Rust code.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy.optimize import Bounds, LinearConstraint, linprog, milp

ROOT = Path(__file__).resolve().parents[2]

#: Feasibility tolerance when deciding the flags of a given thrust vector.
FLAG_TOLERANCE = 1e-7


def ref24_matrix() -> np.ndarray:
    """B of the reference layout (eqs. 2.2-2.3: column = [d; r x d]) from layouts/ref24.json."""
    layout = json.loads((ROOT / "layouts" / "ref24.json").read_text())
    columns = []
    for thruster in layout["thrusters"]:
        r = np.array(thruster["position"], dtype=float)
        d = np.array(thruster["direction"], dtype=float)
        columns.append(np.concatenate([d, np.cross(r, d)]))
    return np.array(columns).T


@dataclass(frozen=True)
class MilpSettings:
    """Thruster and method parameters (thesis section 2.5.1 defaults)."""

    f_ctrl: float
    f_pwm: float
    u_max: float = 10.0
    t_mib: float = 0.015
    k1: float = 1.0
    k2: float = 0.01
    c_num_fraction: float = 0.01
    tol_force: float = 0.1
    tol_torque: float = 0.1

    @property
    def u_dead(self) -> float:
        """eq. 2.50."""
        return self.f_ctrl * self.t_mib * self.u_max

    @property
    def u_disc(self) -> float:
        """eq. 2.53 with n_disc = f_pwm / f_ctrl an integer (eq. 2.52)."""
        return self.u_max / round(self.f_pwm / self.f_ctrl)

    @property
    def c_num(self) -> float:
        """eq. 2.23: a fraction of u_disc, below u_dead."""
        return min(self.c_num_fraction * self.u_disc, 0.5 * self.u_dead)

    def dead_zone_weight(self, n: int) -> float:
        """Weight of w in f (eq. 2.16). The thesis' n u_dead is meant to make a flagged dead-zone
        thrust "never the optimal option", which it is not on small layouts (on line2 it ties with
        counter-thrust); adding the largest cost an assignment without flags can have,
        n (k1 u_max + k2), makes every flagged assignment strictly worse than every other one."""
        return n * self.u_dead + n * (self.k1 * self.u_max + self.k2)


def wrench_tolerances(method: str, t: np.ndarray, s: MilpSettings):
    """p_upper, p_lower of eq. 2.19. MILP3 tolerates rows smaller in magnitude by tol."""
    zeros = np.zeros_like(t)
    if method != "milp_tol":
        return zeros, zeros
    tol = np.array([s.tol_force] * 3 + [s.tol_torque] * 3)
    p_upper = np.where(t < 0, np.minimum(tol, -t), 0.0)
    p_lower = np.where(t >= 0, np.minimum(tol, t), 0.0)
    return p_upper, p_lower


def thesis_formulation(method: str, b: np.ndarray, t: np.ndarray, s: MilpSettings, available=None):
    """(f, A, b_rhs, lb, ub, integrality) of eqs. 2.15-2.33 for A x <= b_rhs; thrusters with
    ``available[i] == False`` get the upper bound 0."""
    m, n = b.shape
    big_m = s.u_max + s.c_num  # eq. 2.24 with equality
    eye, zero = np.eye(n), np.zeros((n, n))
    p_upper, p_lower = wrench_tolerances(method, t, s)
    a1 = np.hstack([b, np.zeros((m, 3 * n))])  # eq. 2.20
    a4 = np.hstack([eye, big_m * eye, zero, zero])  # eq. 2.26
    a6 = np.hstack([-eye, zero, big_m * eye, zero])  # eq. 2.29
    a8 = np.hstack([zero, eye, eye, -2.0 * eye])  # eq. 2.32
    ones = np.ones(n)
    b5 = s.u_disc * ones if method == "milp_band" else 0.0 * ones  # eq. 2.33 / 2.29
    blocks = [
        (a1, t + p_upper),
        (-a1, -t + p_lower),
        (-a4, -s.u_dead * ones),
        (a4, (s.u_dead + s.u_max) * ones),
        (-a6, b5),
        (a6, s.u_max * ones),
        (-a8, 0.0 * ones),
        (a8, ones),
    ]
    a = np.vstack([blk for blk, _ in blocks])
    rhs = np.concatenate([r for _, r in blocks])
    weight = s.dead_zone_weight(n)
    f = np.concatenate([s.k1 * ones, 0.0 * ones, s.k2 * ones, weight * ones])  # eq. 2.16
    lb = np.zeros(4 * n)  # eq. 2.17
    u_upper = s.u_max * ones if available is None else np.where(available, s.u_max, 0.0)
    ub = np.concatenate([u_upper, ones, ones, ones])
    integrality = np.concatenate([np.zeros(n), np.ones(3 * n)])
    return f, a, rhs, lb, ub, integrality


def highs_optimum(
    method: str,
    b: np.ndarray,
    t: np.ndarray,
    s: MilpSettings,
    available=None,
    time_limit: float | None = None,
) -> float | None:
    """Optimal f^T x of the thesis formulation (HiGHS, MIP gap 1e-10); None if infeasible.
    RuntimeError when HiGHS ends without a proof (e.g. at `time_limit` seconds, if given)."""
    f, a, rhs, lb, ub, integrality = thesis_formulation(method, b, t, s, available)
    limit = {} if time_limit is None else {"time_limit": time_limit}
    result = milp(
        f,
        constraints=LinearConstraint(a, -np.inf, rhs),
        bounds=Bounds(lb, ub),
        integrality=integrality,
        options={"mip_rel_gap": 1e-10, "presolve": True, **limit},
    )
    if result.status == 2:
        return None
    if result.status != 0:
        raise RuntimeError(f"HiGHS: {result.message} for T = {t}")
    n = b.shape[1]
    if objective_of(method, result.x[:n], s) is None:
        # HiGHS' default integrality/feasibility tolerance (1e-6) lets a flag of 2.5e-7 open a
        # thrust of M * 2.5e-7 = 2.5e-6 N outside its pieces (seen on ref24_uniform1 case 1680:
        # 4.670 instead of 4.693): re-solve with the flags held to 1e-10.
        return _highs_tight(f, a, rhs, lb, ub, integrality, limit)
    return float(result.fun)


def _highs_tight(f, a, rhs, lb, ub, integrality, limit: dict) -> float | None:
    """The same MILP through highspy with mip_feasibility_tolerance 1e-10."""
    import highspy

    options = {"mip_feasibility_tolerance": 1e-10, **limit}
    highs = run_highs(f, a, rhs, lb, ub, integrality, options)
    status = highs.getModelStatus()
    if status == highspy.HighsModelStatus.kInfeasible:
        return None
    if status != highspy.HighsModelStatus.kOptimal:
        raise RuntimeError(f"HiGHS: {highs.modelStatusToString(status)}")
    return float(highs.getInfo().objective_function_value)


def run_highs(f, a, rhs, lb, ub, integrality, options: dict):
    """Solves `min f^T x, a x <= rhs, lb <= x <= ub` (x_j integer where integrality[j]) with
    highspy (MIP gap 1e-10 and `options`); returns the solved `highspy.Highs`."""
    import highspy
    import scipy.sparse as sparse

    highs = highspy.Highs()
    highs.setOptionValue("output_flag", False)
    highs.setOptionValue("mip_rel_gap", 1e-10)
    for name, value in options.items():
        highs.setOptionValue(name, value)
    lp = highspy.HighsLp()
    lp.num_col_, lp.num_row_ = len(f), a.shape[0]
    lp.col_cost_, lp.col_lower_, lp.col_upper_ = f, lb, ub
    lp.row_lower_ = np.full(a.shape[0], -highspy.kHighsInf)
    lp.row_upper_ = rhs
    csc = sparse.csc_matrix(a)
    lp.a_matrix_.format_ = highspy.MatrixFormat.kColwise
    lp.a_matrix_.start_, lp.a_matrix_.index_, lp.a_matrix_.value_ = csc.indptr, csc.indices, csc.data
    kinds = highspy.HighsVarType
    lp.integrality_ = [kinds.kInteger if v else kinds.kContinuous for v in integrality]
    highs.passModel(lp)
    highs.run()
    return highs


def flags_of(method: str, u: np.ndarray, s: MilpSettings):
    """Cheapest flags (z, y, w) consistent with thrusts u under eqs. 2.25, 2.28, 2.31, or None
    when some u_i fits no flag combination (the semi-continuous constraints are violated)."""
    band = s.u_disc if method == "milp_band" else 0.0
    tol = FLAG_TOLERANCE
    if np.any(u < -tol) or np.any(u > s.u_max + tol):
        return None
    y = (u > band + tol).astype(float)  # y = 0 whenever allowed: it is the cheaper choice
    z = (u < s.u_dead - tol).astype(float)
    dead_ok = u <= s.u_dead - s.c_num + tol  # z = 1 needs u <= u_dead - c_num
    active_ok = u >= s.c_num - tol  # y = 1 needs u >= c_num
    if np.any((z == 1) & ~dead_ok) or np.any((y == 1) & ~active_ok):
        return None
    return z, y, z * y


def objective_of(method: str, u: np.ndarray, s: MilpSettings) -> float | None:
    """f^T x (eq. 2.16) of x = [u, z, y, w] with the flags derived from u."""
    flags = flags_of(method, u, s)
    if flags is None:
        return None
    _, y, w = flags
    n = len(u)
    return float(s.k1 * u.sum() + s.k2 * y.sum() + s.dead_zone_weight(n) * w.sum())


def inside_envelope(b: np.ndarray, t: np.ndarray, u_max: float) -> bool:
    """LP feasibility of B u = T, 0 <= u <= u_max (the controllability envelope)."""
    n = b.shape[1]
    result = linprog(np.ones(n), A_eq=b, b_eq=t, bounds=[(0.0, u_max)] * n, method="highs")
    return result.status == 0


def support_directions(b: np.ndarray, u_max: float):
    """Directions c in {-1, 0, 1}^m and the support values max c^T B u over 0 <= u <= u_max: a
    wrench with c^T T above h(c) for some c is outside the envelope (cheap necessary test)."""
    m = b.shape[0]
    grid = np.array(np.meshgrid(*[[-1.0, 0.0, 1.0]] * m, indexing="ij")).reshape(m, -1).T
    directions = grid[np.any(grid != 0.0, axis=1)]
    support = u_max * np.maximum(directions @ b, 0.0).sum(axis=1)
    return directions, support


def scenario1_wrenches(b: np.ndarray, count: int, seed: int, u_max: float = 10.0) -> np.ndarray:
    """Scenario 1 (section 2.5.3): components uniform in [-40, 40], kept when the LP proves them
    inside the envelope (draws failing the support test skip the LP)."""
    rng = np.random.default_rng(seed)
    directions, support = support_directions(b, u_max)
    kept = []
    while len(kept) < count:
        t = rng.uniform(-40.0, 40.0, size=6)
        if np.all(directions @ t <= support + 1e-9) and inside_envelope(b, t, u_max):
            kept.append(t)
    return np.array(kept)
