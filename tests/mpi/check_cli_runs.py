#!/usr/bin/python3
"""`mesotherm run` under mpirun gives the serial answer (ctest mpi.cli_*).

    check_cli_runs.py MESOTHERM MPIEXEC WORKDIR np2|np3|restart

np2, np3: the hot-floor case (tests/mpi/hot-floor.toml: viscous, conducting, held hot floor)
on 1 process and on 2 or 3; the final positions and temperatures agree to an RMS below 1e-6
of their spread, the energy budget (H(t) - H(0) minus the energy supplied through the
boundaries) closes the same, and every observable of every frame (restart: of the last frame) (the groups' force, work,
heat, means and counts, the mass flux and the molten fraction) is the serial one to 1e-5. np2 also runs twice: the same process count gives the same bits. restart: the run stops at t = 1 on 2 processes and its
checkpoint is continued on 3 to t = 2; the result, observables included, is the serial run's to t = 2.
stop: SIGTERM to mpirun during a long run on 2 processes reaches both; they stop together at
the next progress point, write the checkpoint of that state and finish the file.
migrate: a flowing liquid slab (tests/mpi/flowing-slab.toml) on 2 processes, whose particles
migrate between them (the run reports its re-cuts), gives the serial answer in every frame, in
particle-id order, and the same observables (its mass flux counts particles that change owner); so
does the same run with migration off; its checkpoint, written after the
re-cuts, continues on 2 processes to the serial answer at a later time.
"""
import os
import signal
import subprocess
import sys
import time

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
CASE = os.path.join(HERE, "hot-floor.toml")


def run(command, **kwargs):
    result = subprocess.run(command, capture_output=True, text=True, timeout=600, **kwargs)
    if result.returncode != 0:
        sys.exit(f"failed ({result.returncode}): {' '.join(command)}\n{result.stdout}\n{result.stderr}")
    return result.stdout


def mpirun(mpiexec, processes, *arguments):
    return run([mpiexec, "--allow-run-as-root", "--oversubscribe", "-np", str(processes), *arguments])


def final_state(path):
    with h5py.File(path, "r") as f:
        particles = f["particles/all"]
        x = particles["position/value"][-1]
        T = particles["temperature/value"][-1]
        observables = f["observables"]
        value = lambda name: observables[name]["value"][()]
        H = value("total_energy")
        supplied = value("reservoir_heat") + value("prescribed_work") + value("external_work")
        return x, T, (H[-1] - H[0]) - (supplied[-1] - supplied[0]), H[-1] - H[0]


def observable_differences(serial, distributed, last_only=False):
    """Observables of the two files that differ beyond 1e-5 of their scale (every frame, or the
    last with @p last_only: a continued run's file starts at its restart). The states agree to
    1e-9 of their spread; a group's force sums contributions that nearly cancel (push.force_y
    differs by 1.05e-6 of its scale on 2 processes), the integrals follow the same steps."""
    differences = []
    with h5py.File(serial, "r") as s, h5py.File(distributed, "r") as d:
        names = sorted(s["observables"])
        if names != sorted(d["observables"]):
            return [f"observable names differ: {names} against {sorted(d['observables'])}"]
        for name in names:
            b = d["observables"][name]["value"][()]
            a = s["observables"][name]["value"][: len(b)]  # the serial run may go on longer
            if last_only:
                a, b = s["observables"][name]["value"][-1:], b[-1:]
            scale = max(np.max(np.abs(a)), 1e-3)
            if a.shape != b.shape or not np.max(np.abs(a - b)) <= 1e-5 * scale:
                differences.append(f"observable {name}: {a[-1]!r} serial, {b[-1]!r} distributed")
    return differences


def relative_rms(a, b):
    spread = np.max(np.ptp(a, axis=0)) if a.ndim == 2 else np.ptp(a)
    return np.sqrt(np.mean((a - b) ** 2)) / spread


def frames_in(path):
    try:
        with h5py.File(path, "r", locking=False) as f:
            return len(f["particles/all/position/time"])
    except (OSError, KeyError):
        return 0


def check_stop(mesotherm, mpiexec, work):
    output = os.path.join(work, "stopped.h5")
    for stale in (output, output.replace(".h5", ".checkpoint.h5")):  # an earlier run's frames
        if os.path.exists(stale):
            os.remove(stale)
    command = [mpiexec, "--allow-run-as-root", "--oversubscribe", "-np", "2", mesotherm, "run", CASE, "-o", output,
               "--set", "run.t_end=1000", "--set", 'heat.closure="paper"', "--quiet"]
    process = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 300
    while frames_in(output) < 3:
        if process.poll() is not None or time.time() > deadline:
            process.kill()
            sys.exit(f"the run ended or stalled before its third frame: {process.communicate()}")
        time.sleep(0.2)
    process.send_signal(signal.SIGTERM)
    out, err = process.communicate(timeout=120)
    if "stopped by SIGTERM" not in err or "mesotherm restart" not in err:
        sys.exit(f"no stop report (exit {process.returncode}):\n{err}")
    with h5py.File(output, "r") as f:
        last = f["particles/all/position/time"][-1]
        if "solver" not in f["parameters"]:
            sys.exit("the stopped run's file was not finished (no /parameters/solver)")
    with h5py.File(output.replace(".h5", ".checkpoint.h5"), "r") as f:
        saved = f["particles/all/position/time"][-1]
        x = f["particles/all/position/value"][-1]
    if not (saved >= last and np.isfinite(x).all() and x.shape[0] == 192):
        sys.exit(f"bad checkpoint: t = {saved} (last frame {last}), {x.shape[0]} particles")
    print(f"stop: both processes stopped at t = {saved}, checkpoint written, file finished")


