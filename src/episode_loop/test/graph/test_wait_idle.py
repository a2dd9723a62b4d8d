"""The recorder's drain: a process starved of CPU on a loaded machine is busy, not idle."""

import os
import subprocess
import sys
import time

from episode_loop.graph import wait_idle

SPIN = 'import os, sys; os.sched_setaffinity(0, {int(sys.argv[1])}); os.nice(int(sys.argv[2]))\n' \
       'while True: pass'


def _spinner(cpu: int, niceness: int) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, '-c', SPIN, str(cpu), str(niceness)])


def test_a_starved_process_is_busy_and_a_sleeping_one_idle():
    cpu = min(os.sched_getaffinity(0))
    hog, starved = _spinner(cpu, 0), _spinner(cpu, 19)   # one core: the nice one mostly waits
    sleeper = subprocess.Popen(['sleep', '30'])
    try:
        time.sleep(0.5)
        start = time.monotonic()
        wait_idle(starved.pid, timeout=3.0)
        assert time.monotonic() - start >= 2.9            # never judged idle: the timeout ended it
        start = time.monotonic()
        wait_idle(sleeper.pid, timeout=10.0)
        assert time.monotonic() - start < 5.0             # idle at the first window
    finally:
        for process in (hog, starved, sleeper):
            process.kill()
            process.wait()
