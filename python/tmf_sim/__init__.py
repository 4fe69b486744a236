"""tmf_sim: closed-loop harnesses around the tmf Thruster Management Function FMU.

The package couples the FMI 2.0 or 3.0 co-simulation FMU built by ``tmf fmu`` (or the small
pure-Python reference TMF in :mod:`tmf_sim.reference`) to a plant and a controller, and
reproduces the closed-loop relations of F. Schmucker's thesis (TUM 2020), chapters 4 and 5:

- :mod:`tmf_sim.layout`: thruster layouts read from JSON, mapping matrix ``B`` (eqs. 2.1-2.4);
- :mod:`tmf_sim.bounds`: the analytic relations of chapter 4 (eqs. 4.3-4.52);
- :mod:`tmf_sim.plants`: 1-D point mass and 6-DoF rigid body integrating delivered impulses;
- :mod:`tmf_sim.controllers`: D, PD, quintic trajectories (eqs. 4.25-4.31) and pose hold (5.3-5.6);
- :mod:`tmf_sim.actuators`: the FMU (fmpy ``FMU2Slave`` / ``FMU3Slave``) behind one small interface;
- :mod:`tmf_sim.cosim`: the co-simulation master loop with a configurable communication step;
- :mod:`tmf_sim.scenarios`: the thesis scenarios (sections 4.1-4.3 and 5.3);
- :mod:`tmf_sim.figures`: matplotlib figures; :mod:`tmf_sim.demo`: the 6-DoF quick-start run.

Everything is deterministic; the only random element (the random master step) takes a seed.
"""

__all__ = [
    "actuators",
    "bounds",
    "controllers",
    "cosim",
    "layout",
    "plants",
    "reference",
    "scenarios",
]
