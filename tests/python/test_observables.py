"""Observables from Python: run.observables as ObservableSpec, and a run's per-group, plane and
region observables read back through H5mdReader (docs/output.md, "Observables")."""
import pytest

import mesotherm

CASE = """
[system]
lattice = "hex"
cells = [5, 4]
boundary = ["periodic", "free"]
temperature = 0.05
[potential]
mixing = "constant"
alpha = 1.0
[[group]]
name = "all"
velocity = [0.25, 0.0]
[run]
t_end = 8.0
output_interval = 4.0
observables = [{name = "across", kind = "mass_flux", axis = "x", at = 2.3},
               {name = "melt", kind = "molten_fraction", region = {lo = [1.0]}}]
"""


def test_case_observables_are_specs(tmp_path):
    path = tmp_path / "slide.toml"
    path.write_text(CASE)
    case = mesotherm.load_case(path)
    flux, melt = case.run.observables
    assert (flux.name, flux.kind, flux.axis, flux.at) == ("across", "mass_flux", 0, 2.3)
    assert melt.kind == "molten_fraction" and melt.lo[0] == 1.0 and melt.hi[0] > 1e299
    spec = mesotherm.ObservableSpec()
    with pytest.raises(ValueError):
        spec.kind = "flux"
    assert mesotherm.RunOptions().observables == []


def test_run_writes_them(tmp_path):
    path = tmp_path / "slide.toml"
    path.write_text(CASE)
    output = tmp_path / "slide.h5"
    mesotherm.run_case(path, output=output)
    reader = mesotherm.H5mdReader(output)
    names = reader.observable_names
    assert {"across", "melt", "all.count", "all.force_x", "all.work", "all.heat", "all.mean_temperature",
            "all.mean_velocity_x"} <= set(names)
    steps, times, values = reader.observable("across")
    assert list(values) == [0.0, 8.0, 16.0]  # rho v A t: 40 particles / edge 5 * 0.25 * t
    assert reader.observable("all.count")[2][-1] == 40.0
    assert reader.observable("melt")[2][-1] == 0.0  # a cold crystal
