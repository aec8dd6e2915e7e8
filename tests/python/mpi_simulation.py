"""mesotherm.Simulation and run_case on an mpi4py communicator give the serial answer.

    mpirun -np 2 python3 mpi_simulation.py WORKDIR        (ctest python_mpi_np2)

Every process runs this script. The case is tests/mpi/hot-floor.toml (a viscous, conducting
slab on a held hot floor, 192 particles, cut across its periodic and its free axis), to t = 1.
Rank 0 also runs it serially; the distributed state, gathered on rank 0 in particle-id order,
must agree with it to an RMS below 1e-6 of its spread (as tests/mpi/check_cli_runs.py asks of
the CLI), after Simulation.advance_to, after replacing the temperatures, and in the one H5MD
file run_case writes; and a KeyboardInterrupt on one process stops both after the same step.
A failure on any process aborts them all (mpirun's exit status).
"""
import os
import pathlib
import sys
import threading
import traceback
import _thread

import numpy as np
from mpi4py import MPI

import mesotherm

SOURCE_DIR = pathlib.Path(os.environ.get("MESOTHERM_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
CASE = SOURCE_DIR / "tests" / "mpi" / "hot-floor.toml"
OVERRIDES = {"run.t_end": 1.0}
comm = MPI.COMM_WORLD
root = comm.rank == 0


def check(condition, message):
    if not condition:
        raise AssertionError(message)


def relative_rms(a, b):
    spread = np.max(np.ptp(a, axis=0)) if a.ndim == 2 else np.ptp(a)
    return np.sqrt(np.mean((a - b) ** 2)) / spread


def agree(serial, distributed, what):
    """Rank 0: the gathered @p distributed arrays match @p serial; elsewhere they are None."""
    if not root:
        check(distributed is None, f"{what}: rank {comm.rank} got {type(distributed).__name__}, expected None")
        return
    check(distributed.shape == serial.shape, f"{what}: shape {distributed.shape}, serial {serial.shape}")
    error = relative_rms(serial, distributed)
    check(error < 1e-6, f"{what}: RMS difference {error:.3g} of the spread (limit 1e-6)")
    print(f"{what}: RMS difference / spread {error:.3g}", flush=True)


def check_simulation():
    case = mesotherm.load_case(CASE, OVERRIDES)
    sim = mesotherm.Simulation(case, comm=comm)
    check(sim.distributed and sim.is_root == root, "Simulation(case, comm=): not distributed")
    ids = comm.gather(list(sim.particle_ids))
    if root:
        check(sorted(i for part in ids for i in part) == list(range(192)), "the processes do not share the particles")
        check(all(len(part) > 0 for part in ids), f"a process owns no particle: {[len(p) for p in ids]}")
    serial = mesotherm.Simulation(case) if root else None

    sim.advance_to(0.5)
    check(sim.time == 0.5, f"time {sim.time} after advance_to(0.5)")
    energy = sim.energy().total
    check(comm.allgather(energy) == [energy] * comm.size, "the processes report different energies")
    if root:
        serial.advance_to(0.5)
        check(abs(energy - serial.energy().total) < 1e-6 * abs(serial.energy().total), "energy differs from serial")
    agree(serial.positions if root else None, sim.positions, "Simulation.positions at t = 0.5")
    agree(serial.temperatures if root else None, sim.temperatures, "Simulation.temperatures at t = 0.5")
    agree(serial.state if root else None, sim.state, "Simulation.state at t = 0.5")

    # Every process assigns the whole array; each keeps its own particles.
    hotter = np.linspace(0.2, 0.6, 192)
    sim.temperatures = hotter
    sim.advance_to(1.0)
    if root:
        serial.temperatures = hotter
        serial.advance_to(1.0)
    agree(serial.positions if root else None, sim.positions, "after assigning temperatures: positions at t = 1")
    agree(serial.temperatures if root else None, sim.temperatures, "after assigning temperatures: temperatures at t = 1")

    try:
        sim.model
        raise AssertionError("Simulation.model on 2 processes did not raise")
    except mesotherm.Error as error:
        check("2 processes" in str(error), f"Simulation.model: {error}")

    # The other constructor, on the same communicator.
    built = mesotherm.Simulation(case.system(), case.model, case.integrator, comm=comm)
    check(built.distributed and "MPI" in repr(built), f"Simulation(system, ..., comm=): {built!r}")


def check_interrupt():
    """A KeyboardInterrupt on rank 1 alone stops both processes after the same step."""
    case = mesotherm.load_case(CASE, {"integrator.max_step": 1e-3, "integrator.max_steps": 10**9})
    sim = mesotherm.Simulation(case, comm=comm)
    timer = threading.Timer(0.5, _thread.interrupt_main) if comm.rank == 1 else None
    if timer:
        timer.start()
    try:
        sim.advance_to(1e6)
        raise AssertionError("advance_to(1e6) was not interrupted")
    except KeyboardInterrupt:
        pass
    if timer:
        timer.join()
    stopped = comm.allgather(sim.time)
    check(stopped == [stopped[0]] * comm.size and 0 < stopped[0] < 1e6, f"the processes stopped at {stopped}")
    sim.advance_to(stopped[0] + 0.01)  # and continue together
    check(sim.time == stopped[0] + 0.01, f"time {sim.time} after continuing")
    if root:
        print(f"KeyboardInterrupt on rank 1: both processes stopped at t = {stopped[0]:.6g}", flush=True)


def check_run_case(work):
    distributed = work / "distributed.h5"
    result = mesotherm.run_case(CASE, OVERRIDES, output=distributed, comm=comm)
    check(not result.interrupted and result.time == 1.0, f"run_case(comm=) ended at {result.time}")
    comm.Barrier()
    if not root:
        return
    serial = mesotherm.run_case(CASE, OVERRIDES, output=work / "serial.h5")
    check(result.frames == serial.frames, f"{result.frames} frames, serial {serial.frames}")
    written = sorted(p.name.replace("distributed", "*") for p in work.iterdir() if p.name.startswith("distributed"))
    expected = sorted(p.name.replace("serial", "*") for p in work.iterdir() if p.name.startswith("serial"))
    check(written == expected, f"run_case(comm=) wrote {written}, the serial run {expected}")
    with mesotherm.H5mdReader(distributed) as d, mesotherm.H5mdReader(work / "serial.h5") as s:
        check(d.frame_count == s.frame_count, f"{d.frame_count} frames in the file, serial {s.frame_count}")
        for k in range(s.frame_count):
            a, b = s.frame(k), d.frame(k)
            check(a["time"] == b["time"], f"frame {k}: time {b['time']}, serial {a['time']}")
            for name in ("positions", "temperatures"):
                agree(a[name], b[name], f"run_case output frame {k} {name}")


def main():
    work = pathlib.Path(sys.argv[1])
    check(comm.size == 2, f"run this on 2 processes, not {comm.size}")
    if root:
        work.mkdir(parents=True, exist_ok=True)
        for stale in work.glob("*"):
            stale.unlink()
    comm.Barrier()
    check_simulation()
    check_interrupt()
    check_run_case(work)
    comm.Barrier()
    if root:
        print("python under MPI: Simulation and run_case on 2 processes give the serial answer", flush=True)


if __name__ == "__main__":
    try:
        main()
    except BaseException:  # a process that fails alone would leave the others waiting in a collective
        traceback.print_exc()
        sys.stdout.flush()
        sys.stderr.flush()
        comm.Abort(1)
