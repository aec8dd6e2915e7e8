"""mesotherm: melting and freezing particle systems (Ostermeyer & Popov, 1999) from Python.

Set up, run, steer and inspect simulations of the mesotherm C++ library:

    import mesotherm
    result = mesotherm.run_case("examples/melting-slab.toml", {"run.t_end": 5.0})

    system = mesotherm.System.from_lattice("hex", cells=(8, 4), boundary=("periodic", "free"))
    sim = mesotherm.Simulation(system, mesotherm.ModelOptions(heat=mesotherm.Heat(conductivity=1.0)))
    sim.advance_to(10.0)
    print(sim.temperatures.mean(), sim.energy().total)

Particle arrays have one row per particle: positions and velocities (N, D), temperatures and
masses (N,), all float64. System arrays are views of the System; Simulation arrays are copies
of the current state (assigning to them restarts the integrator from the new values).
Every library failure is a mesotherm.Error; a bad argument is a ValueError or TypeError.
See docs/python.md.
"""

from ._core import *  # noqa: F401,F403  (the compiled bindings)
from ._core import Error, __version__  # noqa: F401
