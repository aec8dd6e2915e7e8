"""comm= without MPI: mpi4py is needed only when comm= is given, a wrong object is a TypeError,
and a one-process communicator runs serially. Each check runs in a child interpreter, so that
this process neither initialises MPI nor loses mpi4py. tests/python/mpi_simulation.py (ctest
python_mpi_np2) runs Simulation and run_case on 2 processes."""
import os
import subprocess
import sys
import textwrap

import pytest

SETUP = """
import mesotherm
system = mesotherm.System.from_lattice("hex", cells=(4, 3), boundary=("free", "free"), temperature=0.1)
"""


def run_child(code):
    result = subprocess.run([sys.executable, "-c", textwrap.dedent(SETUP) + textwrap.dedent(code)],
                            capture_output=True, text=True, timeout=120, env=os.environ.copy())
    assert result.returncode == 0, result.stdout + result.stderr
    return result.stdout


def test_comm_without_mpi4py_is_an_import_error_naming_the_package():
    out = run_child("""
        import sys
        sys.modules["mpi4py"] = None  # as if it were not installed
        sim = mesotherm.Simulation(system)  # without comm= nothing needs it
        sim.advance_to(0.01)
        for call in (lambda: mesotherm.Simulation(system, comm=object()),
                     lambda: mesotherm.run_case("nowhere.toml", comm=object())):
            try:
                call()
            except ImportError as error:
                print(error)
            else:
                raise SystemExit("comm= without mpi4py did not raise ImportError")
        """)
    lines = out.splitlines()
    assert len(lines) == 2
    assert lines[0].startswith("Simulation: comm= needs mpi4py (Debian: apt install python3-mpi4py)")
    assert lines[1].startswith("run_case: comm= needs mpi4py")


def test_comm_takes_an_mpi4py_communicator_and_one_process_runs_serially():
    pytest.importorskip("mpi4py")
    out = run_child("""
        from mpi4py import MPI
        import numpy as np
        try:
            mesotherm.Simulation(system, comm="world")
        except TypeError as error:
            print(error)
        serial, alone = mesotherm.Simulation(system), mesotherm.Simulation(system, comm=MPI.COMM_SELF)
        serial.advance_to(0.2)
        alone.advance_to(0.2)
        assert not alone.distributed and alone.is_root and list(alone.particle_ids) == list(range(len(system)))
        assert np.array_equal(serial.state, alone.state), "a one-process communicator changed the result"
        print("serial")
        """)
    assert out.splitlines() == ["Simulation: comm: expected an mpi4py.MPI.Comm, got str", "serial"]
