#!/usr/bin/python3
"""The CLI across process counts (issue 22 item 5; ctest mpi.restart_*, mpi.same_bits_*, mpi.readers_np2,
mpi.signal_*).

    check_process_counts.py MESOTHERM MPIEXEC WORKDIR MODE

MODE:
  restart-P-Q    the hot-floor case (tests/mpi/hot-floor.toml) runs to t = 1 on P processes, its
                 checkpoint is continued on Q to t = 2 (`mesotherm restart`), and the final state is
                 the uninterrupted serial run's to t = 2 (RMS below 1e-6 of the spread; see
                 RESTART_TOLERANCE); the continued file's frames carry on the first part's times,
                 steps and energy accounting. P or Q = 1 is the plain program, without mpirun.
  same-bits-npP  the same case twice on P processes: every dataset and attribute of the two outputs
                 and the two checkpoints is the same to the bit (except the wall-clock timings, named
                 in SKIPPED_ATTRIBUTES).
  readers-np2    `mpirun -np 2 mesotherm run tests/output/small-3d.toml`: ParaView's default reader
                 (pvbatch, through tests/output/check_paraview.py's comparison) reads the XDMF sidecars
                 of the output and its checkpoint, and MDAnalysis (tests/output/check_mdanalysis.py's
                 comparison) reads both files, every frame as h5py reads them.
  signal-term-mpirun, signal-int-mpirun, signal-term-ranks
                 SIGTERM or SIGINT to mpirun (or SIGTERM to every mesotherm process, as `pkill -TERM -x
                 mesotherm` does) during a long run on 2 processes: every process ends, the exit statuses
                 are the documented ones (docs/scaling.md, "Failures are collective"), one stop report,
                 one checkpoint of the stopped state, the output file finished, and the checkpoint
                 continues on 2 processes.
"""
import importlib.util
import os
import re
import shutil
import signal
import subprocess
import sys
import time

import h5py
import numpy as np

from check_cli_runs import frames_in  # the same frame count of a file being written

HERE = os.path.dirname(os.path.abspath(__file__))
CASE = os.path.join(HERE, "hot-floor.toml")
OUTPUT_CHECKS = os.path.join(os.path.dirname(HERE), "output")

# Restart P -> Q against the uninterrupted serial run. The restarted integrator begins afresh
# (CVODE BDF at order 1 with a new step-size history), so its steps after t = 1 are not the
# uninterrupted run's (231 against 213 for 2 -> 1) and the two agree only to their integration errors,
# which rtol = 1e-9 and atol = 1e-10 (the case's) bound per step; in this viscous, contracting flow
# they do not grow much over the second half. Different process counts add only rounding (the
# reductions' order). 1e-6 of the spread is the bound the other MPI tests use (mpi.cli_*): two
# orders of magnitude above the measured temperatures, and a temperature kicked by 1e-4 in one
# particle of 192 in the checkpoint fails it (1e-5).
RESTART_TOLERANCE = 1e-6  # measured 1e-11 .. 3e-11 (positions), 1.5e-9 .. 5e-9 (temperatures)
# The energy supplied through the boundaries (reservoir heat + prescribed and external work, over
# the energy change H(2) - H(0)) integrates the boundary power along each run's own steps, so the
# restart's step sequence shows in it more than in the state: measured 2e-8 .. 1.3e-7.
ENERGY_TOLERANCE = 1e-5

# Same P twice, to the bit. Left out, because they legitimately differ from run to run:
#  - /parameters/solver attributes ending in "_seconds" (jacobian_seconds, jacobian_product_seconds,
#    linear_solve_seconds, preconditioner_solve_seconds, rhs_seconds, total_seconds): wall-clock
#    timings of the solver's phases. The solver's counts beside them are compared.
#  - HDF5's own object modification times in the object headers: not data (h5py does not show them),
#    which is why the files are compared dataset by dataset and not byte by byte.
# Everything else (/h5md, /particles, /observables, /parameters/case, the solver's counts) must be
# equal. The two runs write into two directories under the same file name, so that the case text
# stored in /parameters/case (which holds run.output) is the same.
SKIPPED_ATTRIBUTES = re.compile(r"^/parameters/solver@.*_seconds$")


def fail(message):
    print("check_process_counts: FAIL: " + message)
    sys.exit(1)


