"""The presets: TOML sweep files under ``sinktilt/presets/`` (data of the ``sinktilt`` package, not a package)."""

import os

from .store import REPO_ROOT
from .sweep_spec import SweepError, load_sweep_file

#: Where the preset files live.
PRESETS_DIR = os.path.join(REPO_ROOT, "sinktilt", "presets")


def preset_names():
    """Names of the available presets (file stems), sorted."""
    if not os.path.isdir(PRESETS_DIR):
        return []
    return sorted(os.path.splitext(f)[0] for f in os.listdir(PRESETS_DIR) if f.endswith(".toml"))


def preset_path(name):
    """Path of preset ``name``'s file."""
    return os.path.join(PRESETS_DIR, name + ".toml")


def load_preset(name):
    """Load preset ``name``.

    Returns
    -------
    orchestrator.sweep_spec.Sweep

    Raises
    ------
    orchestrator.sweep_spec.SweepError
        If there is no such preset or its file has problems.
    """
    path = preset_path(name)
    if not os.path.exists(path):
        raise SweepError(["no preset %r (presets: %s; files in %s)"
                          % (name, ", ".join(preset_names()) or "none", PRESETS_DIR)], "--preset")
    return load_sweep_file(path, name=name, kind="preset")
