"""ctest check: mesotherm's trajectories and checkpoints meet the H5MD 1.1 specification.

Runs the small cases of this directory with the mesotherm CLI and checks with h5py what the
H5MD 1.1 spec (https://h5md.nongnu.org/h5md.html) requires of the /h5md metadata, the box, the
time-dependent particle elements, their units and images, and /observables.
    check_h5md.py MESOTHERM_CLI WORK_DIR
"""
import getpass
import math
import os
import shutil
import subprocess
import sys

import tomllib

import h5py
import numpy
from requirements import Requirements

HERE = os.path.dirname(os.path.abspath(__file__))
checks = Requirements("check_h5md")
require = checks.require


def text(value):
    return value.decode() if isinstance(value, bytes) else str(value)


def check_metadata(f, where, author):
    h5md = f["h5md"]
    version = h5md.attrs.get("version")
    require(version is not None and numpy.issubdtype(version.dtype, numpy.integer) and list(version) == [1, 1],
            where + ": /h5md version must be the integer pair [1, 1]")
    require("author" in h5md and text(h5md["author"].attrs.get("name", b"")) == author,
            where + ": /h5md/author name must be %r, is %r" % (author, h5md["author"].attrs.get("name")))
    creator = h5md.get("creator")
    require(creator is not None and text(creator.attrs.get("name", b"")) == "mesotherm"
            and len(text(creator.attrs.get("version", b""))) > 0,
            where + ": /h5md/creator needs name and version")


def check_time_dependent(group, where, unit, integer=False):
    for name in ("step", "time", "value"):
        require(isinstance(group.get(name), h5py.Dataset), "%s: %s/%s missing" % (where, group.name, name))
    step, time, value = group["step"], group["time"], group["value"]
    require(numpy.issubdtype(step.dtype, numpy.integer) and step.ndim == 1, where + ": step must be int[F]")
    require(numpy.issubdtype(time.dtype, numpy.floating) and time.shape == step.shape,
            where + ": time must be float[F] like step")
    require(value.shape[0] == step.shape[0], where + ": value must have F entries")
    require(numpy.all(numpy.diff(step[:]) > 0), where + ": steps must increase")
    require(numpy.issubdtype(value.dtype, numpy.integer if integer else numpy.floating),
            where + ": value has type " + str(value.dtype))
    require(text(time.attrs.get("unit", b"")) == "tau", where + ": time needs unit 'tau'")
    if unit is not None:
        require(text(value.attrs.get("unit", b"")) == unit,
                "%s: %s/value needs unit %r, has %r" % (where, group.name, unit, value.attrs.get("unit")))
    return step[:], time[:], value


def expected_times(case):
    """The frame times the case asks for, from its own [run] t_end and output_interval (not from
    the file): t = 0, then every output_interval, the last one at t_end (src/run/run.cpp)."""
    with open(os.path.join(HERE, case + ".toml"), "rb") as f:
        run = tomllib.load(f)["run"]
    t_end, interval = float(run["t_end"]), float(run["output_interval"])
    frames = math.ceil(t_end / interval - 1e-9)
    return numpy.array([0.0] + [min(t_end, k * interval) for k in range(1, frames + 1)])


