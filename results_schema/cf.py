"""The global attributes every store file carries (CF-1.8 and provenance), in one place.

``study.nc`` and ``summary.nc`` both get: ``Conventions``, ``title``,
``institution``-free ``source`` (this code and its version), ``references``
(the paper), ``history`` (one dated line per tool that wrote the file) and
``code_version``; a summary also names the study it was computed from.
"""

import datetime

CONVENTIONS = "CF-1.8"
#: the paper this project reproduces, by its own title
REFERENCES = ("Sanchez-Colina, G., Batista-Leyva, A. J., Clement, C., Altshuler, E. and Toussaint, R., 'Sink vs. "
              "tilt penetration into shaken dry granular matter: the role of foundation', arXiv:1605.08024; the "
              "project: sinktilt (docs/validation.md)")
#: the version when the package's metadata cannot tell it (a checkout run without an install);
#: pyproject.toml reads the package's version from here
VERSION = "0.2.0"
#: the distribution's name, whose metadata gives the installed version
DISTRIBUTION = "sinktilt"


def package_version():
    """The installed distribution's version (its metadata), else :data:`VERSION`."""
    from importlib import metadata
    try:
        return metadata.version(DISTRIBUTION)
    except metadata.PackageNotFoundError:
        return VERSION


def own_commit():
    """This project's git commit, short ('' unless this file is in a checkout of sinktilt itself).

    Installed into someone else's repository (a venv inside their work
    tree), ``git`` would answer with *their* commit: the checkout counts
    only if its top level holds this package and sinktilt's pyproject.toml.
    """
    import os
    import subprocess
    here = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    try:
        top = subprocess.run(["git", "-C", here, "rev-parse", "--show-toplevel"], capture_output=True, text=True,
                             timeout=10)
        if top.returncode != 0 or os.path.realpath(top.stdout.strip()) != os.path.realpath(here):
            return ""
        with open(os.path.join(here, "pyproject.toml"), encoding="utf-8") as f:
            if 'name = "%s"' % DISTRIBUTION not in f.read():
                return ""
        head = subprocess.run(["git", "-C", here, "rev-parse", "--short", "HEAD"], capture_output=True, text=True,
                              timeout=10)
        return head.stdout.strip() if head.returncode == 0 else ""
    except (OSError, subprocess.SubprocessError):
        return ""


def code_version():
    """This code's version and, in a checkout of sinktilt, its git commit: '0.2.0+ab12cd3'."""
    commit = own_commit()
    return package_version() + ("+" + commit if commit else "")


def global_attrs(what, previous_history="", dated=True):
    """The CF and provenance attributes of a file written by ``what`` (e.g. 'run.py collect').

    ``previous_history``: the input's ``history``, continued (CF: newest line first).
    ``dated=False`` leaves the date out of the new line, for a file that must
    come out byte for byte the same when remade from the same input (the
    summary: its input's history is dated).
    """
    from results_schema import parameters
    version = code_version()
    line = "%s (sinktilt %s, model %d)" % (what, version, parameters.PARAMETERS_VERSION)
    if dated:
        line = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ: ") + line
    return {
        "Conventions": CONVENTIONS,
        "source": "sinktilt %s: YADE DEM (yade_scripts/), model %d" % (version, parameters.PARAMETERS_VERSION),
        "references": REFERENCES,
        "history": line + ("\n" + previous_history if previous_history else ""),
        "code_version": version,
    }
