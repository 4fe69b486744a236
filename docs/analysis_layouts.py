#!/usr/bin/env python3
"""Writes the chapter-3 layouts of the thesis (section 3.5) as layout JSON files in layouts/.

Corner layouts: a cube of side 2 m centred on the geometry origin, thruster k (1..8) of every
group on corner r_k of section 3.5.1, group g (thrusters 8g+1..8g+8) from the azimuth chi and
elevation gamma of its thruster on r_1 = (1, 1, 1). The other seven poses mirror it on the
Cartesian planes: on corner (sx, sy, sz) the force direction is (sx*dx, sy*dy, sz*dz), i.e.
elevation sz*gamma and azimuth chi (sx=sy=1), -chi (sy=-1), 180-chi (sx=-1), chi+180 (both).

pyth12: two opposed one-directional thrusters on each face centre of the same cube (Pierrot's
Pythagorean layout, section 3.5.2), force directions (0, phi, 1)/|.| and its cyclic/sign
variants (phi = golden ratio), as the printed B_12Thr,3 shows (0.53 = 1/sqrt(1+phi^2)).

Run from the repository root: .venv/bin/python docs/analysis_layouts.py
"""
import json
import math
import os

CORNERS = [(1, 1, 1), (1, -1, 1), (-1, -1, 1), (-1, 1, 1),
           (1, 1, -1), (1, -1, -1), (-1, -1, -1), (-1, 1, -1)]


def normalized_azimuth(deg, digits=9):
    """Azimuth in ]-180, 180]; rounded so that decimal angles such as 33.7 stay exact."""
    deg = math.fmod(deg, 360.0)
    if deg <= -180.0:
        deg += 360.0
    if deg > 180.0:
        deg -= 360.0
    return (round(deg, digits) if digits is not None else deg) + 0.0


def mirrored_pose(chi, gamma, signs):
    sx, sy, sz = signs
    if sx > 0:
        azimuth = chi if sy > 0 else -chi
    else:
        azimuth = 180.0 - chi if sy > 0 else chi + 180.0
    return normalized_azimuth(azimuth), round(sz * gamma, 9) + 0.0


def corner_layout(name, description, group_angles):
    thrusters = []
    for gamma, chi in group_angles:
        for corner in CORNERS:
            azimuth, elevation = mirrored_pose(chi, gamma, corner)
            thrusters.append({
                "name": f"T{len(thrusters) + 1}",
                "position": [float(c) for c in corner],
                "azimuth_deg": azimuth,
                "elevation_deg": elevation,
            })
    return {"name": name, "description": description, "thrusters": thrusters}


def angles_of(direction):
    x, y, z = direction
    return (normalized_azimuth(math.degrees(math.atan2(y, x)), digits=None),
            math.degrees(math.asin(max(-1.0, min(1.0, z)))))


def pythagorean_layout(description):
    phi = (1 + math.sqrt(5)) / 2
    a, b = 1 / math.sqrt(1 + phi * phi), phi / math.sqrt(1 + phi * phi)
    faces = [((1, 0, 0), (0, b, a)), ((-1, 0, 0), (0, -b, a)), ((0, 1, 0), (a, 0, b)),
             ((0, -1, 0), (a, 0, -b)), ((0, 0, 1), (b, a, 0)), ((0, 0, -1), (-b, a, 0))]
    thrusters = []
    for sign in (1, -1):
        for position, direction in faces:
            azimuth, elevation = angles_of([sign * d for d in direction])
            thrusters.append({
                "name": f"T{len(thrusters) + 1}",
                "position": [float(p) for p in position],
                "azimuth_deg": azimuth,
                "elevation_deg": elevation,
            })
    return {"name": "pyth12", "description": description, "thrusters": thrusters}


MIRROR = ("Cube of side 2 m centred on the geometry origin; thruster k of each group of eight sits on "
          "corner r_k of section 3.5.1 and mirrors the pose of the group's thruster on r_1 = (1, 1, 1) "
          "on the Cartesian planes.")

LAYOUTS = [
    corner_layout("cube8", "B_8Thr,1 of thesis section 3.5.1: chi_1 = -146.3 deg, gamma_1 = -15.5 deg. " + MIRROR,
                  [(-15.5, -146.3)]),
    corner_layout("cube8b", "B_8Thr,2 of thesis section 3.5.1: chi_1 = -151.2 deg, gamma_1 = -9.9 deg. "
                  "The text states gamma_1 = -15.5 deg (repeated from B_8Thr,1), but the printed matrix "
                  "(Fz = -+0.17, Tx = +-0.30, Ty = -+0.69, Tz = +-0.39) and Table 3.3 (I_m = 0.20, "
                  "I_m,f = 1.59, I_m,tau = 1.84) need gamma_1 = -9.9 deg; -15.5 deg would give Fz = 0.27 "
                  "and I_m = 0.23, I_m,f = 2.37, I_m,tau = 0.98. " + MIRROR,
                  [(-9.9, -151.2)]),
    pythagorean_layout("B_12Thr,3 of thesis section 3.5.2: Pierrot's Pythagorean layout, two opposed "
                       "thrusters on each face centre of the 2 m cube (thrusters 7-12 oppose 1-6), force "
                       "directions (0, phi, 1)/sqrt(1 + phi^2) and cyclic/sign variants with phi the golden "
                       "ratio (0.53 and 0.85 in the printed matrix). B B^T = 4 I: all singular values are 2."),
    corner_layout("cube16", "B_16Thr,4 of thesis section 3.5.3 (first candidate): [gamma_1 chi_1 gamma_9 chi_9] = "
                  "[-45 -180 0 -135] deg. " + MIRROR, [(-45.0, -180.0), (0.0, -135.0)]),
    corner_layout("cube16b", "B_16Thr,5 of thesis section 3.5.3 (last candidate): [gamma_1 chi_1 gamma_9 chi_9] = "
                  "[0 -157.5 -90 -135] deg. " + MIRROR, [(0.0, -157.5), (-90.0, -135.0)]),
    corner_layout("cube24", "B_24Thr,6 of thesis section 3.5.4: [gamma_1 chi_1 gamma_9 chi_9 gamma_17 chi_17] = "
                  "[0 -180 0 -90 -90 0] deg, the reference layout ref24 with d = 1 m: every thruster fires "
                  "along one axis. " + MIRROR, [(0.0, -180.0), (0.0, -90.0), (-90.0, 0.0)]),
    corner_layout("cube24b", "B_24Thr,7 of thesis section 3.5.4: [gamma_1 chi_1 gamma_9 chi_9 gamma_17 chi_17] = "
                  "[0 -157.5 -45 -135 0 -112.5] deg. " + MIRROR,
                  [(0.0, -157.5), (-45.0, -135.0), (0.0, -112.5)]),
]

if __name__ == "__main__":
    root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "layouts")
    for layout in LAYOUTS:
        with open(os.path.join(root, layout["name"] + ".json"), "w") as f:
            json.dump(layout, f, indent=1)
            f.write("\n")
        print("wrote", layout["name"], len(layout["thrusters"]), "thrusters")