def run(command, cwd=None, timeout=300):
    result = subprocess.run(command, capture_output=True, text=True, timeout=timeout, cwd=cwd)
    if result.returncode != 0:
        fail(f"exit {result.returncode}: {' '.join(command)}\n{result.stdout}\n{result.stderr}")
    return result.stdout


def on(mpiexec, processes, *arguments):
    """The command on that many processes: the plain program for 1, mpirun otherwise."""
    if processes == 1:
        return list(arguments)
    return [mpiexec, "--allow-run-as-root", "--oversubscribe", "-np", str(processes), *arguments]


def checkpoint_of(path):
    return path[:-len(".h5")] + ".checkpoint.h5"


def clean(*paths):
    for path in paths:
        for stale in (path, checkpoint_of(path), path[:-3] + ".xmf", checkpoint_of(path)[:-3] + ".xmf"):
            if os.path.exists(stale):
                os.remove(stale)


def relative_rms(a, b):
    spread = np.max(np.ptp(a, axis=0)) if a.ndim == 2 else np.ptp(a)
    return np.sqrt(np.mean((a - b) ** 2)) / spread


OBSERVABLES = ("total_energy", "reservoir_heat", "prescribed_work", "external_work", "dissipated_energy")


def frames(path):
    """Times, steps, final x and T, and the observables' values, of an output file."""
    with h5py.File(path, "r") as f:
        p = f["particles/all"]
        out = {"time": p["position/time"][:], "step": p["position/step"][:], "x": p["position/value"][-1],
               "T": p["temperature/value"][-1]}
        for element in ("velocity", "temperature"):
            if not (np.array_equal(p[element]["time"][:], out["time"]) and
                    np.array_equal(p[element]["step"][:], out["step"])):
                fail(f"{path}: {element}'s frames are not position's")
        for name in OBSERVABLES:
            o = f["observables"][name]
            if not (np.array_equal(o["time"][:], out["time"]) and np.array_equal(o["step"][:], out["step"])):
                fail(f"{path}: observable {name}'s frames are not the particles'")
            out[name] = o["value"][:]
        return out


# --- restart P -> Q ------------------------------------------------------------------------------

def check_restart(mesotherm, mpiexec, work, P, Q):
    reference, first, continued = (os.path.join(work, name + ".h5") for name in ("uninterrupted", "first", "continued"))
    clean(reference, first, continued)
    run([mesotherm, "run", CASE, "-o", reference, "--quiet"])
    run(on(mpiexec, P, mesotherm, "run", CASE, "-o", first, "--set", "run.t_end=1.0", "--quiet"))
    summary = run(on(mpiexec, Q, mesotherm, "restart", checkpoint_of(first), "--t-end", "2.0", "-o", continued,
                     "--quiet"))
    if Q > 1 and f"{Q} MPI processes" not in summary:
        fail(f"the restart did not run on {Q} processes:\n{summary}")

    u, a, b = frames(reference), frames(first), frames(continued)
    with h5py.File(checkpoint_of(first), "r") as f:
        saved_time = f["particles/all/position/time"][-1]
        saved_step = f["particles/all/position/step"][-1]
    failures = []
    # The frames carry on: the continued file starts with the checkpoint's frame (t = 1 and its step),
    # then the frame times of the uninterrupted run after t = 1, at increasing steps.
    if not (saved_time == a["time"][-1] == 1.0 and saved_step == a["step"][-1]):
        failures.append(f"the checkpoint (t = {saved_time}, step {saved_step}) is not the first part's last frame "
                        f"(t = {a['time'][-1]}, step {a['step'][-1]})")
    if not (b["time"][0] == saved_time and b["step"][0] == saved_step):
        failures.append(f"the continued file starts at t = {b['time'][0]}, step {b['step'][0]}; "
                        f"the checkpoint is at t = {saved_time}, step {saved_step}")
    if not np.array_equal(b["time"], u["time"][u["time"] >= 1.0]):
        failures.append(f"frame times {list(b['time'])}, the uninterrupted run's from t = 1: {list(u['time'])}")
    if not np.all(np.diff(np.r_[a["step"], b["step"][1:]]) > 0):
        failures.append(f"steps do not increase across the restart: {list(a['step'])} then {list(b['step'])}")
    # The energy accounting carries on too: the continued file's first frame holds the first part's
    # last values (the same state, its energy summed in another order on Q processes: 1e-12).
    for name in OBSERVABLES:
        was, now = a[name][-1], b[name][0]
        if not abs(now - was) <= 1e-12 * max(1.0, abs(was)):
            failures.append(f"{name} jumps across the restart: {was!r} -> {now!r}")
    errors = {"positions": relative_rms(u["x"], b["x"]), "temperatures": relative_rms(u["T"], b["T"])}
    supplied = lambda r: r["reservoir_heat"][-1] + r["prescribed_work"][-1] + r["external_work"][-1]
    errors["energy supplied"] = abs(supplied(u) - supplied(b)) / abs(u["total_energy"][-1] - u["total_energy"][0])
    limits = {"positions": RESTART_TOLERANCE, "temperatures": RESTART_TOLERANCE, "energy supplied": ENERGY_TOLERANCE}
    print(f"restart {P} -> {Q}: frames t = {list(a['time'])} (steps {list(a['step'])}) then t = {list(b['time'])} "
          f"(steps {list(b['step'])}); against the uninterrupted run: " +
          ", ".join(f"{name} {value:.3g} (limit {limits[name]})" for name, value in errors.items()))
    failures += [f"{name} differ from the uninterrupted run's by {value:.3g} (limit {limits[name]})"
                 for name, value in errors.items() if not value < limits[name]]
    if failures:
        fail("; ".join(failures))


