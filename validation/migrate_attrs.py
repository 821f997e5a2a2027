"""Bring the archived stores' global attributes to the present contract, data untouched (issue 29).

    .venv/bin/python validation/migrate_attrs.py [--check]

Older archives (models 1-2, and model-3 files written before the
provenance attributes) lack ``history``, ``source`` or ``references``,
quote the paper under another title, or name their sweep file by an
absolute path of the machine that made them.  For every
``validation/*/study.nc`` and ``summary.nc`` this rewrites, in place and
only where they differ from the contract (:mod:`results_schema.cf`):

- ``references``: the paper by its own title (:data:`results_schema.cf.REFERENCES`);
- ``source``: kept if present; else the model that made the file, and
  the code version it recorded, or "unrecorded";
- ``sweep``: its ``source`` path relative to the checkout that made it
  (``/work/campaign/presets/paper2d.toml`` -> ``presets/paper2d.toml``);
- ``history``: a dated line naming this script is put first (CF: newest
  first); a file without history gets the line of what made it first,
  from its ``created`` attribute where it has one.

Nothing else changes: every variable, its attributes and the other global
attributes are compared before and after, and the script stops on any
difference.  Run twice, it changes nothing the second time.  With
``--check`` it writes nothing and exits 1 if a file would change.
"""

import argparse
import datetime
import glob
import json
import os
import sys

import netCDF4
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))

from results_schema import cf  # noqa: E402
from results_schema.study_folder import STUDY_FILE, SUMMARY_FILE  # noqa: E402

#: the folders a sweep file sat in, in the checkout that wrote the file (the checkout's own name may be anything)
PROJECT_FOLDERS = ("presets", "validation")
#: this script, as its history line names it
WHAT = "validation/migrate_attrs.py: global attributes brought to the CF and provenance contract, data unchanged"


def archived_files(root=HERE):
    """Every archived store file: ``validation/*/study.nc`` and ``summary.nc``, sorted."""
    return sorted(glob.glob(os.path.join(root, "*", STUDY_FILE)) + glob.glob(os.path.join(root, "*", SUMMARY_FILE)))


def checkout_relative(path):
    """A sweep file's path relative to the checkout that made it, if it was absolute; else unchanged."""
    if not path or not os.path.isabs(path):
        return path
    parts = path.split("/")
    # the last such folder: the checkout itself may sit under a folder of that name
    for i in range(len(parts) - 2, -1, -1):
        if parts[i] in PROJECT_FOLDERS:
            return "/".join(parts[i:])
    return os.path.basename(path)


def wanted_attrs(attrs, now):
    """The global attributes ``attrs`` should carry, or None if they already do.

    Parameters
    ----------
    attrs : dict
        The file's global attributes.
    now : str
        The date of the history line, ``YYYY-MM-DDTHH:MM:SSZ``.
    """
    new = dict(attrs)
    new["references"] = cf.REFERENCES
    new.setdefault("Conventions", cf.CONVENTIONS)
    model = attrs.get("model_version", "unrecorded")
    if "source" not in attrs:
        new["source"] = "sinktilt %s: YADE DEM (yade_scripts/), model %s" % (
            attrs.get("code_version", "version unrecorded"), model)
    if "sweep" in attrs:
        sweep = json.loads(attrs["sweep"])
        if sweep.get("source") != checkout_relative(sweep.get("source")):
            sweep["source"] = checkout_relative(sweep["source"])
            new["sweep"] = json.dumps(sweep)
    changed = {k for k in new if new[k] != attrs.get(k)}
    if not changed:
        return None
    history = attrs.get("history", "")
    if not history:
        made = "%s: " % attrs["created"] if "created" in attrs else ""
        history = "%swritten by sinktilt before its files carried a history (model %s)" % (made, model)
    new["history"] = "%s: %s (%s)\n%s" % (now, WHAT, ", ".join(sorted(changed)), history)
    return new


def _content(ds):
    """Everything in a netCDF file except its global attributes: (variable, dims, attrs, values) per variable."""
    out = []

    def walk(group):
        for name, var in sorted(group.variables.items()):
            var.set_auto_mask(False)
            values = np.asarray(var[...])
            # strings are objects: compare the text, not the pointers
            data = tuple(values.ravel().tolist()) if values.dtype == object else values.tobytes()
            out.append((group.path, name, var.dimensions, {k: str(var.getncattr(k)) for k in var.ncattrs()}, data))
        for sub in sorted(group.groups):
            walk(group.groups[sub])
    walk(ds)
    return out


def migrate(path, now, write=True):
    """Bring one file's global attributes to the contract; True if it changed (or, without ``write``, would)."""
    with netCDF4.Dataset(path) as ds:
        attrs = {k: ds.getncattr(k) for k in ds.ncattrs()}
        before = _content(ds)
    new = wanted_attrs(attrs, now)
    if new is None:
        return False
    if not write:
        return True
    with netCDF4.Dataset(path, "a") as ds:
        for key, value in new.items():
            if attrs.get(key) != value:
                ds.setncattr(key, value)
    with netCDF4.Dataset(path) as ds:
        if _content(ds) != before:
            raise SystemExit("%s: its data changed while its attributes were rewritten; restore it from git" % path)
        after = {k: ds.getncattr(k) for k in ds.ncattrs()}
    if after != new:
        raise SystemExit("%s: the attributes written are not the ones meant" % path)
    return True


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--check", action="store_true", help="write nothing; exit 1 if a file would change")
    args = parser.parse_args(argv)
    now = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")
    changed = [p for p in archived_files() if migrate(p, now, write=not args.check)]
    for path in changed:
        print("%s %s" % ("would change" if args.check else "changed", os.path.relpath(path, HERE)))
    print("%d of %d archived files %s" % (len(changed), len(archived_files()),
                                          "would change" if args.check else "changed"))
    return 1 if (args.check and changed) else 0


if __name__ == "__main__":
    sys.exit(main())
