"""ctest check: the observables of a run as h5py, `mesotherm info` and scripts/plot-observables see them.

Runs tests/output/observables-2d.toml (a held, hot wall under a pushed block, a plane and a
region) with the mesotherm CLI and checks that every observable is an H5MD element
/observables/<name> with step, time and value of one entry per frame and the unit its quantity
has; that the groups' values are what the state in the same file gives (count, mean temperature
and velocity, the molten fraction of the held hot wall); that `mesotherm info` lists each with
its last value; that the XDMF sidecar names no observable; and that the plot command draws them.
    check_observables.py MESOTHERM_CLI WORK_DIR
"""
import os
import subprocess
import sys

import h5py
import numpy
from requirements import Requirements

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.dirname(os.path.dirname(HERE))
checks = Requirements("check_observables")
require = checks.require

UNITS = {"force_x": "V0 r0-1", "force_y": "V0 r0-1", "work": "V0", "heat": "V0", "mean_temperature": "theta",
         "mean_velocity_x": "r0 tau-1", "mean_velocity_y": "r0 tau-1", "count": None}


def text(value):
    return value.decode() if isinstance(value, bytes) else (None if value is None else str(value))


def check_file(path):
    with h5py.File(path, "r") as f:
        frames = len(f["particles/all/position/step"])
        observables = f["observables"]
        for group in ("wall", "top"):
            for quantity, unit in UNITS.items():
                name = f"{group}.{quantity}"
                require(name in observables, f"/observables/{name} is missing")
                if name not in observables:
                    continue
                element = observables[name]
                require(sorted(element) == ["step", "time", "value"], f"{name}: holds {sorted(element)}")
                require(element["value"].shape == (frames,) and element["step"].shape == (frames,),
                        f"{name}: {element['value'].shape} values for {frames} frames")
                require(text(element["value"].attrs.get("unit")) == unit,
                        f"{name}: unit {element['value'].attrs.get('unit')!r}, expected {unit!r}")
                require(numpy.array_equal(element["step"][()], f["particles/all/position/step"][()]),
                        f"{name}: its steps are not the frames' steps")
        members = f["particles/all/position/value"][0][:, 1] <= 0.5
        T = f["particles/all/temperature/value"][()]
        v = f["particles/all/velocity/value"][()]
        value = lambda name: observables[name]["value"][()]
        require(numpy.all(value("wall.count") == members.sum()), f"wall.count {value('wall.count')}, {members.sum()} members")
        require(numpy.allclose(value("wall.mean_temperature"), 0.9, rtol=0, atol=1e-12), "the held wall is not at 0.9")
        top = ~members & (f["particles/all/position/value"][0][:, 1] >= 5.5)
        require(numpy.allclose(value("top.mean_temperature"), T[:, top].mean(axis=1), rtol=1e-12, atol=0),
                "top.mean_temperature is not the mean of its particles' temperatures")
        require(numpy.allclose(value("top.mean_velocity_x"), v[:, top, 0].mean(axis=1), rtol=1e-10, atol=1e-14),
                "top.mean_velocity_x is not the mean of its particles' velocities")
        require(numpy.all(value("bottom_molten") == 1.0), f"the wall at 0.9 > Tm is not molten: {value('bottom_molten')}")
        require(value("across")[0] == 0.0 and numpy.all(numpy.round(value("across")) == value("across")),
                f"the mass flux of unit masses is not a whole number from 0: {value('across')}")
        require(value("top.force_y")[0] < -0.99, f"at the start the top row feels its load: {value('top.force_y')[0]}")
        return {name: observables[name]["value"][-1] for name in observables}


def main():
    mesotherm, work = sys.argv[1:3]
    os.makedirs(work, exist_ok=True)
    output = os.path.join(work, "pushed-block.h5")
    subprocess.run([mesotherm, "run", os.path.join(HERE, "observables-2d.toml"), "-o", output, "--quiet"],
                   check=True, capture_output=True)
    last = check_file(output)
    info = subprocess.run([mesotherm, "info", output], check=True, capture_output=True, text=True).stdout
    listed = {}
    for line in info.split("observables (last value)\n", 1)[-1].split("solver statistics")[0].splitlines():
        words = line.split()
        if len(words) == 2:
            listed[words[0]] = float(words[1])
    for name, value in last.items():
        require(name in listed and abs(listed[name] - value) <= 1e-9 * max(1.0, abs(value)),
                f"mesotherm info lists {name} as {listed.get(name)}, the file holds {value}")
    with open(output.replace(".h5", ".xmf")) as sidecar:
        xmf = sidecar.read()
    require(":/observables" not in xmf and "wall." not in xmf, "the XDMF sidecar names an observable")
    picture = os.path.join(work, "observables.png")
    if os.path.exists(picture):
        os.remove(picture)
    plotted = subprocess.run(["/usr/bin/python3", os.path.join(SOURCE, "scripts", "plot-observables"), output,
                              "--out", picture], capture_output=True, text=True)
    require(plotted.returncode == 0 and os.path.getsize(picture) > 10000 and f"{len(last)} observables" in plotted.stdout,
            f"scripts/plot-observables failed: {plotted.stdout} {plotted.stderr}")
    checks.exit_if_failed("requirements failed")
    print(f"check_observables: {len(last)} observables readable by h5py, listed by info, drawn by plot-observables")


if __name__ == "__main__":
    main()
