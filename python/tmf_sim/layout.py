"""Thruster layouts in Python: the body-frame mapping matrix ``B`` of a layout JSON file.

This is an independent re-implementation (numpy) of what the Rust crate does in ``config.rs``
and ``geometry.rs``, used by the plants to turn per-thruster impulses into body wrenches:

- a thruster is a position ``r`` plus a unit force direction ``f`` (or azimuth/elevation, eq. 2.1)
  giving the column ``[f, r x f]`` (eqs. 2.2-2.3), or a raw 6-D ``column``;
- ``frame`` maps geometry-frame wrenches to the body frame with ``(Ad_B^G)^T`` (eq. 2.4),
  ``[[R, 0], [-R p^, R]]`` with ``R = R_G^B`` and ``p = p_B^G``;
- ``center_of_mass`` moves the torque reference point to the centre of mass (``tau - c x F``).

The FMU ships its layout in ``resources/``; :func:`load_layout` also resolves built-in names
against the repository's ``layouts/`` directory.
"""

from __future__ import annotations

import itertools
import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

WRENCH_AXES = ("Fx", "Fy", "Fz", "Tx", "Ty", "Tz")
REPO_LAYOUT_DIR = Path(__file__).resolve().parents[2] / "layouts"


class LayoutError(ValueError):
    """A layout file that cannot be used; the message names the thruster and the field."""


@dataclass(frozen=True)
class Layout:
    """A validated layout: names, body-frame ``B`` (6 x n, per newton), controlled axes and the
    torque reference point of ``B`` (body frame: the layout's ``center_of_mass``, else the
    body origin)."""

    name: str
    thruster_names: tuple[str, ...]
    b_body: np.ndarray
    axes: tuple[int, ...]
    center_of_mass: tuple[float, float, float] = (0.0, 0.0, 0.0)

    @property
    def n(self) -> int:
        """Number of thrusters."""
        return len(self.thruster_names)

    def wrench_of(self, thrust_or_impulse: np.ndarray) -> np.ndarray:
        """Body wrench (or wrench impulse) of per-thruster thrusts (or impulses)."""
        return self.b_body @ np.asarray(thrust_or_impulse, dtype=float)

    def about(self, center_of_mass) -> "Layout":
        """The same layout with torques about ``center_of_mass`` (body frame) instead of
        :attr:`center_of_mass`: ``tau_new = tau - (c_new - c) x F`` (eq. 2.4 with ``R = I``),
        what the FMU does when its ``com_x/y/z`` inputs move the centre of mass."""
        c_new = np.asarray(center_of_mass, dtype=float)
        if c_new.shape != (3,) or not np.all(np.isfinite(c_new)):
            raise LayoutError(f"layout '{self.name}': centre of mass {center_of_mass!r} is not "
                              "three finite coordinates")
        shift = c_new - np.asarray(self.center_of_mass, dtype=float)
        b_body = self.b_body.copy()
        b_body[3:] -= np.cross(shift, self.b_body[:3].T).T
        return Layout(self.name, self.thruster_names, b_body, self.axes,
                      tuple(float(v) for v in c_new))


def _skew(p: np.ndarray) -> np.ndarray:
    return np.array([[0.0, -p[2], p[1]], [p[2], 0.0, -p[0]], [-p[1], p[0], 0.0]])


def adjoint_transpose(rotation: np.ndarray, origin: np.ndarray) -> np.ndarray:
    """``(Ad_B^G)^T = [[R, 0], [-R p^, R]]`` of eq. 2.4: geometry-frame wrench to body frame."""
    out = np.zeros((6, 6))
    out[:3, :3] = rotation
    out[3:, 3:] = rotation
    out[3:, :3] = -rotation @ _skew(origin)
    return out


def _direction(spec: dict) -> np.ndarray:
    name = spec.get("name", "?")
    if "direction" in spec:
        d = np.asarray(spec["direction"], dtype=float)
        if abs(np.linalg.norm(d) - 1.0) > 1e-6:
            raise LayoutError(f"thruster '{name}': direction is not a unit vector")
        return d
    if "azimuth_deg" in spec and "elevation_deg" in spec:
        chi, gamma = np.radians(spec["azimuth_deg"]), np.radians(spec["elevation_deg"])
        return np.array([np.cos(chi) * np.cos(gamma), np.sin(chi) * np.cos(gamma), np.sin(gamma)])
    raise LayoutError(f"thruster '{name}': needs 'direction' or 'azimuth_deg'/'elevation_deg'")


