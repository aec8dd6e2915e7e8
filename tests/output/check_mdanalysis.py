"""ctest check: MDAnalysis (Debian's python3-mdanalysis 2.4) reads mesotherm's 3D output.

Runs tests/output/small-3d.toml with forces, opens the trajectory and its checkpoint with the one
documented call, mesotherm.mdanalysis.universe(path), and compares every frame's time, step,
box, positions, velocities, forces, masses and observables with what h5py reads. A 2D file must
be refused with a message pointing at h5py.
    check_mdanalysis.py MESOTHERM_CLI WORK_DIR    (PYTHONPATH: the build's python/ directory)
"""
import os
import shutil
import subprocess
import sys
import warnings

import h5py
import numpy
from requirements import Requirements

warnings.simplefilter("ignore")  # MDAnalysis 2.4 imports deprecated modules (xdrlib, ...)
import mesotherm.mdanalysis  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
checks = Requirements("check_mdanalysis")
require = checks.require


def compare(path, frames_expected, forces):
    u = mesotherm.mdanalysis.universe(path)
    with h5py.File(path, "r") as f:
        particles = f["particles/all"]
        lower = particles["box/lower_corner"][:]
        upper = particles["box/upper_corner"][:]
        steps = particles["position/step"][:]
        times = particles["position/time"][:]
        observables = {name: f["observables"][name]["value"][:] for name in f["observables"]}
        require(len(u.atoms) == particles["mass"].shape[0], path + ": one atom per particle")
        require(numpy.array_equal(u.atoms.masses, particles["mass"][:]), path + ": masses")
        require(u.trajectory.n_frames == frames_expected == len(steps),
                "%s: %d frames read, expected %d" % (path, u.trajectory.n_frames, frames_expected))
        units = {"time": "tau", "length": "r0", "velocity": "r0 tau-1", "force": "V0 r0-1" if forces else None}
        require(u.trajectory.units == units, path + ": units %s" % u.trajectory.units)
        require(u.trajectory.has_forces == forces == ("force" in particles), path + ": forces")
        require(len(observables) >= 5, path + ": observables %s" % sorted(observables))
        seen = 0
        for k, ts in enumerate(u.trajectory):
            seen += 1
            where = "%s frame %d" % (path, k)
            require(ts.time == times[k] and ts.data["step"] == steps[k], where + ": time or step")
            require(numpy.allclose(ts.dimensions, numpy.r_[upper - lower, 90, 90, 90], rtol=1e-6, atol=0),
                    where + ": box %s" % ts.dimensions)
            # MDAnalysis keeps float32 coordinates: equal to the file's doubles rounded to float32.
            read = {"position": ts.positions, "velocity": ts.velocities}
            if forces:
                read["force"] = ts.forces
            for name, values in read.items():
                stored = particles[name]["value"][k].astype(numpy.float32)
                require(numpy.array_equal(values, stored), where + ": " + name)
                if k == frames_expected - 1:  # the run starts at rest; by its end everything moves
                    require(numpy.abs(values).max() > 0, where + ": %s all zero" % name)
            for name, values in observables.items():
                require(ts.data[name] == values[k], where + ": observable " + name)
        require(seen == frames_expected, path + ": iterated %d frames" % seen)


def main():
    cli, work = sys.argv[1], sys.argv[2]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    h5 = os.path.join(work, "small-3d.h5")
    subprocess.run([cli, "run", os.path.join(HERE, "small-3d.toml"), "--output", h5, "--quiet",
                    "--set", "run.forces=true"], check=True, stdout=subprocess.DEVNULL)
    compare(h5, 3, forces=True)
    compare(os.path.join(work, "small-3d.checkpoint.h5"), 1, forces=False)  # checkpoints hold no forces

    # A 2D file (the checkpoint relabelled: cheaper than a 2D run, and universe() looks at the box dimension).
    h5_2d = os.path.join(work, "relabelled-2d.h5")
    shutil.copyfile(os.path.join(work, "small-3d.checkpoint.h5"), h5_2d)
    with h5py.File(h5_2d, "r+") as f:
        f["particles/all/box"].attrs["dimension"] = numpy.int64(2)
    try:
        mesotherm.mdanalysis.universe(h5_2d)
        require(False, h5_2d + ": a 2D file must be refused")
    except ValueError as error:
        require("3D" in str(error) and "h5py" in str(error), h5_2d + ": message %r" % str(error))
    checks.exit_if_failed("check(s) failed")
    shutil.rmtree(work)
    print("check_mdanalysis: MDAnalysis reads the 3D trajectory and checkpoint as h5py does")


if __name__ == "__main__":
    main()
