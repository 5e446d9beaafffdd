"""Running Fast Downward's driver from the check scripts (fd-check-exports.py,
fd-ipc-reference.py): the driver starts the translator and the search as children of its own,
so each call runs in a process group of its own, ended whole on a timeout or an interrupt, lest
a search run on beside the next calls and slow them."""

import os
import signal
import subprocess
import time

# The process groups running now (from any thread): they are in sessions of their own, so
# Ctrl-C does not reach them; `stop_running` ends them.
RUNNING = set()


def run(cmd, limit, cwd):
    """(exit code, or None on a timeout; the output, both streams; seconds)."""
    start = time.monotonic()
    p = subprocess.Popen(cmd, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                         text=True, start_new_session=True)
    RUNNING.add(p.pid)
    try:
        out, _ = p.communicate(timeout=limit)
        return p.returncode, out, time.monotonic() - start
    except subprocess.TimeoutExpired:
        os.killpg(p.pid, signal.SIGKILL)
        p.communicate()
        return None, "", time.monotonic() - start
    except KeyboardInterrupt:
        os.killpg(p.pid, signal.SIGKILL)
        raise
    finally:
        RUNNING.discard(p.pid)


def stop_running():
    """Ends every call still running (the other threads' on an interrupt)."""
    for pid in list(RUNNING):
        try:
            os.killpg(pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
