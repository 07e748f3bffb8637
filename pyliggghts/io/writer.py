"""A background writer: dump files are formatted and written on a second thread while the
compiled time loop (which releases the GIL) goes on with the next steps.

Jobs run in submission order; what they write depends only on the copies of the data they were
given, so the files are the same as when written in place.  An error in a job is raised again in
the main thread at the next submit or flush.

The writer works only while the main thread is in compiled code: between its calls the main
thread runs Python, which needs the interpreter lock the writer's formatting holds, and a
writer sharing the lock then would slow the time loop by about as much as it formats.  The
main thread says when it enters and leaves the loop (``release``/``hold``); the writer stops at
the next chunk of its formatting (``pause_point``) and waits.
"""

import queue
import sys
import threading

# How long a thread waiting for the interpreter lock lets the holder run before asking for it
# (Python's default is 5 ms, a whole dump's formatting): short, so that the time loop, returning
# from compiled code, gets the lock back after one chunk of the writer's formatting.
SWITCH_INTERVAL = 0.00002

_local = threading.local()


def pause_point():
    """Called between chunks of bulk formatting: on a writer's thread, wait while the main thread
    runs Python (elsewhere, return at once)."""
    gate = getattr(_local, "gate", None)
    if gate is not None:
        gate.wait()


class BackgroundWriter:
    def __init__(self):
        self.jobs = queue.Queue(maxsize=8)  # bounded: the loop never runs far ahead of the disk
        self.error = None
        self.go = threading.Event()
        self.go.set()
        self.interval = sys.getswitchinterval()
        sys.setswitchinterval(min(self.interval, SWITCH_INTERVAL))
        self.thread = threading.Thread(target=self._work, name="pyliggghts-writer", daemon=True)
        self.thread.start()

    def _work(self):
        _local.gate = self.go
        while True:
            job = self.jobs.get()
            self.go.wait()
            try:
                if job is None:
                    return
                if self.error is None:
                    job()
            except BaseException as exc:  # handed to the main thread
                self.error = exc
            finally:
                self.jobs.task_done()

    def _raise(self):
        if self.error is not None:
            err, self.error = self.error, None
            raise err

    def release(self):
        """The main thread enters compiled code: the writer may work."""
        self.go.set()

    def hold(self):
        """The main thread runs Python again: the writer waits at its next pause point."""
        self.go.clear()

    def submit(self, job):
        self._raise()
        if self.jobs.full():  # the disk is behind: let the writer drain even while held
            self.go.set()
        self.jobs.put(job)

    def flush(self):
        self.go.set()
        self.jobs.join()
        self._raise()

    def close(self):
        self.go.set()
        self.jobs.join()
        self.jobs.put(None)
        self.thread.join()
        sys.setswitchinterval(self.interval)
        self._raise()
