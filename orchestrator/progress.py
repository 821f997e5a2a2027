"""Progress of a sweep: a tqdm bar on a terminal, plain log lines otherwise."""

import os
import sys
import threading
import time

from results_schema import states


class Progress(object):
    """Counts runs done, failed and running, and shows them.

    Parameters
    ----------
    total : int
        Runs to do.
    stream : file, optional
        Where to write (default: standard error).
    bar : bool, optional
        Use a tqdm bar; default: if ``stream`` is a terminal.
    estimates : dict, optional
        Each run's estimated core-seconds by its label
        (:func:`orchestrator.cost.run_shares`).  With them the ETA is the
        estimate of the runs left scaled by how the runs ended so far
        compared with theirs, and the lines say that ratio; without them,
        the mean run's wall time.
    """

    def __init__(self, total, stream=None, bar=None, estimates=None, clock=time.time):
        self.total = total
        self.stream = stream or sys.stderr
        self.ok = self.failed = self.running = 0
        # for the ETA: the wall times of the runs ended (with their estimates), and the most runs seen at once
        self._walls = []
        self._estimates = dict(estimates) if estimates and len(estimates) == total else None
        # (wall time, estimate) of the runs that ended ok: a failed run's estimate assumed it would finish
        self._measured = []
        self._peak = 0
        # when each running run started: its elapsed time is work already done (the clock is a parameter for tests)
        self._clock = clock
        self._started_at = {}
        self._lock = threading.Lock()
        self._t0 = self._clock()
        if bar is None:
            bar = hasattr(self.stream, "isatty") and self.stream.isatty() and _columns(self.stream) >= 40
        self._bar = None
        if bar:
            from tqdm import tqdm
            self._bar = tqdm(total=total, unit="run", file=self.stream, dynamic_ncols=True,
                             desc="runs", smoothing=0.1)

    def started(self, label):
        """A run started."""
        with self._lock:
            self.running += 1
            self._peak = max(self._peak, self.running)
            self._started_at[label] = self._clock()
            if self._bar is not None:
                self._refresh()
            else:
                self._line("start   %s (running %d)" % (label, self.running))

    def finished(self, label, outcome, wall_time=None, message=""):
        """A run ended with ``outcome`` ('ok', 'failed', 'timeout', ...)."""
        with self._lock:
            self.running = max(0, self.running - 1)
            if outcome == states.OK:
                self.ok += 1
            else:
                self.failed += 1
            done = self.ok + self.failed
            if wall_time is not None:
                self._walls.append(wall_time)
            self._started_at.pop(label, None)
            if self._estimates is not None:
                estimate = self._estimates.pop(label, None)
                if wall_time is not None and estimate is not None and outcome == states.OK:
                    self._measured.append((wall_time, estimate))
            if self._bar is not None:
                self._bar.update(1)
                self._refresh()
                if outcome != states.OK:
                    self._bar.write("%s: %s %s" % (outcome.upper(), label, message), file=self.stream)
            else:
                took = " in %.1f s" % wall_time if wall_time is not None else ""
                self._line("[%d/%d] %-7s %s%s%s%s" % (done, self.total, outcome, label, took,
                                                      "; " + message if message else "", self._eta(done)))

    def close(self):
        """Close the bar."""
        if self._bar is not None:
            self._bar.close()
            self._bar = None

    def _refresh(self):
        text = "ok %d, failed %d, running %d" % (self.ok, self.failed, self.running)
        ratio = self._ratio()
        if ratio is not None:
            text += ", runs at %.2fx their estimate" % ratio
        self._bar.set_postfix_str(text, refresh=True)

    def _ratio(self):
        """The ended runs' wall time over their estimate (None before a run with one has ended ok)."""
        if self._estimates is None or not self._measured:
            return None
        return sum(w for w, _ in self._measured) / max(sum(e for _, e in self._measured), 1e-9)

    def _eta(self, done):
        """' (ETA 3:20)', with the ratio to the estimates once known ('' at the start and the end)."""
        remaining = self.remaining_seconds(done)
        if remaining is None:
            return ""
        ratio = self._ratio()
        if ratio is not None:
            return " (ETA %s; the runs so far took %.2fx their estimate)" % (clock(remaining), ratio)
        return " (ETA %s)" % clock(remaining)

    def remaining_seconds(self, done=None):
        """The wall seconds the runs left will take, or None before the first end and after the last.

        With every run's estimate: the estimates of the runs left x the
        ratio of the ended runs' wall times to their estimates, less what
        the running runs have already run, / the runs at once, so that a
        machine slower or faster than the cost model thought, or a sweep
        whose runs differ in cost, is caught up with after its first runs.
        Without: the mean run's wall time x the runs left / the runs at
        once.  Elapsed / done would overstate it by up to the number of runs
        at once, since the first runs started together end together.

        Parameters
        ----------
        done : int, optional
            Runs ended (default: the count so far).
        """
        done = self.ok + self.failed if done is None else done
        if not done or done >= self.total:
            return None
        left = self.total - done
        at_once = max(1, min(self._peak, left))
        ratio = self._ratio()
        if ratio is not None:
            # a running run has done part of its work: count only what is left of it
            now = self._clock()
            work = sum(max(0.0, ratio * share - (now - self._started_at[label] if label in self._started_at else 0.0))
                       for label, share in self._estimates.items())
            return work / at_once
        if len(self._walls) == done:
            return sum(self._walls) / done * left / at_once
        return (self._clock() - self._t0) / done * left

    def _line(self, text):
        self.stream.write("sweep: " + text + "\n")
        self.stream.flush()


def clock(seconds):
    """A duration as h:mm:ss (m:ss under an hour): '3:20', '2:05:09'."""
    total = int(round(max(0.0, seconds)))
    hours, rest = divmod(total, 3600)
    minutes, secs = divmod(rest, 60)
    return "%d:%02d:%02d" % (hours, minutes, secs) if hours else "%d:%02d" % (minutes, secs)


def _columns(stream):
    """Width of the terminal behind ``stream`` (0 if unknown: a bar would not show)."""
    try:
        return os.get_terminal_size(stream.fileno()).columns
    except (OSError, ValueError, AttributeError):
        return 0
