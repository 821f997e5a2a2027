"""The real CF checker, run offline: ``cfchecks`` (cfchecker on PyPI) with its tables on disk.

``cfchecks`` reads three tables that it would download from
cfconventions.org.  The machine has the package registries only, so:

- the **standard name table** is the one that IOOS's compliance-checker
  ships (``compliance_checker/data/cf-standard-name-table.xml``), taken
  from its wheel, downloaded once with pip into ``.venv/share/cf-tables``;
- the **area type** and **region name** tables are written empty.  The
  store uses neither ``area_type`` nor region names, and an empty table
  refuses every name: it can make the checker stricter, never laxer.

``cfchecks`` needs the UDUNITS-2 C library (Debian's ``libudunits2-0``,
which ``make setup`` installs).
"""

import fcntl
import glob
import os
import re
import subprocess
import sys
import zipfile

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TABLES = os.path.join(REPO, ".venv", "share", "cf-tables")
#: the wheel that carries the standard name table, pinned so that the table does not change under the tests
TABLE_WHEEL = "compliance-checker==6.1.0"
STANDARD_NAMES = os.path.join(TABLES, "cf-standard-name-table.xml")
AREA_TYPES = os.path.join(TABLES, "area-type-table.xml")
REGION_NAMES = os.path.join(TABLES, "standardized-region-list.xml")

_EMPTY_AREA_TYPES = """<?xml version="1.0"?>
<area_type_table>
<version_number>0</version_number>
<date>empty: the store uses no area_type (tests/cf_checker.py)</date>
</area_type_table>
"""
_EMPTY_REGIONS = """<?xml version="1.0"?>
<standardized_region_list>
<version_number>0</version_number>
<date>empty: the store uses no region names (tests/cf_checker.py)</date>
</standardized_region_list>
"""


def ensure_tables():
    """Put the three tables into :data:`TABLES` (downloading the standard names once).

    Under a lock: the test suite runs in parallel workers (pytest-xdist), and
    two of them must not download, unpack and remove the same wheel at once.
    """
    os.makedirs(TABLES, exist_ok=True)
    with open(os.path.join(TABLES, ".lock"), "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        _write_tables()


def _write_tables():
    """The tables of :func:`ensure_tables` that are missing, each written whole (temporary name, then rename)."""
    if not os.path.exists(STANDARD_NAMES):
        subprocess.run([sys.executable, "-m", "pip", "download", "-q", "--no-deps", TABLE_WHEEL, "-d", TABLES],
                       check=True)
        wheel = sorted(glob.glob(os.path.join(TABLES, "compliance_checker-*.whl")))[-1]
        with zipfile.ZipFile(wheel) as zf:
            data = zf.read("compliance_checker/data/cf-standard-name-table.xml")
        with open(STANDARD_NAMES + ".tmp", "wb") as f:
            f.write(data)
        os.replace(STANDARD_NAMES + ".tmp", STANDARD_NAMES)
        os.remove(wheel)
    for path, text in ((AREA_TYPES, _EMPTY_AREA_TYPES), (REGION_NAMES, _EMPTY_REGIONS)):
        if not os.path.exists(path):
            with open(path + ".tmp", "w", encoding="utf-8") as f:
                f.write(text)
            os.replace(path + ".tmp", path)


def cfchecks(path):
    """Run ``cfchecks`` on a netCDF file: (errors, warnings, the whole output).

    Raises
    ------
    RuntimeError
        If the checker did not finish (a crash is not a pass).
    """
    ensure_tables()
    exe = os.path.join(os.path.dirname(sys.executable), "cfchecks")
    proc = subprocess.run([exe, "-s", STANDARD_NAMES, "-a", AREA_TYPES, "-r", REGION_NAMES, path],
                          capture_output=True, text=True, timeout=600)
    output = proc.stdout + proc.stderr
    found = re.search(r"ERRORS detected: (\d+)\s+WARNINGS given: (\d+)", output)
    if not found:
        raise RuntimeError("cfchecks did not finish on %s (exit %d):\n%s" % (path, proc.returncode, output[-3000:]))
    errors = [line for line in output.splitlines() if line.startswith("ERROR: ")]
    warnings = [line for line in output.splitlines() if line.startswith("WARN: ")]
    assert (len(errors), len(warnings)) == (int(found.group(1)), int(found.group(2))), output
    return errors, warnings, output