# --- same P, same bits ---------------------------------------------------------------------------

def contents(path):
    """Every object, dataset and attribute of a file: {"/a/b": bytes, "/a/b@attr": bytes}."""
    found = {}

    def attributes(name, obj):
        for key, value in obj.attrs.items():
            found[f"{name}@{key}"] = (np.asarray(value).dtype.str, np.asarray(value).shape, np.asarray(value).tobytes())

    with h5py.File(path, "r") as f:
        attributes("/", f)

        def visit(name, obj):
            name = "/" + name
            if isinstance(obj, h5py.Dataset):
                value = obj[()]
                found[name] = (obj.dtype.str, obj.shape, np.asarray(value).tobytes())
            else:
                found[name] = ("group",)
            attributes(name, obj)
        f.visititems(visit)
    return {key: value for key, value in found.items() if not SKIPPED_ATTRIBUTES.match(key)}


def check_same_bits(mesotherm, mpiexec, work, P):
    compared = []
    runs = []
    for label in ("first", "second"):
        directory = os.path.join(work, label)
        shutil.rmtree(directory, ignore_errors=True)
        os.makedirs(directory)
        summary = run(on(mpiexec, P, mesotherm, "run", CASE, "-o", "run.h5", "--quiet"), cwd=directory)
        if P > 1 and f"{P} MPI processes" not in summary:
            fail(f"the run did not use {P} processes:\n{summary}")
        runs.append(directory)
    for name in ("run.h5", "run.checkpoint.h5"):
        first, second = (contents(os.path.join(directory, name)) for directory in runs)
        if sorted(first) != sorted(second):
            fail(f"{name}: the two runs hold different objects: {sorted(set(first) ^ set(second))}")
        differ = [key for key in first if first[key] != second[key]]
        if differ:
            fail(f"{name}: two runs on {P} processes differ in {differ}")
        must_cover = [key for key in first if key.startswith(("/particles/", "/observables/"))
                      and not key.count("@") and first[key][0] != "group"]
        compared.append(f"{name}: {len(first)} datasets and attributes ({len(must_cover)} datasets under /particles "
                        f"and /observables)")
    print(f"same bits on {P} processes: " + "; ".join(compared))


# --- ParaView and MDAnalysis read an MPI run ------------------------------------------------------

