"""A text progress bar on stderr, for progress=True."""

import sys
import time


class _Bar:
    def __init__(self, stream=None):
        self.stream = stream if stream is not None else sys.stderr
        self.last = 0.0
        self.open = False

    def __call__(self, done, total):
        now = time.monotonic()
        if done < total and now - self.last < 0.1:  # at most ten redraws a second
            return
        self.last = now
        width = 30
        filled = width * done // max(total, 1)
        self.stream.write("\r[%s%s] %d/%d" % ("#" * filled, " " * (width - filled), done, total))
        self.open = done < total
        if not self.open:
            self.stream.write("\n")
        self.stream.flush()

    def close(self):
        """Ends the bar's line if the run stopped before it was full (an interrupt, an error)."""
        if self.open:
            self.stream.write("\n")
            self.stream.flush()
            self.open = False


def progress_callback(progress):
    """None, True (a bar on stderr) or a callable (done, total) -> the callable or None."""
    if progress is None or progress is False:
        return None
    if progress is True:
        return _Bar()
    if callable(progress):
        return progress
    raise TypeError("progress must be True, False, None or a callable (done, total)")
