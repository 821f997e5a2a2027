#!/usr/bin/env python3
"""Benchmark: what a study adds to the archive, and what each storage choice of the archive's diet saves.

A campaign commits its run files, ``study.nc`` and ``summary.nc`` (and
small text and PNGs, not counted here).  Git stores each file deflated in
its pack, so a file's bytes on disk overstate what it costs the pack where
they are zeros or repeated metadata (netCDF's B-tree nodes, HDF5's object
headers).  Three measurements (docs/performance.md §15):

    .venv/bin/python bench/archive_bytes.py DIR [DIR ...]
        per kind of archived file of each study folder: the bytes on disk
        and those of a git pack of only those files (``git pack-objects``
        in a scratch repository: deflated, with deltas between them, none
        against older versions), in all and per run;
    .venv/bin/python bench/archive_bytes.py --netcdf FILE.nc [...]
        each store file rewritten with :func:`results_schema.netcdf.encoding`'s
        rule (every array from COMPRESS_MIN_BYTES on compressed) at other
        thresholds, with none or every array compressed, and with the rule
        before the diet (the float data variables): kB on disk / kB
        deflated (zlib level 6, as git's);
    .venv/bin/python bench/archive_bytes.py --run-file FILE.h5 [...]
        each run file's arrays rewritten through yade_scripts/output.py's
        writer, then with the dimension scales' indices uncompressed (as
        before the diet) and with is_intruder as int64 (idem).
"""

import argparse
import glob
import os
import shutil
import subprocess
import sys
import tempfile
import zlib

import numpy as np

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, REPO)


def pack_bytes(paths):
    """The bytes of a git pack holding the blobs of ``paths``."""
    scratch = tempfile.mkdtemp(prefix="archive-bytes-")
    try:
        subprocess.run(["git", "init", "-q", scratch], check=True)
        blobs = subprocess.run(["git", "-C", scratch, "hash-object", "-w", "--stdin-paths"], check=True,
                               input="\n".join(os.path.abspath(p) for p in paths), capture_output=True,
                               text=True).stdout
        pack = subprocess.run(["git", "-C", scratch, "pack-objects", "--stdout", "-q"], check=True,
                              input=blobs.encode(), capture_output=True).stdout
        return len(pack)
    finally:
        shutil.rmtree(scratch)


def deflated(path):
    """(bytes on disk, bytes deflated at zlib level 6) of a file."""
    with open(path, "rb") as f:
        data = f.read()
    return len(data), len(zlib.compress(data, 6))


def folders(paths):
    print("%-20s %-11s %6s %10s %10s %10s %10s" % ("folder", "kind", "files", "disk", "pack", "disk/run",
                                                "pack/run"))
    for folder in paths:
        found = {"run files": sorted(glob.glob(os.path.join(folder, "runs", "*.h5"))),
                 "study.nc": sorted(glob.glob(os.path.join(folder, "study.nc"))),
                 "summary.nc": sorted(glob.glob(os.path.join(folder, "summary.nc")))}
        runs = max(len(found["run files"]), 1)
        name = os.path.basename(os.path.normpath(folder))
        total = [0, 0]
        for kind, files in found.items():
            if not files:
                continue
            disk, pack = sum(os.path.getsize(p) for p in files), pack_bytes(files)
            total = [total[0] + disk, total[1] + pack]
            print("%-20s %-11s %6d %10d %10d %10.0f %10.0f" % (name, kind, len(files), disk, pack, disk / runs,
                                                            pack / runs))
        print("%-20s %-11s %6s %10d %10d %10.0f %10.0f" % (name, "all", "", total[0], total[1], total[0] / runs,
                                                        total[1] / runs))


