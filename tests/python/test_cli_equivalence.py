"""A case run from Python (run_case) writes exactly what `mesotherm run` writes: the same
frames, observables and checkpoint, every dataset and attribute of both files equal."""
import subprocess

import h5py
import numpy as np
import pytest

import mesotherm

CASES = {
    "melting-slab.toml": ["system.cells=[8, 6]", "run.t_end=3.0", "run.output_interval=1.0"],
    "viscous-squeeze.toml": ["run.t_end=4.0", "run.output_interval=2.0"],
}


def read_all(path):
    reader = mesotherm.H5mdReader(path)
    frames = [reader.frame(i) for i in range(reader.frame_count)]
    observables = {name: reader.observable(name) for name in reader.observable_names}
    return frames, observables


def h5_contents(path, output):
    """Every dataset (its value) and every attribute of HDF5 file @p path, by name. What may
    differ between two runs of one case is left out or normalised: the wall-clock times among
    the solver statistics (attributes named *_seconds), and the output path in the recorded
    case (/parameters/case names the file it was written to)."""
    contents = {}

    def add(name, obj):
        for key, value in obj.attrs.items():
            if not key.endswith("_seconds"):
                contents[name + "@" + key] = value
        if isinstance(obj, h5py.Dataset):
            value = obj[()]
            if name == "parameters/case":
                value = value.decode().replace(str(output), "OUTPUT")
            contents[name] = value

    with h5py.File(path, "r") as f:
        f.visititems(add)
    return contents


def assert_same_contents(a, b, what):
    assert sorted(a) == sorted(b), what + ": the files hold different datasets or attributes"
    for name in a:
        if isinstance(a[name], np.ndarray) or isinstance(b[name], np.ndarray):
            np.testing.assert_array_equal(a[name], b[name], err_msg=what + ": " + name)
        else:
            assert a[name] == b[name], what + ": " + name


@pytest.mark.parametrize("case_name", sorted(CASES))
def test_run_case_equals_cli_run(tmp_path, source_dir, cli, case_name):
    case = source_dir / "examples" / case_name
    overrides = CASES[case_name]
    cli_output = tmp_path / "cli" / "out.h5"
    command = [cli, "run", str(case), "--quiet", "--output", str(cli_output)]
    for setting in overrides:
        command += ["--set", setting]
    subprocess.run(command, check=True, capture_output=True)

    python_output = tmp_path / "python" / "out.h5"
    reports = []
    result = mesotherm.run_case(case, overrides, output=python_output, progress=reports.append)
    assert not result.interrupted
    assert result.output == str(python_output)
    assert result.frames == len(mesotherm.H5mdReader(python_output))
    assert reports and reports[-1].time == pytest.approx(result.time)

    cli_frames, cli_observables = read_all(cli_output)
    py_frames, py_observables = read_all(python_output)
    assert len(py_frames) == len(cli_frames) >= 3
    for cli_frame, py_frame in zip(cli_frames, py_frames):
        assert py_frame["step"] == cli_frame["step"]
        assert py_frame["time"] == cli_frame["time"]
        for key in ("positions", "velocities", "temperatures"):
            np.testing.assert_array_equal(py_frame[key], cli_frame[key], err_msg=key)
    assert py_observables.keys() == cli_observables.keys()
    for name in cli_observables:
        np.testing.assert_array_equal(py_observables[name][2], cli_observables[name][2], err_msg=name)

    # The whole files, and the checkpoints (the last state, accumulated flows, observables).
    assert_same_contents(h5_contents(python_output, python_output), h5_contents(cli_output, cli_output), "output")
    cli_checkpoint, py_checkpoint = (path.with_name("out.checkpoint.h5") for path in (cli_output, python_output))
    assert result.checkpoint == str(py_checkpoint)
    py_contents = h5_contents(py_checkpoint, python_output)
    assert "checkpoint/extra@dissipated" in py_contents and "particles/all/position/value" in py_contents
    assert_same_contents(py_contents, h5_contents(cli_checkpoint, cli_output), "checkpoint")


def test_simulation_of_a_case_follows_the_run(tmp_path, source_dir):
    """Simulation(case) advanced through the run's progress points lands on its frames."""
    case = mesotherm.load_case(source_dir / "examples" / "melting-slab.toml",
                               {"run.t_end": 1.0, "run.output_interval": 1.0,
                                "run.output": str(tmp_path / "run.h5")})
    result = mesotherm.run_case(case)
    final = mesotherm.H5mdReader(result.output).frame(-1)
    sim = mesotherm.Simulation(case)
    parts = case.run.progress_reports_per_frame
    for k in range(1, parts + 1):
        sim.advance_to(case.run.t_end * k / parts)
    assert sim.time == final["time"]
    np.testing.assert_allclose(sim.positions, final["positions"], rtol=0, atol=1e-12)
    np.testing.assert_allclose(sim.temperatures, final["temperatures"], rtol=0, atol=1e-12)