def check_paraview_module():
    """tests/output/check_paraview.py's functions (pvbatch command, Xvfb, the frame-by-frame
    comparison), as a namespace (its main() runs only as a script)."""
    path = os.path.join(OUTPUT_CHECKS, "check_paraview.py")
    spec = importlib.util.spec_from_file_location("check_paraview", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return vars(module)


def check_readers(mesotherm, mpiexec, work):
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    h5 = os.path.join(work, "small-3d.h5")
    summary = run(on(mpiexec, 2, mesotherm, "run", os.path.join(OUTPUT_CHECKS, "small-3d.toml"), "-o", h5, "--quiet",
                     "--set", "run.forces=true", "--set", "run.fields=[]"))
    if "2 MPI processes" not in summary:
        fail(f"the run did not use 2 processes:\n{summary}")

    sys.path.insert(0, OUTPUT_CHECKS)
    import warnings
    warnings.simplefilter("ignore")  # MDAnalysis 2.4 imports deprecated modules
    import check_mdanalysis
    check_mdanalysis.compare(h5, 3, forces=True)
    check_mdanalysis.compare(checkpoint_of(h5), 1, forces=False)
    check_mdanalysis.checks.exit_if_failed("MDAnalysis on an MPI run's output")
    print("MDAnalysis reads the 2-process output and checkpoint as h5py does")

    paraview = check_paraview_module()
    server = paraview["start_a_display"]()
    try:
        pvbatch = paraview["pvbatch_command"]()
        for stem in ("small-3d", "small-3d.checkpoint"):
            xmf, png, npz = (os.path.join(work, stem + suffix) for suffix in (".xmf", ".png", ".npz"))
            for attempt in range(3):  # pvbatch under Xvfb now and then aborts creating its window
                result = subprocess.run(pvbatch + [os.path.join(OUTPUT_CHECKS, "paraview_read.py"), xmf, png, npz],
                                        stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
                if result.returncode >= 0 or "CreateAWindow" not in result.stdout:
                    break
            if result.returncode != 0 or not os.path.exists(npz):
                print(result.stdout[-3000:])
                fail(f"pvbatch failed on {xmf} (exit {result.returncode})")
            paraview["compare"](os.path.join(work, stem + ".h5"), npz, [])
    finally:
        if server is not None:
            server.terminate()
            server.wait()
    print("ParaView's default reader reads the 2-process sidecars as h5py does")


# --- a signal stops every process ---------------------------------------------------------------

def children(pid):
    try:
        with open(f"/proc/{pid}/task/{pid}/children") as f:
            return [int(word) for word in f.read().split()]
    except OSError:
        return []


def alive(pid):
    try:
        with open(f"/proc/{pid}/stat") as f:
            return f.read().split(")")[-1].split()[0] != "Z"
    except OSError:
        return False


# What docs/scaling.md ("Failures are collective") says a user sees: the stop report naming the
# signal the processes received, and mpirun's exit status.
#   signal to mpirun: Open MPI's mpirun answers SIGTERM and SIGINT alike by sending SIGTERM to every
#   process, so they report SIGTERM; their status 143 is then reported by mpirun as 1.
#   SIGTERM to every process: each exits 143 and mpirun passes that status on.
EXPECTED = {"signal-term-mpirun": ("SIGTERM", 1), "signal-int-mpirun": ("SIGTERM", 1),
            "signal-term-ranks": ("SIGTERM", 143)}


def check_signal(mesotherm, mpiexec, work, mode):
    output = os.path.join(work, mode + ".h5")
    continued = os.path.join(work, mode + "-continued.h5")
    clean(output, continued)
    # heat.closure = "paper" lets the hot floor heat the slab for ever: a run of 1000 time units
    # outlasts any test; it is stopped after its second frame.
    command = on(mpiexec, 2, mesotherm, "run", CASE, "-o", output, "--set", "run.t_end=1000",
                 "--set", 'heat.closure="paper"', "--quiet")
    process = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 240
    ranks = []
    while frames_in(output) < 2 or len(ranks) < 2:
        if process.poll() is not None or time.time() > deadline:
            process.kill()
            fail(f"the run ended or stalled before its second frame: {process.communicate()}")
        ranks = [pid for pid in children(process.pid) if os.path.basename(os.readlink(f"/proc/{pid}/exe")) ==
                 os.path.basename(os.path.realpath(mesotherm))] if alive(process.pid) else []
        time.sleep(0.1)
    if mode == "signal-term-ranks":
        for pid in ranks:
            os.kill(pid, signal.SIGTERM)
    else:
        process.send_signal(signal.SIGINT if mode == "signal-int-mpirun" else signal.SIGTERM)
    try:
        out, err = process.communicate(timeout=120)
    except subprocess.TimeoutExpired:
        process.kill()
        fail(f"mpirun had not ended 120 s after the signal: {process.communicate()}")
    # mpirun may return while a rank is still exiting (under the sanitizers the leak check at exit
    # takes seconds): every rank must be gone soon after, not at the same instant.
    gone_by = time.time() + 30
    left = [pid for pid in ranks if alive(pid)]
    while left and time.time() < gone_by:
        time.sleep(0.1)
        left = [pid for pid in left if alive(pid)]
    if left:
        fail(f"processes {left} still run 30 s after mpirun ended")

    name, status = EXPECTED[mode]
    failures = []
    if process.returncode != status:
        failures.append(f"mpirun exited {process.returncode}, docs/scaling.md says {status}")
    reports = re.findall(r"mesotherm: stopped by (\w+) at t = (\S+); continue with: mesotherm restart (\S+)", err)
    if len(reports) != 1 or reports[0][0] != name:
        failures.append(f"expected one report 'stopped by {name}', found {reports}")
    if failures:
        fail("; ".join(failures) + f"\nstdout:\n{out}\nstderr:\n{err}")
    reported_time, checkpoint = float(reports[0][1]), reports[0][2]
    if checkpoint != checkpoint_of(output):
        fail(f"the report names the checkpoint {checkpoint}, expected {checkpoint_of(output)}")
    if not os.path.exists(checkpoint):
        fail(f"no checkpoint {checkpoint} after the stop")
    leftovers = [f for f in os.listdir(work) if f.startswith(mode) and f not in
                 (mode + ".h5", mode + ".xmf", mode + ".checkpoint.h5", mode + ".checkpoint.xmf")]
    if leftovers:
        fail(f"files besides the output and one checkpoint: {leftovers}")
    with h5py.File(output, "r") as f:
        if "solver" not in f["parameters"]:
            fail("the stopped run's file was not finished (no /parameters/solver)")
        last_frame = f["particles/all/position/time"][-1]
        frame_steps = f["particles/all/position/step"][:]
    with h5py.File(checkpoint, "r") as f:
        saved = f["particles/all/position/time"][:]
        saved_step = f["particles/all/position/step"][-1]
        x = f["particles/all/position/value"][-1]
    # One checkpoint of the stopped state: one frame, at the reported time, at or after the last frame
    # (the stop is agreed between advances, four per frame, so it lies before the next frame).
    if not (len(saved) == 1 and abs(saved[0] - reported_time) <= 1e-6 * max(1.0, abs(saved[0])) and
            last_frame <= saved[0] < last_frame + 0.5 and saved_step >= frame_steps[-1] and
            x.shape[0] == 192 and np.isfinite(x).all()):
        fail(f"bad checkpoint: times {list(saved)}, step {saved_step}, reported t = {reported_time}, "
             f"last frame t = {last_frame} (step {frame_steps[-1]}), {x.shape[0]} particles")
    # Restartable: half a frame further on 2 processes, starting from the checkpoint's step.
    run(on(mpiexec, 2, mesotherm, "restart", checkpoint, "--t-end", repr(float(saved[0]) + 0.5), "-o", continued,
           "--quiet"))
    c = frames(continued)
    if not (c["time"][0] == saved[0] and c["step"][0] == saved_step and c["step"][-1] > saved_step):
        fail(f"the restart's frames t = {list(c['time'])}, steps {list(c['step'])} do not carry on from the "
             f"checkpoint (t = {saved[0]}, step {saved_step})")
    print(f"{mode}: both processes ({ranks}) ended, mpirun exit {process.returncode}, 'stopped by {name} at "
          f"t = {reported_time}', one checkpoint (step {saved_step}), file finished, restart continues to "
          f"t = {c['time'][-1]}")


def main():
    mesotherm, mpiexec, work, mode = sys.argv[1:5]
    mesotherm, work = os.path.abspath(mesotherm), os.path.abspath(work)  # the runs change directory
    os.makedirs(work, exist_ok=True)
    restart = re.fullmatch(r"restart-(\d)-(\d)", mode)
    same_bits = re.fullmatch(r"same-bits-np(\d)", mode)
    if restart:
        check_restart(mesotherm, mpiexec, work, int(restart.group(1)), int(restart.group(2)))
    elif same_bits:
        check_same_bits(mesotherm, mpiexec, work, int(same_bits.group(1)))
    elif mode == "readers-np2":
        check_readers(mesotherm, mpiexec, work)
    elif mode in EXPECTED:
        check_signal(mesotherm, mpiexec, work, mode)
    else:
        fail(f"unknown mode {mode}")


if __name__ == "__main__":
    main()
