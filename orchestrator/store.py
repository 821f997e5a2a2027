"""The orchestrator's study folder: :class:`results_schema.study_folder.Study` and what only the orchestrator does to it.

The folder's paths are the Study's (its module lists them); a ``Store``
adds the checks and the housekeeping of a folder that runs are written
into: room for a run file, the bed cache, the temporaries of dead runs.
"""

import os

from results_schema.errors import SinktiltError
from results_schema.study_folder import Study

#: The repository root (the parent of this package; installed from the wheel,
#: the site-packages folder that holds yade_scripts/ and sinktilt/presets/ too); YADE
#: runs from here.
REPO_ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
#: The single-run YADE script.
SCRIPT = os.path.join(REPO_ROOT, "yade_scripts", "shake.py")


class StoreUnwritable(SinktiltError, RuntimeError):
    """The study folder filled up or became unwritable: what writes there stops, saying so."""


def _alive(pid):
    """Whether a process ``pid`` exists on this host."""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


class Store(Study):
    """A study folder the orchestrator works on: :class:`results_schema.study_folder.Study`'s paths, and the
    housekeeping below (its constructor is the Study's)."""

    def write_problem(self):
        """Why the study cannot take another run file ('' if it can): full, read-only or unwritable.

        Writes (and removes) a probe as large as the largest run file so far
        (256 KiB if none): a run file that would not fit fails the probe too.
        """
        import errno
        sizes = [os.path.getsize(os.path.join(self.runs_dir, f)) for f in os.listdir(self.runs_dir)
                 if f.endswith(".h5")] if os.path.isdir(self.runs_dir) else []
        size = max(sizes) if sizes else 1 << 18
        probe = os.path.join(self.runs_dir, ".probe%d.tmp" % os.getpid())
        try:
            with open(probe, "wb") as f:
                f.write(b"\0" * size)
                f.flush()
                os.fsync(f.fileno())
        except OSError as err:
            if err.errno == errno.ENOSPC:
                return "%s has no room for another run file (%d kB)" % (self.root, size // 1024)
            return "%s is not writable (%s)" % (self.root, err.strerror or err)
        finally:
            try:
                os.remove(probe)
            except OSError:
                pass
        return ""

    def has_bed(self, key):
        """Whether the deposited bed of ``bed_key`` is in the study's bed cache."""
        from results_schema.layout import BED_CACHE_FILE
        return os.path.exists(os.path.join(self.beds_dir, BED_CACHE_FILE % key))

    def has_settled(self, key):
        """Whether the settled intruder of ``settle_key`` is in the study's bed cache."""
        from results_schema.layout import SETTLED_CACHE_FILE
        return os.path.exists(os.path.join(self.beds_dir, SETTLED_CACHE_FILE % key))

    def remove_stale_temporaries(self):
        """Remove the half-written files of runs that died (the caller holds the study's lock).

        A YADE run writes ``runs/<id>.h5.tmp<pid>`` and
        ``beds/<name>.tmp<pid>.yade.bz2`` and renames them when complete; a
        run killed before the rename leaves them.  Only those whose writer
        is no longer alive are removed.

        Returns
        -------
        list of str
            The paths removed.
        """
        import glob
        import re
        removed = []
        for pattern in (os.path.join(self.runs_dir, "*.h5.tmp*"), os.path.join(self.beds_dir, "*.tmp*.yade.bz2")):
            for path in glob.glob(pattern):
                match = re.search(r"\.tmp(\d+)", os.path.basename(path))
                if match and _alive(int(match.group(1))):
                    continue
                try:
                    os.remove(path)
                    removed.append(path)
                except OSError:
                    pass
        return removed

    def ensure_dirs(self):
        """Create DIR, runs/ and logs/ if missing."""
        for path in (self.root, self.runs_dir, self.logs_dir):
            os.makedirs(path, exist_ok=True)