def _encoding(ds, rule):
    """The store's encoding with zlib by ``rule``: 'none', 'all', 'floats' (the float data variables, whatever
    their size: the rule before the diet) or a threshold in bytes (the present rule at 4096)."""
    from results_schema import netcdf
    enc = netcdf.encoding(ds, compress=False)
    for name, var in ds.variables.items():
        if rule == "floats":
            chosen = var.dtype.kind == "f" and name not in ds.coords
        else:
            chosen = var.ndim and (rule == "all" or (rule != "none" and netcdf.stored_bytes(var.values) >= rule))
        if chosen:
            enc[name].update(netcdf.ZLIB)
    return enc


def netcdf_rules(paths):
    import xarray as xr
    from results_schema import netcdf
    rules = ["floats", "none", "all", 2048, 4096, 8192, 16384, 65536]
    print("%-28s" % "kB on disk / kB deflated" + "".join("%14s" % r for r in rules))
    out = tempfile.mktemp(suffix=".nc")
    try:
        for path in paths:
            ds = netcdf._missing_text_as_empty(xr.load_dataset(path))
            row = []
            for rule in rules:
                ds.to_netcdf(out, engine="netcdf4", format="NETCDF4", encoding=_encoding(ds, rule))
                disk, packed = deflated(out)
                row.append("%d / %d" % (disk // 1000, packed // 1000))
            label = os.path.join(os.path.basename(os.path.dirname(os.path.abspath(path))), os.path.basename(path))
            print("%-28s" % label + "".join("%14s" % r for r in row))
    finally:
        if os.path.exists(out):
            os.remove(out)


def _rewrite(path, out, index_compressed=True, flag_dtype=None):
    """Write the arrays and attributes of run file ``path`` into ``out`` through output.py's writer."""
    import h5py
    from results_schema import layout
    from yade_scripts import output
    fields_of = {"series": layout.RUN_SERIES, "frames": layout.FRAME_FIELDS}
    compression = output.COMPRESSION
    with h5py.File(path, "r") as src, h5py.File(out, "w", libver=output.FILE_FORMAT) as dst:
        for key, value in src.attrs.items():
            dst.attrs[key] = value
        groups = [g for g in ("series", "frames") if g in src]
        groups += ["snapshots/" + s for s in src.get("snapshots", {})]
        for name in groups:
            fields = fields_of.get(name, layout.SNAPSHOT_FIELDS)
            group = dst.create_group(name)
            for key, value in src[name].attrs.items():
                group.attrs[key] = value
            for field, var in fields.items():
                data = src[name][field][()]
                if field == "is_intruder" and flag_dtype:
                    data, var = data.astype(flag_dtype), layout.Var(var.units, var.long_name, flag_dtype, var.dims)
                output._write_array(group, field, data, var)
            if not index_compressed:
                output.COMPRESSION = {}  # the index as written before the diet: create_dataset without filters
            try:
                output._name_dimensions(group, fields)
            finally:
                output.COMPRESSION = compression


def run_file_choices(paths):
    out = tempfile.mktemp(suffix=".h5")
    print("%-28s %-44s %10s %10s" % ("run file", "written", "disk", "deflated"))
    try:
        for path in paths:
            for label, kw in (("as now", {}),
                              ("indices uncompressed", dict(index_compressed=False)),
                              ("indices uncompressed, is_intruder int64", dict(index_compressed=False,
                                                                               flag_dtype="int64"))):
                _rewrite(path, out, **kw)
                disk, packed = deflated(out)
                print("%-28s %-44s %10d %10d" % (os.path.basename(path), label, disk, packed))
    finally:
        if os.path.exists(out):
            os.remove(out)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("paths", nargs="+")
    mode = parser.add_mutually_exclusive_group()
    mode.add_argument("--netcdf", action="store_true", help="the paths are store files: compare zlib rules")
    mode.add_argument("--run-file", action="store_true", help="the paths are run files: compare their storage")
    args = parser.parse_args(argv)
    np.seterr(all="ignore")
    if args.netcdf:
        netcdf_rules(args.paths)
    elif args.run_file:
        run_file_choices(args.paths)
    else:
        folders(args.paths)


if __name__ == "__main__":
    main()
