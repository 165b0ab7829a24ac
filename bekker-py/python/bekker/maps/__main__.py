"""``python -m bekker.maps TERRAIN.tif … --scenario FILE --out pgo.tif [--png map.png]``: a
mobility map from GeoTIFFs, for users who do not write Python. The P(GO) of each vehicle is
written as one band of ``--out`` (named by the vehicle), with the terrain's CRS and
transform; a progress bar shows the chunks done."""

from __future__ import annotations

import argparse
import contextlib
import importlib
import os
import sys
import tempfile
from pathlib import Path
from typing import Any, List, Optional, Sequence

import bekker
from bekker import maps


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="python -m bekker.maps",
        description="A stochastic mobility map: P(GO) of each vehicle of a scenario over "
                    "terrain rasters (GeoTIFFs whose bands are named by soil keys, KEY_sd, "
                    "KEY_cv or elevation, in the scenario's units; x and y in metres).")
    parser.add_argument("terrain", nargs="+", help="GeoTIFF files (a one-band file is named "
                        "by its stem: kphi.tif is kphi)")
    parser.add_argument("--scenario", required=True, help="the scenario file (TOML or JSON)")
    parser.add_argument("--out", required=True, help="the GeoTIFF to write: P(GO), a band a "
                        "vehicle")
    parser.add_argument("--png", help="also a picture of the map (PNG)")
    parser.add_argument("--samples", type=int, default=200, help="samples a cell (10 to "
                        "10^8; default 200)")
    parser.add_argument("--seed", type=int, default=0, help="the map's seed (default 0)")
    parser.add_argument("--heading", type=float, help="the slope along this heading "
                        "(degrees clockwise from north) instead of the steepest")
    parser.add_argument("--chunk", type=int, default=256, help="cells a side of a task "
                        "(default 256)")
    parser.add_argument("--scheduler", help="a dask.distributed scheduler's address "
                        "(tcp://HOST:8786); default: the local threads")
    return parser


def _write(out: Path, inputs: Sequence[Path], write: Any) -> None:
    """Writes ``out`` through ``write(temporary path)``: a temporary file beside it renamed
    into place, never one of ``inputs``."""
    target = out.resolve()
    if any(target == p.resolve() for p in inputs):
        raise bekker.InputError(f"{out}: it is an input; write the map to another file", "out")
    fd, temporary = tempfile.mkstemp(prefix=f".{out.name}.", dir=target.parent)
    os.close(fd)
    try:
        write(temporary)
        os.replace(temporary, target)
    finally:
        if os.path.exists(temporary):
            os.remove(temporary)


def _client(scheduler: Optional[str]) -> Any:
    """A client of the cluster of ``scheduler`` (a context manager that makes it the active
    scheduler), or, without one, a context that leaves the local threads active."""
    if scheduler:
        distributed: Any = importlib.import_module("dask.distributed")
        return distributed.Client(scheduler)
    return contextlib.nullcontext()


def _compute(m: Any, scheduler: Optional[str]) -> Any:
    """The map computed with a progress bar: on the local threads, or on the active cluster
    of ``scheduler``."""
    # Dask is untyped: its modules are held as Any.
    if scheduler:
        distributed: Any = importlib.import_module("dask.distributed")
        persisted = distributed.get_client().persist(m)
        distributed.progress(persisted)
        print(file=sys.stderr)
        return persisted.compute()
    diagnostics: Any = importlib.import_module("dask.diagnostics")
    with diagnostics.ProgressBar(out=sys.stderr):
        return m.compute()


def main(argv: Optional[List[str]] = None) -> int:
    """Runs the command; the exit code (0, or 2 for bad input or a file that cannot be read,
    with the reason on standard error)."""
    args = _parser().parse_args(argv)
    try:
        if args.chunk < 2:
            raise bekker.InputError(f"--chunk {args.chunk}: a chunk is at least 2 cells a side",
                                    "chunk")
        scenario = bekker.Scenario.from_file(args.scenario)
        chunks = {"x": args.chunk, "y": args.chunk}
        terrain = maps.open_terrain(list(args.terrain), chunks=chunks)
        # The map's check of its cells runs when it is made, on the scheduler that computes
        # it: the client is open first.
        with _client(args.scheduler):
            m = maps.mobility(terrain, scenario, samples=args.samples, seed=args.seed,
                              heading_deg=args.heading)
            m = _compute(m, args.scheduler)
        inputs = [Path(p) for p in [args.scenario, *args.terrain]]
        p_go = m["p_go"].rio.write_crs(terrain.rio.crs) if terrain.rio.crs else m["p_go"]
        p_go.attrs["long_name"] = tuple(str(v) for v in m["vehicle"].values)
        _write(Path(args.out), inputs, lambda path: p_go.rio.to_raster(path, driver="GTiff"))
        if args.png:
            from bekker.maps._plot import figure

            fig = figure(m, title=f"P(GO), {args.samples} samples a cell")
            _write(Path(args.png), inputs, lambda path: fig.savefig(path, format="png", dpi=110))
        print(f"wrote {args.out}: {m.sizes['y']} x {m.sizes['x']} cells, "
              f"{len(m['vehicle'])} vehicles, {m.attrs['refused_cells']} cells refused, "
              f"{int(m['failed'].sum())} failed", file=sys.stderr)
    except (bekker.InputError, bekker.FileError) as error:
        print(f"python -m bekker.maps: error: {error}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
