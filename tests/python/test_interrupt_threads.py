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
    # The stop's latency in the advancing (main) thread's own CPU time, from the interrupt to the
    # KeyboardInterrupt: a wall-clock figure would count whatever else a loaded machine runs.
    # advance_to looks for signals at the first accepted step 50 ms (wall clock, so at most
    # 50 ms of CPU) after its last look; a step here takes microseconds. Measured in five runs
    # each: 0.7 to 32 ms with the test at nice -15 (a core of its own), 0.7 to 6.7 ms at nice 10
    # beside a load average of 5 (a fraction of a core). The bound is the documented 50 ms
    # (docs/python.md) plus 50 ms for the step under way, the exception's way out of advance_to
    # and the clock reads. (Looking every 500 ms instead gave 125 to 135 ms at nice -15.)
    main_cpu_clock = time.pthread_getcpuclockid(threading.main_thread().ident)
    sent = {}

    def interrupt():
        sent["cpu"] = time.clock_gettime(main_cpu_clock)
        _thread.interrupt_main()

    timer = threading.Timer(0.3, interrupt)
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        sim.advance_to(1e6)
    latency = time.thread_time() - sent["cpu"]
    timer.join()
    print("Ctrl-C answered after %.1f ms of the advancing thread's CPU time" % (1e3 * latency))
    assert latency < 0.1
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
    """Another Python thread (which needs the GIL for every tick) ticks during one advance_to
    call. Holding the GIL would leave it a tick or two at the call's edges, so 10 ticks inside
    one call prove the release. The call is lengthened (doubled) until it lasts long enough for
    10 ticks however fast the machine; one that runs 2 s with fewer ticks fails."""
    sim = long_simulation()
    ticks = []
    done = threading.Event()

    def count():
        while not done.is_set():
            ticks.append(1)
            time.sleep(0.001)

    counter = threading.Thread(target=count)
    counter.start()
    span = 0.01
    try:
        while True:
            before = len(ticks)
            started = time.monotonic()
            sim.advance_to(sim.time + span)
            seconds = time.monotonic() - started
            during = len(ticks) - before
            if during >= 10:
                break
            assert seconds < 2.0, "another thread ticked %d times during %.2f s of advance_to" % (during, seconds)
            span *= 2
    finally:
        done.set()
        counter.join()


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
