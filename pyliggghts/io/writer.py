"""A background writer: dump files are formatted and written on a second thread while the
compiled time loop (which releases the GIL) goes on with the next steps.

Jobs run in submission order; what they write depends only on the copies of the data they were
given, so the files are the same as when written in place.  An error in a job is raised again in
the main thread at the next submit or flush.
"""

import queue
import threading


class BackgroundWriter:
    def __init__(self):
        self.jobs = queue.Queue(maxsize=8)  # bounded: the loop never runs far ahead of the disk
        self.error = None
        self.thread = threading.Thread(target=self._work, name="pyliggghts-writer", daemon=True)
        self.thread.start()

    def _work(self):
        while True:
            job = self.jobs.get()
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

    def submit(self, job):
        self._raise()
        self.jobs.put(job)

    def flush(self):
        self.jobs.join()
        self._raise()

    def close(self):
        self.jobs.join()
        self.jobs.put(None)
        self.thread.join()
        self._raise()
