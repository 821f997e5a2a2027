"""Run every benchmark under bench/ in turn; each prints its own figures.

A benchmark that needs a tool the project does not depend on (LIGGGHTS, for
liggghts_same_bed.py) exits with status 69 (``os.EX_UNAVAILABLE``) when the
tool is missing, after saying how to install it: it is reported as skipped,
and does not fail the whole run.
"""

import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
#: a benchmark's exit status for "a tool it needs is not installed" (sysexits' EX_UNAVAILABLE)
UNAVAILABLE = 69

if __name__ == "__main__":
    status = 0
    skipped = []
    for name in sorted(os.listdir(HERE)):
        if name.endswith(".py") and name not in ("run_all.py", "__init__.py"):
            print("== %s" % name, flush=True)
            code = subprocess.call([sys.executable, os.path.join(HERE, name)])
            if code == UNAVAILABLE:
                skipped.append(name)
                print("== %s skipped: a tool it needs is not installed (above)" % name, flush=True)
            else:
                status |= code
    if skipped:
        print("== skipped: %s" % ", ".join(skipped))
    sys.exit(status)
