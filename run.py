#!/usr/bin/env python3
"""sinktilt: the one entry point.  ``python run.py --help`` explains it.

    python run.py [STAGE] --preset NAME --out DIR [--executor local|yade-batch|dask]
                  [--jobs N] [--scheduler ADDR] [--sweep FILE.toml] [--timeout S]
"""

import os
import sys

# run from anywhere: the repository's packages are beside this file
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from orchestrator.cli import main  # noqa: E402

if __name__ == "__main__":
    sys.exit(main())
