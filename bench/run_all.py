"""Run every benchmark under bench/ in turn; each prints its own figures."""

import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))

if __name__ == "__main__":
    status = 0
    for name in sorted(os.listdir(HERE)):
        if name.endswith(".py") and name not in ("run_all.py", "__init__.py"):
            print("== %s" % name, flush=True)
            status |= subprocess.call([sys.executable, os.path.join(HERE, name)])
    sys.exit(status)