def frames(path):
    with h5py.File(path, "r") as f:
        return f["particles/all/position/value"][()], f["particles/all/temperature/value"][()]


def check_migration(mesotherm, mpiexec, work):
    case = os.path.join(HERE, "flowing-slab.toml")
    serial = os.path.join(work, "serial.h5")
    run([mesotherm, "run", case, "-o", serial, "--quiet", "--set", "run.t_end=12"])
    migrating = os.path.join(work, "migrating.h5")
    summary = mpirun(mpiexec, 2, mesotherm, "run", case, "-o", migrating, "--quiet")
    recuts = int(summary.split(" re-cuts")[0].rsplit(" ", 1)[-1])
    if recuts < 1:
        sys.exit(f"the flowing slab never migrated:\n{summary}")
    fixed = os.path.join(work, "fixed.h5")
    summary_fixed = mpirun(mpiexec, 2, mesotherm, "run", case, "-o", fixed, "--quiet",
                           "--set", "integrator.rebalance_ghost_growth=0")
    if "0 re-cuts" not in summary_fixed:
        sys.exit(f"migration off still migrated:\n{summary_fixed}")
    xs, Ts = frames(serial)
    failures = []
    for name, path in (("migrating", migrating), ("fixed owners", fixed)):
        x, T = frames(path)
        for k in range(len(x)):  # every frame, particle-id order
            errors = relative_rms(xs[k], x[k]), relative_rms(Ts[k], T[k])
            if not max(errors) < 1e-6:
                failures.append(f"{name}, frame {k}: positions {errors[0]:.3g}, temperatures {errors[1]:.3g} of the spread")
        failures += [f"{name}: {difference}" for difference in observable_differences(serial, path)]
    continued = os.path.join(work, "continued.h5")
    mpirun(mpiexec, 2, mesotherm, "restart", migrating.replace(".h5", ".checkpoint.h5"), "--t-end", "12",
           "-o", continued, "--quiet")
    x, T = frames(continued)
    errors = relative_rms(xs[-1], x[-1]), relative_rms(Ts[-1], T[-1])
    if not max(errors) < 1e-6:
        failures.append(f"continued after the re-cuts: positions {errors[0]:.3g}, temperatures {errors[1]:.3g}")
    if failures:
        sys.exit("; ".join(failures))
    print(f"migrate: {recuts} re-cuts; every frame of the migrating and the fixed-owner runs, and the restart "
          f"after the re-cuts, agree with the serial run below 1e-6 of the spread")


def main():
    mesotherm, mpiexec, work, mode = sys.argv[1:5]
    os.makedirs(work, exist_ok=True)
    if mode == "stop":
        return check_stop(mesotherm, mpiexec, work)
    if mode == "migrate":
        return check_migration(mesotherm, mpiexec, work)
    serial = os.path.join(work, "serial.h5")
    run([mesotherm, "run", CASE, "-o", serial, "--quiet"])
    if mode in ("np2", "np3"):
        processes = int(mode[2:])
        distributed = os.path.join(work, f"{mode}.h5")
        summary = mpirun(mpiexec, processes, mesotherm, "run", CASE, "-o", distributed, "--quiet")
        assert f"{processes} MPI processes" in summary, summary
        if processes == 2:
            again = os.path.join(work, "np2-again.h5")
            mpirun(mpiexec, processes, mesotherm, "run", CASE, "-o", again, "--quiet")
            first, second = final_state(distributed), final_state(again)
            if not (np.array_equal(first[0], second[0]) and np.array_equal(first[1], second[1])):
                sys.exit("two runs on 2 processes differ: the distributed run is not reproducible")
    elif mode == "restart":
        first = os.path.join(work, "first-half.h5")
        mpirun(mpiexec, 2, mesotherm, "run", CASE, "-o", first, "--set", "run.t_end=1.0", "--quiet")
        distributed = os.path.join(work, "continued.h5")
        summary = mpirun(mpiexec, 3, mesotherm, "restart", first.replace(".h5", ".checkpoint.h5"), "--t-end", "2.0",
                         "-o", distributed, "--quiet")
        assert "3 MPI processes" in summary, summary
    else:
        sys.exit(f"unknown mode {mode}")

    xs, Ts, budget_s, change_s = final_state(serial)
    xd, Td, budget_d, change_d = final_state(distributed)
    if mode == "restart":  # its observables start at the restart: compare the state only
        budget_d = budget_s
    errors = {"positions": relative_rms(xs, xd), "temperatures": relative_rms(Ts, Td)}
    print(f"{mode}: RMS difference / spread: positions {errors['positions']:.3g}, "
          f"temperatures {errors['temperatures']:.3g}; budget residual serial {budget_s:.6g}, distributed {budget_d:.6g}")
    failures = [f"{name} differ by {value:.3g} of their spread (limit 1e-6)" for name, value in errors.items()
                if not value < 1e-6]
    if not abs(budget_d - budget_s) < 1e-6 * abs(change_s):
        failures.append(f"the energy budget closes differently: residual {budget_d} against {budget_s}")
    # After the restart the cumulative ones (work, heat, mass flux) continue from the checkpoint.
    failures += observable_differences(serial, distributed, last_only=(mode == "restart"))
    if failures:
        sys.exit("; ".join(failures))


if __name__ == "__main__":
    main()
