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

import geardyn


def test_two_threads_run_side_by_side_as_one_after_the_other():
    scenarios = [dict(preset="jump-phenomenon", speed=v, transient_periods=300, record_periods=100,
                      lyapunov_periods=300) for v in (0.75, 1.1)]
    alone = [geardyn.run(**s) for s in scenarios]
    together = [None, None]

    def work(k):
        together[k] = geardyn.run(**scenarios[k])

    threads = [threading.Thread(target=work, args=(k,)) for k in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for a, b in zip(alone, together):
        assert b is not None
        assert np.array_equal(a.poincare["delta1"], b.poincare["delta1"])
        assert a.summary["lyapunov_per_period"] == b.summary["lyapunov_per_period"]


def test_ctrl_c_stops_a_long_run_within_a_second():
    script = textwrap.dedent(
        """
        import sys, time
        import geardyn
        print("started", flush=True)
        try:
            geardyn.run(preset="paper-fig3", transient_periods=1000000)
        except KeyboardInterrupt:
            print("interrupted", flush=True)
            sys.exit(0)
        print("finished", flush=True)
        sys.exit(1)
        """
    )
    child = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, text=True)
    assert child.stdout.readline().strip() == "started"
    time.sleep(1.0)
    sent = time.monotonic()
    child.send_signal(signal.SIGINT)
    out, _ = child.communicate(timeout=10)
    elapsed = time.monotonic() - sent
    assert child.returncode == 0, out
    assert "interrupted" in out
    assert elapsed < 1.0, f"{elapsed:.2f} s from SIGINT to exit"