def thruster_column(spec: dict) -> np.ndarray:
    """Geometry-frame wrench column of one thruster per newton (eqs. 2.1-2.3)."""
    if "column" in spec:
        return np.asarray(spec["column"], dtype=float)
    if "position" not in spec:
        raise LayoutError(f"thruster '{spec.get('name', '?')}': field 'position' is missing")
    r = np.asarray(spec["position"], dtype=float)
    f = _direction(spec)
    return np.concatenate([f, np.cross(r, f)])


def layout_from_dict(data: dict) -> Layout:
    """Builds a :class:`Layout` from the parsed JSON of a layout file."""
    thrusters = data.get("thrusters") or []
    if not thrusters:
        raise LayoutError(f"layout '{data.get('name', '?')}': field 'thrusters' is empty")
    b_geometry = np.column_stack([thruster_column(t) for t in thrusters])
    frame = data.get("frame") or {}
    rotation = np.asarray(frame.get("rotation", np.eye(3)), dtype=float)
    origin = np.asarray(frame.get("body_origin", np.zeros(3)), dtype=float)
    to_body = adjoint_transpose(rotation, origin)
    center_of_mass = np.zeros(3)
    if data.get("center_of_mass") is not None:
        center_of_mass = np.asarray(data["center_of_mass"], float)
        to_body = adjoint_transpose(np.eye(3), center_of_mass) @ to_body
    axis_names = data.get("axes") or list(WRENCH_AXES)
    lower = [a.lower() for a in WRENCH_AXES]
    try:
        axes = tuple(sorted(lower.index(a.lower()) for a in axis_names))
    except ValueError as exc:
        raise LayoutError(f"layout '{data.get('name')}': field 'axes' has an unknown axis") from exc
    return Layout(
        name=data.get("name", "unnamed"),
        thruster_names=tuple(t["name"] for t in thrusters),
        b_body=to_body @ b_geometry,
        axes=axes,
        center_of_mass=tuple(float(v) for v in center_of_mass),
    )


def load_layout(name_or_path: str | Path) -> Layout:
    """A layout from a JSON file, or a built-in name found in the repository's ``layouts/``."""
    path = Path(name_or_path)
    if not path.exists():
        path = REPO_LAYOUT_DIR / f"{name_or_path}.json"
    if not path.exists():
        raise LayoutError(f"layout '{name_or_path}': neither a file nor a built-in layout")
    return layout_from_dict(json.loads(path.read_text()))


def minimal_pure_axis_set(layout: Layout, axis: int, max_size: int = 4) -> tuple[int, ...]:
    """Smallest set of thrusters that, all firing equally, produce a wrench along ``axis`` only.

    Section 4.4: the one-dimensional minimal change in velocity (eq. 4.9) carries over to a body
    axis once the minimal set of thrusters that acts on that axis alone is known. Returns the
    thruster indices (empty when no set of at most ``max_size`` thrusters exists).
    """
    b = layout.b_body[list(layout.axes), :]
    row = layout.axes.index(axis)
    scale = max(np.abs(b).max(), 1.0)
    for size in range(1, max_size + 1):
        best: tuple[int, ...] = ()
        best_gain = 0.0
        for subset in itertools.combinations(range(layout.n), size):
            w = b[:, list(subset)].sum(axis=1)
            off_axis = np.delete(w, row)
            if abs(w[row]) > 1e-9 * scale and np.abs(off_axis).max(initial=0.0) < 1e-9 * scale:
                if abs(w[row]) > best_gain:
                    best, best_gain = subset, abs(w[row])
        if best:
            return best
    return ()


def minimal_axis_impulse_per_newton_second(layout: Layout, axis: int) -> tuple[int, float]:
    """(number of thrusters, total wrench along ``axis`` when each fires with one newton) of
    the minimal pure set of :func:`minimal_pure_axis_set`."""
    subset = minimal_pure_axis_set(layout, axis)
    if not subset:
        return 0, 0.0
    return len(subset), float(abs(layout.b_body[axis, list(subset)].sum()))
