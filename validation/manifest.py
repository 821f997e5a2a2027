"""The archive's manifest: the SHA-256 of every file committed under validation/ (issue 29).

::

    .venv/bin/python validation/manifest.py           # check: every listed file is there, unchanged, and
                                                      # every committed file is listed (exit 1 if not)
    .venv/bin/python validation/manifest.py --write   # rewrite validation/MANIFEST.sha256 from what is staged

``MANIFEST.sha256`` is in the format of ``sha256sum`` (``sha256sum -c``
reads it from validation/).  The files are those git tracks under
validation/, the manifest itself left out; a campaign that commits run
files or a new summary rewrites the manifest in the same commit, and
tests/test_validation.py checks it.  ``--write`` hashes the files as git
has them staged (what the next commit holds: ``git add`` first), not as
they are on disk, so that a campaign still writing its journal and run
files beside a commit does not put their unfinished bytes in the manifest.
"""

import argparse
import hashlib
import os
import re
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
MANIFEST = os.path.join(HERE, "MANIFEST.sha256")
sys.path.insert(0, os.path.dirname(HERE))

from results_schema.study_folder import ARCHIVED, FAILED_FILE, FIGURE_DIR, NOT_DRAWN_FILE  # noqa: E402


def _campaign_files():
    """The patterns of what a campaign's folder keeps: the study folder's archived files, its run files, its
    figures' PNGs and lists, and the text its claims scripts write."""
    out = []
    for item in ARCHIVED:
        if item == FIGURE_DIR:
            # the PNGs only: the PDFs and the GIF are rebuilt by `run.py figures` (.gitignore)
            out += ["%s/*.png" % item, "%s/%s" % (item, NOT_DRAWN_FILE), "%s/%s" % (item, FAILED_FILE)]
        else:
            out.append(item)
    out += ["runs/*.h5",  # never runs/*.json, logs/, beds/ or snapshots/: rebuilt from these
            "claims.txt", "table.txt",  # what the campaign's claims and table scripts print
            "claims-*.txt",  # what a claims script prints on another study (its name after the dash)
            "hypotheses.md", "README.md",
            "drag-*.json"]  # base_friction.py's measurements: the drag experiment's run files
    return ["*/" + p for p in out]


#: What may be committed under validation/ (paths relative to it; ``*`` stands for any name, not across a
#: ``/``).  Issue 29: "Commit run files, study.nc, summary.nc, claims and PNG figures; never snapshots/ or
#: PDFs": so that a future archive grows the pack by its run files and summaries (and their small text and
#: figures), not by what `collect` and `figures` rebuild.  Beside the campaigns' folders: the claims scripts,
#: the sweep files, the figures of several campaigns and this manifest.
ARCHIVABLE = ("*.py", "*.toml", "*.png", "README.md", os.path.basename(MANIFEST)) + tuple(_campaign_files())


def _pattern(glob):
    return re.compile("".join("[^/]*" if c == "*" else re.escape(c) for c in glob) + r"\Z")


_ARCHIVABLE_RE = [_pattern(p) for p in ARCHIVABLE]


def unexpected(names):
    """The names (relative to validation/) that are no kind of file an archive keeps (:data:`ARCHIVABLE`)."""
    return [n for n in names if not any(p.match(n) for p in _ARCHIVABLE_RE)]


def tracked_files():
    """The files git tracks under validation/ (relative to it), the manifest left out, sorted."""
    out = subprocess.run(["git", "-C", HERE, "ls-files", "-z", "--", "."], capture_output=True, check=True).stdout
    names = [n for n in out.decode("utf-8").split("\0") if n]
    return sorted(n for n in names if n != os.path.basename(MANIFEST) and os.path.isfile(os.path.join(HERE, n)))


def sha256(path):
    digest = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def staged_digests():
    """{path: sha256} of every file git has staged under validation/ (the manifest left out)."""
    listing = subprocess.run(["git", "-C", HERE, "ls-files", "-s", "-z", "--", "."], capture_output=True,
                             check=True).stdout.decode("utf-8")
    blobs = []
    for entry in filter(None, listing.split("\0")):
        meta, name = entry.split("\t", 1)
        if name != os.path.basename(MANIFEST):
            blobs.append((name, meta.split()[1]))
    digests = {}
    # one `git cat-file --batch` streams every blob: "<oid> blob <size>\n<bytes>\n" each
    proc = subprocess.Popen(["git", "-C", HERE, "cat-file", "--batch"], stdin=subprocess.PIPE,
                            stdout=subprocess.PIPE)
    try:
        for name, oid in blobs:
            proc.stdin.write(oid.encode("ascii") + b"\n")
            proc.stdin.flush()
            size = int(proc.stdout.readline().split()[2])
            digest, left = hashlib.sha256(), size
            while left:
                block = proc.stdout.read(min(left, 1 << 20))
                digest.update(block)
                left -= len(block)
            proc.stdout.read(1)
            digests[name] = digest.hexdigest()
    finally:
        proc.stdin.close()
        proc.wait()
    return digests


def manifest_text(digests):
    return "".join("%s  %s\n" % (digests[n], n) for n in sorted(digests))


def read_manifest():
    """{path: sha256} of the committed manifest ({} if there is none)."""
    if not os.path.exists(MANIFEST):
        return {}
    entries = {}
    with open(MANIFEST, encoding="utf-8") as f:
        for line in f:
            digest, name = line.rstrip("\n").split("  ", 1)
            entries[name] = digest
    return entries


def problems():
    """What does not match (list of str): a changed, a missing or an unlisted file."""
    listed, found = read_manifest(), tracked_files()
    out = ["%s: committed, not in the manifest" % n for n in found if n not in listed]
    out += ["%s: in the manifest, not committed" % n for n in listed if n not in set(found)]
    out += ["%s: its SHA-256 differs from the manifest's" % n for n in found
            if n in listed and sha256(os.path.join(HERE, n)) != listed[n]]
    return out


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--write", action="store_true",
                        help="rewrite the manifest from the files as staged (git add them first)")
    args = parser.parse_args(argv)
    if args.write:
        digests = staged_digests()
        with open(MANIFEST + ".tmp", "w", encoding="utf-8") as f:
            f.write(manifest_text(digests))
        os.replace(MANIFEST + ".tmp", MANIFEST)
        print("wrote %s: %d files, as staged" % (MANIFEST, len(digests)))
        return 0
    found = problems()
    for line in found:
        print(line)
    print("%s: %s" % (MANIFEST, "%d problems" % len(found) if found else "every file matches"))
    extra = unexpected(tracked_files())
    for name in extra:
        print("%s: committed, but no kind of file an archive keeps (manifest.ARCHIVABLE)" % name)
    return 1 if found or extra else 0


if __name__ == "__main__":
    sys.exit(main())
