"""Long calls release the GIL: two Python threads run studies side by side and find what they
find one after the other; Ctrl-C stops a long call within a second with KeyboardInterrupt and
nothing left running."""

import os
import signal
import subprocess
import sys
import textwrap
import threading
import time

import numpy as np
import pytest

import geardyn


def alone_and_together(calls):
    """What `calls` return one after the other, and run each on a thread of its own at once."""
    alone = [call() for call in calls]
    together = [None] * len(calls)

    def work(k):
        together[k] = calls[k]()

    threads = [threading.Thread(target=work, args=(k,)) for k in range(len(calls))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert all(t is not None for t in together)
    return alone, together


def test_two_threads_run_side_by_side_as_one_after_the_other():
    runs = [lambda v=v: geardyn.run(preset="jump-phenomenon", speed=v, transient_periods=300,
                                    record_periods=100, lyapunov_periods=300) for v in (0.75, 1.1)]
    for a, b in zip(*alone_and_together(runs)):
        assert np.array_equal(a.poincare["delta1"], b.poincare["delta1"])
        assert a.summary["lyapunov_per_period"] == b.summary["lyapunov_per_period"]


def test_two_threads_run_studies_side_by_side_as_one_after_the_other():
    studies = [
        lambda: geardyn.map(preset="regime-map", x_steps=6, y_steps=4, transient=100, record=40),
        lambda: geardyn.sweep(preset="jump-phenomenon", from_=0.7, to=1.2, steps=12, transient=100,
                              record=40),
    ]
    for a, b in zip(*alone_and_together(studies)):
        for name in a.table:
            np.testing.assert_array_equal(a.table[name], b.table[name], err_msg=name)


LONG = {
    "run": 'geardyn.run(preset="paper-fig3", transient_periods=1000000)',
    "map": 'geardyn.map(preset="regime-map", x_steps=400, y_steps=400, transient=100000)',
}


@pytest.mark.parametrize("call", sorted(LONG))
def test_ctrl_c_stops_a_long_call_within_a_second(call):
    script = textwrap.dedent(
        f"""
        import signal, sys, time
        # Python's own Ctrl-C handler, as in a terminal, even where this test was started
        # with SIGINT ignored (a shell's background job), which Python then keeps.
        signal.signal(signal.SIGINT, signal.default_int_handler)
        import geardyn
        print("started", flush=True)
        try:
            {LONG[call]}
        except KeyboardInterrupt:
            print("interrupted", flush=True)
            sys.exit(0)
        print("finished", flush=True)
        sys.exit(1)
        """
    )
    child = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, text=True)
    try:
        assert child.stdout.readline().strip() == "started"
        time.sleep(1.0)
        sent = time.monotonic()
        child.send_signal(signal.SIGINT)
        out, _ = child.communicate(timeout=10)
        elapsed = time.monotonic() - sent
    finally:
        # A child that did not stop is not left running the long call.
        child.kill()
        child.wait()
    assert child.returncode == 0, out
    assert "interrupted" in out
    assert elapsed < 1.0, f"{elapsed:.2f} s from SIGINT to exit"
