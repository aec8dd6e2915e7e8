#!/usr/bin/env python3
"""A 2D crystal on a hot floor melts from the bottom up: built, run and plotted from Python.

    PYTHONPATH=build/python python3 examples/python/melting.py      # writes results/python/melting.png

The slab is the one of examples/melting-slab.toml, made smaller so that the run takes
seconds: a hexagonal Lennard-Jones crystal, periodic along x with free surfaces along y,
whose two bottom rows are held at rest at T = 0.9, above the melting temperature Tm = 0.45.
Heat conducts upwards; with first-order mixing each layer loses its pair bonds as it passes
Tm. The figure shows the molten fraction against time and a snapshot when half has melted.
"""
import argparse
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import mesotherm  # noqa: E402

MELTING_TEMPERATURE = 0.45


def build_slab():
    system = mesotherm.System.from_lattice("hex", cells=(12, 8), spacing=1.0,
                                           boundary=("periodic", "free"), temperature=0.1)
    system.add_group("floor", hi=(np.inf, 1.0))  # the two bottom rows
    return system


def model_options():
    return mesotherm.ModelOptions(
        potential=mesotherm.Potential(mixing="first-order", Tm=MELTING_TEMPERATURE, width=0.05),
        dissipation=mesotherm.Dissipation(eta=1.0, zeta=1.0),
        heat=mesotherm.Heat(conductivity=2.0),
        conditions=[mesotherm.GroupCondition("floor", velocity=(0.0, 0.0), temperature=0.9)],
    )


def run(t_end, frames):
    sim = mesotherm.Simulation(build_slab(), model_options(),
                               mesotherm.IntegratorOptions(method="cvode-bdf", rtol=1e-5, atol=1e-7))
    floor = sim.model.system.group("floor")
    free = np.setdiff1d(np.arange(sim.model.system.size), floor)
    times = np.linspace(0.0, t_end, frames + 1)
    molten = []
    snapshot = None
    for t in times:
        sim.advance_to(t)
        molten.append(np.mean(sim.temperatures[free] > MELTING_TEMPERATURE))
        if snapshot is None and molten[-1] >= 0.5:  # keep the state when half of it has melted
            snapshot = (sim.time, sim.positions, sim.temperatures)
    if snapshot is None:
        snapshot = (sim.time, sim.positions, sim.temperatures)
    return sim, times, np.array(molten), snapshot


def plot(times, molten, snapshot_state, path):
    figure, (history, snapshot) = plt.subplots(1, 2, figsize=(10, 4), gridspec_kw={"width_ratios": [1, 1.4]})
    history.plot(times, molten, "o-", color="tab:red")
    history.axvline(snapshot_state[0], color="gray", linestyle=":", label="snapshot")
    history.legend(loc="lower right")
    history.set_xlabel("time")
    history.set_ylabel("molten fraction (T > Tm) of the free particles")
    history.set_ylim(0, 1)
    history.grid(alpha=0.3)

    snapshot_time, x, T = snapshot_state
    solid = T <= MELTING_TEMPERATURE
    scale = dict(cmap="inferno", vmin=0.0, vmax=1.0)
    dots = snapshot.scatter(x[solid, 0], x[solid, 1], c=T[solid], s=40, **scale)
    snapshot.scatter(x[~solid, 0], x[~solid, 1], facecolors="none", edgecolors=plt.get_cmap("inferno")(T[~solid]),
                     s=40)
    snapshot.set_aspect("equal")
    snapshot.set_title(f"t = {snapshot_time:g}: filled solid, open molten")
    figure.colorbar(dots, ax=snapshot, label="temperature")
    figure.tight_layout()
    figure.savefig(path, dpi=110)
    plt.close(figure)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--output-dir", default="results/python", help="where melting.png goes")
    parser.add_argument("--t-end", type=float, default=16.0, help="final time")
    parser.add_argument("--frames", type=int, default=32, help="samples of the molten fraction")
    args = parser.parse_args()

    sim, times, molten, snapshot = run(args.t_end, args.frames)
    output = pathlib.Path(args.output_dir)
    output.mkdir(parents=True, exist_ok=True)
    plot(times, molten, snapshot, output / "melting.png")
    sim.write_h5md(output / "melting-final.h5")
    stats = sim.stats()
    print(f"melting: t = {sim.time:g}, molten fraction {molten[-1]:.2f}, {stats.steps} steps, "
          f"{stats.total_seconds:.1f} s; wrote {output / 'melting.png'}")
    # The run must have done what it shows: the slab starts solid and melts from the floor.
    if not (molten[0] == 0.0 and molten[-1] > 0.2 and np.all(np.diff(molten) >= -0.05)):
        raise SystemExit(f"melting: unexpected molten fractions {molten}")


if __name__ == "__main__":
    main()
