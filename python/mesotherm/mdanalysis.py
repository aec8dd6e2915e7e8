"""Open a mesotherm H5MD trajectory or checkpoint with MDAnalysis (3D only):

    import mesotherm.mdanalysis
    u = mesotherm.mdanalysis.universe("run.h5")
    for ts in u.trajectory:
        ts.time, ts.dimensions, u.atoms.positions, ts.velocities, ts.data["total_energy"]

This file needs only MDAnalysis and h5py (it can be copied on its own and imported as
`mdanalysis`; as part of the package, importing it also loads the compiled module). MDAnalysis'
own H5MD reader
does the reading; this adds what it lacks for mesotherm's files: the atoms (an H5MD file has no
topology; the Universe gets N atoms with the file's masses) and mesotherm's reduced unit names,
which MDAnalysis 2.4 refuses even when told not to convert (`convert_units=False` is kept:
values stay in r0, tau, V0; u.trajectory.units names them). See docs/output.md.
"""

import h5py
import MDAnalysis
from MDAnalysis.coordinates.H5MD import H5MDReader

#: The `unit` attributes mesotherm writes on what MDAnalysis reads (docs/output.md, Units).
REDUCED_UNITS = {"time": "tau", "length": "r0", "velocity": "r0 tau-1", "force": "V0 r0-1"}


class ReducedUnitsH5MDReader(H5MDReader):
    """MDAnalysis' H5MD reader that also accepts mesotherm's reduced unit names (never converted)."""

    # Keyed by str and by bytes: h5py returns mesotherm's fixed-length string attributes as bytes.
    _unit_translation = {kind: {**table, REDUCED_UNITS[kind]: REDUCED_UNITS[kind],
                                REDUCED_UNITS[kind].encode(): REDUCED_UNITS[kind]}
                         for kind, table in H5MDReader._unit_translation.items()}


def universe(path):
    """An MDAnalysis Universe of the 3D mesotherm H5MD file at `path`: one atom per particle
    (masses from /particles/all/mass), every frame with positions (wrapped into the box on
    periodic axes, as stored), velocities, forces when stored, the box, time and step, and the
    /observables of that frame in ts.data. Raises ValueError for a 2D file (use h5py)."""
    with h5py.File(path, "r") as f:
        dimension = int(f["particles/all/box"].attrs["dimension"])
        masses = f["particles/all/mass"][()]
    if dimension != 3:
        raise ValueError("%s: MDAnalysis reads 3D boxes only, this file is %dD (read it with h5py, "
                         "docs/output.md)" % (path, dimension))
    result = MDAnalysis.Universe.empty(len(masses), trajectory=False)
    result.add_TopologyAttr("masses", masses)
    result.load_new(path, format=ReducedUnitsH5MDReader, convert_units=False)
    return result
