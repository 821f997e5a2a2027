"""Remove the archived placeholder figures, which say only that their data are missing (issue 29).

    .venv/bin/python validation/drop_placeholders.py [--check] [NAME ...]

Before ``make_figures`` listed a figure the data cannot give in
``figures/not_drawn.json``, it saved a one-panel notice as the figure
("no snapshot of a Ring run in the store's snapshots/"), and the older
archives committed those PNGs.  A placeholder is a committed PNG whose
metadata says it is missing data (:func:`sinktilt.plots.style.missing_notes`)
and which the present code, drawing that figure from the archive, does not
draw (:func:`sinktilt.plots.style.not_drawn_reason`).  A figure that the
code draws with one panel noting missing data (a bare bed's time series
without a Ring) stays.  For each placeholder of ``validation/*`` (or of the
NAMEs given) this:

- removes the PNG from git and the work tree (``git rm``);
- lists the figure, with the present code's reason, in the archive's
  ``figures/not_drawn.json``;
- writes "Not drawn: <reason>." in ``report.md`` where the image and its
  PDF link were, as the present report does (sinktilt/plots/report.py),
  and ``report.html`` again from it (the archived HTML is that of its
  Markdown: the script stops if it is not).

A snapshot figure of an archive with run files is not examined: its
snapshots/ are rebuilt by ``run.py collect``.  With ``--check`` it changes
nothing and exits 1 if a placeholder is found.  Then ``git add`` the
changes and rewrite the manifest (validation/manifest.py --write).
"""

import argparse
import glob
import os
import re
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))

from results_schema.atomic import read_json_dict, write_json, write_text  # noqa: E402
from results_schema.study_folder import Study  # noqa: E402
from sinktilt import plots  # noqa: E402
from sinktilt.plots import data, style  # noqa: E402
from sinktilt.plots.markdown_html import to_html  # noqa: E402

#: the report's HTML title (sinktilt/plots/report.py write_report)
HTML_TITLE = "sinktilt report"


def _tracked_pngs(folder):
    out = subprocess.run(["git", "-C", folder, "ls-files", "-z", "--", style.FIGURE_DIR], capture_output=True,
                         check=True).stdout.decode("utf-8")
    return sorted(os.path.join(folder, n) for n in out.split("\0") if n.endswith(".png"))


def placeholders(folder):
    """{figure name: the present code's reason} of the placeholder PNGs committed in one archive folder."""
    has_runs = bool(glob.glob(os.path.join(folder, "runs", "*.h5")))
    marked = [p for p in _tracked_pngs(folder) if style.missing_notes(p)]
    found = {}
    if not marked:
        return found
    study, summary = data.load_store(folder)
    for path in marked:
        name = os.path.splitext(os.path.basename(path))[0]
        if name not in plots.FIGURES or ("snapshot" in name and has_runs):
            continue
        reason = style.not_drawn_reason(plots.FIGURES[name][1](study, summary, folder))
        if reason:
            found[name] = reason
    return found


def _report_without(markdown, name, reason):
    """The report's Markdown with figure ``name``'s image and PDF link replaced by why it is not drawn."""
    png, pdf = plots.figure_files(name)
    block = re.compile(r"!\[[^\]\n]*\]\(%s\)\n\n\[PDF\]\(%s\)\n" % (re.escape(png), re.escape(pdf)))
    new, count = block.subn("Not drawn: %s.\n" % reason.rstrip(".").replace("\\", r"\\"), markdown)
    if count != 1:
        raise SystemExit("report.md shows %s %d times, not once: not edited" % (png, count))
    return new


def drop(folder, found):
    """Remove the placeholders ``found`` (:func:`placeholders`) of one archive folder, as the docstring says."""
    study = Study(folder)
    markdown = open(study.report_md_path, encoding="utf-8").read() if os.path.exists(study.report_md_path) else None
    if markdown is not None:
        with open(study.report_html_path, encoding="utf-8") as f:
            if to_html(markdown, title=HTML_TITLE) != f.read():
                raise SystemExit("%s is not the HTML of its report.md: not edited" % study.report_html_path)
    not_drawn = read_json_dict(style.not_drawn_path(folder))
    for name, reason in found.items():
        subprocess.run(["git", "-C", folder, "rm", "-q", plots.figure_files(name)[0]], check=True)
        not_drawn[name] = reason
        if markdown is not None:
            markdown = _report_without(markdown, name, reason)
    write_json(style.not_drawn_path(folder), not_drawn)
    if markdown is not None:
        write_text(study.report_md_path, markdown)
        write_text(study.report_html_path, to_html(markdown, title=HTML_TITLE))


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--check", action="store_true", help="change nothing; exit 1 if a placeholder is found")
    parser.add_argument("names", nargs="*", help="archive folders under validation/ (default: all)")
    args = parser.parse_args(argv)
    folders = [os.path.join(HERE, n) for n in args.names] or sorted(
        d for d in glob.glob(os.path.join(HERE, "*")) if os.path.isdir(os.path.join(d, style.FIGURE_DIR)))
    total = 0
    for folder in folders:
        found = placeholders(folder)
        total += len(found)
        for name, reason in found.items():
            print("%s/%s/%s.png: a placeholder (%s)" % (os.path.basename(folder), style.FIGURE_DIR, name, reason))
        if found and not args.check:
            drop(folder, found)
    print("%d placeholders%s" % (total, " found" if args.check else " removed"))
    return 1 if args.check and total else 0


if __name__ == "__main__":
    sys.exit(main())
