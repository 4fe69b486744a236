"""Valve trains of the FMU (FMI 2 and FMI 3, through fmpy) on settings beyond the defaults:
n_disc = f_pwm / f_ctrl of 1, 7 and 1000, t_mib of one slot, of the whole period and not a
multiple of the slot. Each interval's on-slots must equal the library's (the `tmf allocate`
CLI, which modulates row after row with the same modulator state), PWM pulses must be eq. 2.54's
count centred in the interval (computed here), and an unavailable thruster never fires."""

from __future__ import annotations

import csv
import math
import subprocess

import fmpy
import pytest

from fmu_support import TMF, Fmu, build_fmu, pulses
from fmu3_support import Fmu3

U_MAX = 10.0
# (f_ctrl, f_pwm, t_mib): n_disc 7 with t_mib = 2.5 slots, n_disc 1 with t_mib = t_ctrl,
# n_disc 1000 with t_mib = 0.4 slot, n_disc 2 with t_mib = one slot, n_disc 1 with t_mib of
# half the period (PWM: bang-bang with u_cut = u_max, section 2.4.2).
TIMINGS = [(10.0, 70.0, 2.5 / 70.0), (10.0, 10.0, 0.1), (10.0, 10000.0, 0.4 / 10000.0),
           (5.0, 10.0, 0.1), (10.0, 10.0, 0.05)]
MODULATORS = ["bang_bang", "pwm", "pwpf", "sigma_delta"]
# T1 of line2 gets Fx / 2 from the pseudoinverse.
FORCES = [20.0, 3.1, 12.7, 0.9, 7.3, 19.99, 0.0, 15.0]


@pytest.fixture(scope="module", params=[2, 3])
def line2(request, tmf_built, tmp_path_factory):
    version = request.param
    path = build_fmu("line2", tmp_path_factory.mktemp(f"line2_{version}") / "line2.fmu",
                     "--fmi-version", str(version))
    target = tmp_path_factory.mktemp(f"line2_unzipped{version}")
    fmpy.extract(str(path), str(target))
    return version, target


def run_fmu(line2, timing, modulator, outage=lambda j: False, forces=FORCES):
    """Slot-by-slot valve states of T1 and T2; interval j has Fx = forces[j]."""
    version, unzip_dir = line2
    f_ctrl, f_pwm, t_mib = timing
    n_disc = round(f_pwm / f_ctrl)
    parameters = dict(allocator="pinv", modulator=modulator, f_ctrl=f_ctrl, f_pwm=f_pwm,
                      t_mib=t_mib, u_max=U_MAX)
    fmu = (Fmu(unzip_dir) if version == 2 else Fmu3(unzip_dir)).instantiate()
    fmu.initialize(**parameters)
    on = []
    for j, force in enumerate(forces):
        fmu.set_wrench([force, 0, 0, 0, 0, 0])
        if version == 2:
            fmu.set("thruster[1].available", not outage(j))
        else:
            fmu.set("available", [not outage(j), True])
        for s in range(n_disc):
            fmu.step_to((j * n_disc + s + 1) / f_pwm)
            on.append(list(fmu.thrusters("on")) if version == 2 else fmu.get("on"))
    fmu.free()
    return on, n_disc


def library_slots(tmp_path, timing, modulator, forces=FORCES):
    """On-slots per interval and thruster from `tmf allocate` (ubar * n_disc / u_max)."""
    f_ctrl, f_pwm, t_mib = timing
    wrenches, out = tmp_path / "w.csv", tmp_path / "out.csv"
    with wrenches.open("w") as f:
        f.write("Fx,Fy,Fz,Tx,Ty,Tz\n")
        for force in forces:
            f.write(f"{force},0,0,0,0,0\n")
    subprocess.run([str(TMF), "allocate", "--layout", "line2", "--method", "pinv",
                    "--modulator", modulator, "--f-ctrl", repr(f_ctrl), "--f-pwm", repr(f_pwm),
                    "--t-mib", repr(t_mib), "--u-max", repr(U_MAX), "--input", str(wrenches),
                    "--output", str(out)], check=True, capture_output=True, text=True)
    n_disc = round(f_pwm / f_ctrl)
    rows = list(csv.DictReader(out.open()))
    return [[round(float(row[f"ubar{i}"]) * n_disc / U_MAX) for i in (1, 2)] for row in rows]


