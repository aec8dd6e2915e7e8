"""Ctrl-C stops a long advance_to cleanly between steps; advancing releases the GIL."""
import _thread
import threading
import time

import numpy as np
import pytest

import mesotherm
from conftest import small_slab, viscous_conducting_options


def long_simulation():
    system = small_slab(cells=(6, 4))
    # A tight tolerance and a capped step make the run long enough to be interrupted (without
    # the cap cvode-bdf reaches t = 1e6 within 0.3 s once the slab is at rest); a given first
    # step makes the steps independent of how far the first advance aims.
    return mesotherm.Simulation(system, viscous_conducting_options(),
                                mesotherm.IntegratorOptions(rtol=1e-10, atol=1e-12, max_steps=10**12,
                                                             initial_step=1e-4, max_step=1e-3))


def test_keyboard_interrupt_stops_advance_to_between_steps():
    sim = long_simulation()
    timer = threading.Timer(0.3, _thread.interrupt_main)
    timer.start()
    started = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        sim.advance_to(1e6)
    elapsed = time.monotonic() - started
    timer.join()
    assert elapsed < 5.0
    stopped_at = sim.time
    assert 0.0 < stopped_at < 1e6
    assert np.all(np.isfinite(sim.state))
    steps = sim.stats().steps
    assert steps > 0
    # The simulation continues from where it stopped.
    sim.advance_to(stopped_at + 0.1)
    assert sim.time == stopped_at + 0.1
    assert sim.stats().steps > steps


def test_interrupt_leaves_a_genuine_step_end():
    """The interrupted state is a step the integrator accepted: an identical simulation
    taking the same number of single steps reaches the same time and state."""
    sim = long_simulation()
    timer = threading.Timer(0.3, _thread.interrupt_main)
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        sim.advance_to(1e6)
    timer.join()
    twin = long_simulation()
    for _ in range(sim.stats().steps):
        twin.step()
    assert twin.time == sim.time
    np.testing.assert_array_equal(twin.state, sim.state)


@pytest.mark.parametrize("integrator", [
    dict(method="cvode-adams", rtol=1e-10, atol=1e-12),
    dict(method="arkode-imex", rtol=1e-9, atol=1e-11),
    dict(method="verlet", dt=1e-4),
], ids=lambda options: options["method"])
def test_keyboard_interrupt_with_every_kind_of_back_end(integrator):
    sim = mesotherm.Simulation(small_slab(cells=(6, 4)), viscous_conducting_options(),
                               mesotherm.IntegratorOptions(max_steps=10**12, **integrator))
    timer = threading.Timer(0.3, _thread.interrupt_main)
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        sim.advance_to(1e6)
    timer.join()
    stopped_at = sim.time
    assert 0.0 < stopped_at < 1e6
    assert np.all(np.isfinite(sim.state))
    sim.advance_to(stopped_at + 0.01)
    assert sim.time == stopped_at + 0.01


def test_advancing_releases_the_gil():
    sim = long_simulation()
    ticks = []
    done = threading.Event()

    def count():
        while not done.is_set():
            ticks.append(1)
            time.sleep(0.001)

    counter = threading.Thread(target=count)
    counter.start()
    try:
        sim.advance_to(0.5)
    finally:
        done.set()
        counter.join()
    assert sim.stats().total_seconds > 0.05, "the run is too short to show anything"
    assert len(ticks) >= 10


def test_two_simulations_in_two_threads_match_one_thread():
    results = {}

    def run(key):
        sim = mesotherm.Simulation(small_slab(), viscous_conducting_options())
        sim.advance_to(1.0)
        results[key] = sim.state

    threads = [threading.Thread(target=run, args=(k,)) for k in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    run("serial")
    np.testing.assert_array_equal(results[0], results["serial"])
    np.testing.assert_array_equal(results[1], results["serial"])


def test_a_busy_simulation_refuses_other_threads():
    sim = long_simulation()
    errors = []
    worker = threading.Thread(target=lambda: sim.advance_to(3.0))
    worker.start()
    deadline = time.monotonic() + 5
    while worker.is_alive() and time.monotonic() < deadline:
        try:
            sim.temperatures
        except mesotherm.Error as error:
            errors.append(str(error))
            break
        time.sleep(0.001)
    worker.join()
    assert errors and "another thread" in errors[0]
    assert sim.time == 3.0


def test_keyboard_interrupt_stops_run_case_with_a_checkpoint(tmp_path, source_dir):
    output = tmp_path / "long.h5"
    timer = threading.Timer(0.5, _thread.interrupt_main)
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        mesotherm.run_case(source_dir / "examples" / "melting-slab.toml",
                           {"run.t_end": 1e4, "run.output_interval": 0.5}, output=output)
    timer.join()
    reader = mesotherm.H5mdReader(output)
    assert 1 <= len(reader)
    checkpoint = mesotherm.H5mdReader(tmp_path / "long.checkpoint.h5")
    assert checkpoint.frame(-1)["time"] >= reader.times[-1]