def check_particles(f, where, frames_expected, times_expected=None):
    particles = f["particles/all"]
    box = particles["box"]
    dimension = box.attrs.get("dimension")
    require(dimension is not None and dimension.shape == () and numpy.issubdtype(dimension.dtype, numpy.integer)
            and int(dimension) in (2, 3), where + ": box dimension must be a scalar integer 2 or 3")
    dim = int(dimension)
    boundary = [text(b) for b in box.attrs["boundary"]]
    require(len(boundary) == dim and all(b in ("periodic", "none") for b in boundary),
            where + ": box boundary must hold 'periodic' or 'none' per axis")
    lower = box["lower_corner"][:]
    upper = box["upper_corner"][:]
    require(lower.shape == (dim,) and upper.shape == (dim,) and numpy.all(upper > lower),
            where + ": the fixed corners (mesotherm extension) must be float[D], upper > lower")
    for corner in ("lower_corner", "upper_corner"):
        require(text(box[corner].attrs.get("unit", b"")) == "r0", where + ": box %s needs unit 'r0'" % corner)
    # Time-dependent edges (the form MDAnalysis reads): a D x D matrix per frame, rows the edge vectors.
    edge_step, edge_time, edges = check_time_dependent(box["edges"], where, "r0")
    require(edges.shape[1:] == (dim, dim), where + ": box edges/value must be [F][D][D]")
    require(numpy.array_equal(edges[:], numpy.broadcast_to(numpy.diag(upper - lower), edges.shape)),
            where + ": box edges must be diag(upper_corner - lower_corner) in every frame")
    edges = upper - lower

    step, time, position = check_time_dependent(particles["position"], where, "r0")
    require(numpy.array_equal(edge_step, step) and numpy.array_equal(edge_time, time),
            where + ": box edges must have the steps and times of position")
    frames, n = position.shape[0], position.shape[1]
    require(frames == frames_expected, "%s: %d frames, expected %d" % (where, frames, frames_expected))
    if times_expected is not None:
        require(numpy.array_equal(time, times_expected),
                "%s: frame times %s, expected %s" % (where, list(time), list(times_expected)))
    require(position.shape == (frames, n, dim), where + ": position/value must be [F][N][D]")
    for name, unit in (("velocity", "r0 tau-1"), ("temperature", "theta")):
        s, t, value = check_time_dependent(particles[name], where, unit)
        require(numpy.array_equal(s, step) and numpy.array_equal(t, time), where + ": %s steps differ" % name)
        require(value.shape[:2] == (frames, n), where + ": %s/value must start [F][N]" % name)
    require(particles["mass"].shape == (n,) and text(particles["mass"].attrs.get("unit", b"")) == "m0",
            where + ": mass must be float[N] with unit 'm0'")

    periodic = numpy.array([b == "periodic" for b in boundary])
    x = position[:]
    if periodic.any():
        require("image" in particles, where + ": a periodic box needs the image element")
        s, t, image = check_time_dependent(particles["image"], where, None, integer=True)
        require(numpy.array_equal(s, step) and image.shape == (frames, n, dim), where + ": image must match position")
        image = image[:]
        inside = (x[:, :, periodic] >= lower[periodic]) & (x[:, :, periodic] < upper[periodic])
        require(inside.all(), where + ": positions on periodic axes must lie in [lower_corner, upper_corner)")
        require(not image[:, :, ~periodic].any(), where + ": image must be 0 on non-periodic axes")
    else:
        require("image" not in particles, where + ": image without a periodic axis")


def check_observables(f, where, at_least):
    observables = f["observables"]
    names = sorted(observables)
    require(len(names) >= at_least and "total_energy" in names,
            "%s: /observables holds %s, expected total_energy and more" % (where, names))
    for name in names:
        check_time_dependent(observables[name], where, observable_unit(name))


def observable_unit(name):
    """The unit of /observables/<name>: energies V0, a group's `<group>.<quantity>` its own (docs/output.md)."""
    if "." not in name:
        return "V0"
    quantity = name.rsplit(".", 1)[1]
    units = {"work": "V0", "heat": "V0", "mean_temperature": "theta", "count": None}
    if quantity.startswith("force_"):
        return "V0 r0-1"
    if quantity.startswith("mean_velocity_"):
        return "r0 tau-1"
    return units[quantity]


def run(cli, case, h5, *extra):
    subprocess.run([cli, "run", os.path.join(HERE, case + ".toml"), "--output", h5] + list(extra), check=True,
                   stdout=subprocess.DEVNULL)


def main():
    cli, work = sys.argv[1], sys.argv[2]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    login = os.environ.get("USER") or getpass.getuser()
    runs = [("small-2d", login, []), ("small-3d", "Ada Lovelace", ["--set", 'run.author="Ada Lovelace"'])]
    for case, author, extra in runs:
        h5 = os.path.join(work, case + ".h5")
        run(cli, case, h5, *extra)
        times = expected_times(case)
        require(len(times) >= 3, case + ".toml: the case should ask for several frames")
        with h5py.File(h5, "r") as f:
            check_metadata(f, h5, author)
            check_particles(f, h5, len(times), times)
            check_observables(f, h5, 5)
        checkpoint = os.path.join(work, case + ".checkpoint.h5")
        with h5py.File(checkpoint, "r") as f:
            check_metadata(f, checkpoint, author)
            check_particles(f, checkpoint, 1)
            check_observables(f, checkpoint, 5)
    checks.exit_if_failed("requirement(s) not met")
    shutil.rmtree(work)
    print("check_h5md: OK (2D and 3D trajectories and checkpoints)")


main()