def eq_2_54(u: float, timing) -> int:
    """Eq. 2.50 cut, eq. 2.54 floor, lengthened to ceil(t_mib f_pwm) when 0 < n_on."""
    f_ctrl, f_pwm, t_mib = timing
    n_disc = round(f_pwm / f_ctrl)
    if u <= 0 or u < f_ctrl * t_mib * U_MAX * (1 - 1e-12):
        return 0
    n_on = int(n_disc * u / U_MAX * (1 + 1e-12))
    n_mib = -int(-(t_mib * f_pwm - 1e-9) // 1)
    return 0 if n_on == 0 else min(n_disc, max(n_mib, n_on))


@pytest.mark.parametrize("timing", TIMINGS)
@pytest.mark.parametrize("modulator", MODULATORS)
def test_fmu_valve_trains_equal_the_library(line2, timing, modulator, tmp_path):
    on, n_disc = run_fmu(line2, timing, modulator)
    expected = library_slots(tmp_path, timing, modulator)
    assert any(any(slot) for slot in on), (timing, modulator)
    for j in range(len(FORCES)):
        interval = on[j * n_disc:(j + 1) * n_disc]
        counts = [sum(slot[i] for slot in interval) for i in (0, 1)]
        assert counts == expected[j], (line2[0], timing, modulator, j)
        if modulator == "pwm":
            n_on = eq_2_54(min(FORCES[j] / 2, U_MAX), timing)
            first = (n_disc - n_on) // 2
            assert [slot[0] for slot in interval] == [first <= s < first + n_on
                                                      for s in range(n_disc)], (timing, j)
    t_mib_slots = timing[2] * timing[1]
    for i in (0, 1):
        history = [slot[i] for slot in on]
        for first, length in pulses(history):
            if first + length < len(history):
                assert length >= t_mib_slots - 1e-9, (timing, modulator, first, length)


@pytest.mark.parametrize("timing", TIMINGS[:1] + TIMINGS[2:3])
@pytest.mark.parametrize("modulator", MODULATORS)
def test_fmu_unavailable_thruster_never_fires(line2, timing, modulator):
    def outage(j):
        return j in (1, 2, 5)

    on, n_disc = run_fmu(line2, timing, modulator, outage)
    for j in range(len(FORCES)):
        if outage(j):
            assert not any(slot[0] for slot in on[j * n_disc:(j + 1) * n_disc]), (timing, j)


# Every third interval's command is NaN, between commands that charge the PWPF filter and the
# sigma-delta integrator; timings where a t_mib block does not divide the interval (10 slots
# with t_mib = 8.5, 5 with 3.5) or the interlock spans the whole interval (2 with 2).
_CHARGING = [20.0, 3.1, 12.7, 0.9, 7.3, 16.0, 11.0]
NAN_FORCES = [math.nan if j % 3 == 2 else _CHARGING[j % 7] for j in range(63)]
NAN_TIMINGS = [(10.0 / 3.0, 100.0 / 3.0, 0.255), (10.0 / 3.0, 20.0 / 3.0, 0.3),
               (10.0 / 3.0, 50.0 / 3.0, 0.21)]


@pytest.mark.parametrize("timing", NAN_TIMINGS)
@pytest.mark.parametrize("modulator", ["pwpf", "sigma_delta"])
def test_fmu_nan_interval_leaves_no_pulse_shorter_than_t_mib(line2, timing, modulator, tmp_path):
    """A NaN command blanks its interval; the PWPF filter or sigma-delta integrator charged
    before it must not fire the rest of a pulse it "started" there in the next interval (a
    1-6 slot pulse at t_mib = 2, 3.5 or 8.5 slots), and `tmf allocate` plans the same trains
    (it fired on in the NaN rows)."""
    on, n_disc = run_fmu(line2, timing, modulator, forces=NAN_FORCES)
    nan_ticks = {j * n_disc for j, force in enumerate(NAN_FORCES) if math.isnan(force)}
    for j, force in enumerate(NAN_FORCES):
        if math.isnan(force):
            assert not any(any(slot) for slot in on[j * n_disc:(j + 1) * n_disc]), (timing, j)
    t_mib_slots = timing[2] * timing[1]
    history = [slot[0] for slot in on]
    assert any(history), (timing, modulator)
    for first, length in pulses(history):
        cut_at_nan_tick = first + length in nan_ticks
        if first + length < len(history) and not cut_at_nan_tick:
            assert length >= t_mib_slots - 1e-9, (line2[0], timing, modulator, first, length)
    expected = library_slots(tmp_path, timing, modulator, forces=NAN_FORCES)
    for j in range(len(NAN_FORCES)):
        interval = on[j * n_disc:(j + 1) * n_disc]
        assert [sum(slot[i] for slot in interval) for i in (0, 1)] == expected[j], (timing, j)
