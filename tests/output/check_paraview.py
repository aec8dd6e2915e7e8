"""ctest check: ParaView's default reader opens mesotherm's 2D, 3D and checkpoint sidecars.

Runs the small cases of this directory with the mesotherm CLI, opens every sidecar with pvbatch
(paraview_read.py, all four in one pvbatch) and compares each frame's points, temperature and
velocity arrays, the per-particle fields of [run] fields (2D run) and the time steps with the H5MD
file as h5py reads it. paraview_read.py also renders each sidecar's last frame (Point Gaussian,
coloured by temperature, white background) and fails unless the picture holds the colour map's
colours of the coldest and the hottest particle and the same scene with the particles hidden holds
only the background (docs/output.md, "What the ParaView check verifies").
    check_paraview.py MESOTHERM_CLI WORK_DIR
"""
import json
import os
import shutil
import subprocess
import sys
import time

import h5py
import numpy

HERE = os.path.dirname(os.path.abspath(__file__))


def fail(message):
    print("check_paraview: FAIL: " + message)
    sys.exit(1)


def pvbatch_command():
    pvbatch = shutil.which("pvbatch")
    if pvbatch is None:
        fail("pvbatch not found: install Debian's paraview (scripts/install-deps)")
    return [pvbatch, "--force-offscreen-rendering"]


def start_a_display():
    """Debian's ParaView renders through X: without a display, start a private Xvfb (in its own
    session, stopped by its pid at the end) for every pvbatch call of this check. Returns it."""
    if os.environ.get("DISPLAY"):
        return None
    xvfb = shutil.which("Xvfb")
    if xvfb is None:
        fail("no DISPLAY and no Xvfb: install Debian's xvfb (scripts/install-deps)")
    for number in range(100 + os.getpid() % 400, 1000):
        if os.path.exists("/tmp/.X%d-lock" % number) or os.path.exists("/tmp/.X11-unix/X%d" % number):
            continue
        # -noreset: by default the server resets when its last client leaves and drops the
        # connections that arrive meanwhile; pvbatch closes its capability probe's connection and
        # opens its window's, which then failed ("bad X server connection") in about 1 of 10 runs.
        server = subprocess.Popen([xvfb, ":%d" % number, "-screen", "0", "1024x768x24", "+extension", "GLX",
                                   "-nolisten", "tcp", "-noreset"], stdout=subprocess.DEVNULL,
                                  stderr=subprocess.DEVNULL, start_new_session=True)
        for _ in range(300):  # up to 30 s: a loaded machine starts it slowly
            if os.path.exists("/tmp/.X11-unix/X%d" % number) or server.poll() is not None:
                break
            time.sleep(0.1)
        if server.poll() is None:
            os.environ["DISPLAY"] = ":%d" % number
            return server
    fail("could not start Xvfb")


DOCUMENTED_READER = "Xdmf3ReaderS"  # ParaView's default reader for .xmf, as docs/output.md says
OWN_ELEMENTS = ("box", "mass", "position", "image", "velocity", "temperature", "force")
FIELDS = ["phase", "heating_power", "strain_rate", "potential_energy", "density"]  # [run] fields of the 2D run


def compare(h5_path, npz_path, field_names):
    read = numpy.load(npz_path)
    with h5py.File(h5_path, "r") as f:
        position = f["particles/all/position"]
        times = position["time"][:]
        positions = position["value"][:]
        temperatures = f["particles/all/temperature/value"][:]
        velocities = f["particles/all/velocity/value"][:]
        fields = {name: f["particles/all"][name]["value"][:] for name in f["particles/all"] if name not in OWN_ELEMENTS}
    if sorted(fields) != sorted(field_names):
        fail("%s: per-particle fields %s, expected %s" % (h5_path, sorted(fields), sorted(field_names)))
    frames, n, dim = positions.shape
    if str(read["reader"]) != DOCUMENTED_READER:
        fail("%s: ParaView chose the reader %s, docs/output.md names its default %s"
             % (h5_path, read["reader"], DOCUMENTED_READER))
    if len(read["times"]) != frames or (frames > 1 and not numpy.array_equal(read["times"], times)):
        fail("%s: ParaView's time steps %s, the file has %s" % (h5_path, list(read["times"]), list(times)))
    for k in range(frames):
        points = read["points_%d" % k]
        if points.shape != (n, 3):
            fail("%s frame %d: ParaView has %d points, the file %d" % (h5_path, k, len(points), n))
        if not numpy.array_equal(points[:, :dim], positions[k]) or (dim == 2 and points[:, 2].any()):
            fail("%s frame %d: positions differ" % (h5_path, k))
        arrays = [("temperature", temperatures[k]), ("velocity", velocities[k])]
        arrays += [(name, values[k]) for name, values in fields.items()]
        for name, expected in arrays:
            key = "%s_%d" % (name, k)
            if key not in read:
                fail("%s frame %d: ParaView has no '%s' array" % (h5_path, k, name))
            values = read[key][:, :dim] if name == "velocity" else read[key]
            if not numpy.array_equal(values, expected):
                fail("%s frame %d: '%s' differs" % (h5_path, k, name))
    print("check_paraview: %s: %d frames x %d particles read by %s" % (h5_path, frames, n, read["reader"]))


def main():
    server = start_a_display()
    try:
        check_all(sys.argv[1], sys.argv[2])
    finally:
        if server is not None:
            server.terminate()
            server.wait()


def run_pvbatch(pvbatch, sidecars):
    """paraview_read.py on every (xmf, png, npz) in one pvbatch (one start-up). Should pvbatch
    still abort creating its window ("bad X server connection", a signal, before it reads
    anything; see start_a_display), it is retried; a failed check (exit 1) is not."""
    arguments = [path for sidecar in sidecars for path in sidecar]
    for attempt in range(3):
        result = subprocess.run(pvbatch + [os.path.join(HERE, "paraview_read.py")] + arguments,
                                stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        if result.returncode >= 0 or "CreateAWindow" not in result.stdout:
            break
        print("check_paraview: pvbatch aborted creating its window; retrying")
    pictures = [line for line in result.stdout.splitlines() if line.startswith(("picture:", "paraview_read:"))]
    print("\n".join(pictures))
    if result.returncode != 0 or not all(os.path.exists(npz) for _, _, npz in sidecars):
        print(result.stdout[-3000:])
        fail("pvbatch failed on %s (exit %d)" % (" ".join(xmf for xmf, _, _ in sidecars), result.returncode))


def check_all(cli, work):
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    pvbatch = pvbatch_command()
    sidecars, expected_fields = [], []
    for case in ("small-2d", "small-3d"):
        h5 = os.path.join(work, case + ".h5")
        fields = FIELDS if case == "small-2d" else []
        subprocess.run([cli, "run", os.path.join(HERE, case + ".toml"), "--output", h5,
                        "--set", "run.fields=%s" % json.dumps(fields)], check=True, stdout=subprocess.DEVNULL)
        for stem in (case, case + ".checkpoint"):
            sidecars.append(tuple(os.path.join(work, stem + suffix) for suffix in (".xmf", ".png", ".npz")))
            expected_fields.append(fields if stem == case else [])  # checkpoints: none
    run_pvbatch(pvbatch, sidecars)
    for (xmf, _, npz), fields in zip(sidecars, expected_fields):
        compare(xmf[:-len(".xmf")] + ".h5", npz, fields)
    shutil.rmtree(work)
    print("check_paraview: OK")


if __name__ == "__main__":
    main()
