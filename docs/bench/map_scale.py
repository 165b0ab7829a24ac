#!/usr/bin/env python3
"""A stochastic mobility map at the size of Gonzalez, Jayakumar and Iagnemma (J. Terramechanics
69, 2017): a 2000 x 2000 synthetic terrain (4·10^6 cells of 10 m), the golden case's tracked
and wheeled vehicles at 3000 lb (examples/maps/heavy-golden.toml), 100 samples a cell, on a
dask.distributed LocalCluster of 1 and of 2 worker processes (one thread each).

    python3 docs/bench/map_scale.py [--size 2000] [--samples 100] [--chunk 250] [--workers 1,2]
                                    [--stream FOLDER] [--gdal-cache MB]

needs `bekker` with its maps extra, built as a user builds it (pip install
"./bekker-py[maps]", the release profile: a dev build is several times slower). The terrain
is made in this process, chunked and persisted on the cluster's workers before the clock
starts, so that the time is the map's alone. Printed for each cluster: the wall time, the
cells·samples per second (each sample evaluates both vehicles), the speed-up over one worker,
the peak resident memory of each worker (its own: the VmHWM of its address space, not its
ru_maxrss, which Linux carries over from the parent through fork and exec, so that a worker
spawned by this process after it made the terrain "peaks" at this process's peak; it holds
its share of the terrain's chunks besides the chunks it computes), and from the rate the time a 10^8-cell
region would take on that many workers and how many workers would do it in an hour.

With ``--stream FOLDER`` the map is made as one too large for the cluster's memory is: the
terrain is written to FOLDER as GeoTIFFs (one a variable) before the clock starts, the workers
read it by chunks (``maps.open_terrain(files, chunks=...)``) and write P(GO) by chunks to
FOLDER/pgo.tif (``.rio.to_raster`` with a cluster-wide lock), so that no worker holds more
than the chunks it computes. GDAL's block cache (5 % of the machine's memory a process, by
default) keeps the tiles a worker has read, so a worker's peak still grows with its share of
the terrain until the cache is full; ``--gdal-cache MB`` sets GDAL_CACHEMAX in the workers'
environment, which bounds it, and a worker's peak is then the chunk's, not the map's.
"""

import argparse
import importlib
import json
import math
import os
import resource
import time
from pathlib import Path
from typing import Any, Dict, List

import bekker
import bekker.maps as maps

ROOT = Path(__file__).resolve().parents[2]


def peak_rss_mb() -> float:
    """This process's own peak resident memory, MB: the high-water mark of its address space
    (VmHWM, in KB), which starts afresh at its exec; where /proc has none, ru_maxrss (KB),
    which a spawned worker inherits from the process that started it."""
    try:
        with open("/proc/self/status", encoding="ascii") as status:
            for line in status:
                if line.startswith("VmHWM:"):
                    return int(line.split()[1]) / 1024.0
    except OSError:
        pass
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def run(workers: int, terrain: Any, scenario: Any, args: argparse.Namespace) -> Dict[str, Any]:
    """The map on a LocalCluster of ``workers`` processes: its time and the workers' memory."""
    distributed: Any = importlib.import_module("dask.distributed")
    with distributed.LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                                  dashboard_address=None, memory_limit="8GiB") as cluster, \
            distributed.Client(cluster) as client:
        chunked = terrain.chunk({"y": args.chunk, "x": args.chunk})
        chunked = client.persist(chunked)
        distributed.wait(chunked)
        start = time.perf_counter()
        m = maps.mobility(chunked, scenario, samples=args.samples, seed=1)
        m = m.compute()
        seconds = time.perf_counter() - start
        memory = sorted(client.run(peak_rss_mb).values())
    cells = terrain.sizes["y"] * terrain.sizes["x"]
    return {"workers": workers, "seconds": seconds, "rate": cells * args.samples / seconds,
            "memory_mb": memory, "mean_p_go": [float(v) for v in m["p_go"].mean(("y", "x"))],
            "refused": int(m["refused"].sum())}


def stream(workers: int, files: List[Path], scenario: Any,
           args: argparse.Namespace) -> Dict[str, Any]:
    """The map on a LocalCluster of ``workers`` processes, read from and written to GeoTIFFs
    by chunks: its time and the workers' memory."""
    distributed: Any = importlib.import_module("dask.distributed")
    out = Path(args.stream) / "pgo.tif"
    with distributed.LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                                  dashboard_address=None, memory_limit="8GiB") as cluster, \
            distributed.Client(cluster) as client:
        start = time.perf_counter()
        terrain = maps.open_terrain(files, chunks={"y": args.chunk, "x": args.chunk})
        m = maps.mobility(terrain, scenario, samples=args.samples, seed=1)
        m["p_go"].rio.to_raster(out, tiled=True, lock=distributed.Lock("pgo"))
        seconds = time.perf_counter() - start
        memory = sorted(client.run(peak_rss_mb).values())
        cells = terrain.sizes["y"] * terrain.sizes["x"]
    return {"workers": workers, "seconds": seconds, "rate": cells * args.samples / seconds,
            "memory_mb": memory, "written": str(out)}


def write_terrain(terrain: Any, folder: Path) -> List[Path]:
    """The terrain's variables as GeoTIFFs in ``folder``, one a variable (its name the
    file's stem, which ``open_terrain`` reads it back by)."""
    folder.mkdir(parents=True, exist_ok=True)
    files = []
    for name, variable in terrain.data_vars.items():
        path = folder / f"{name}.tif"
        variable.rio.to_raster(path, tiled=True)
        files.append(path)
    return files


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--size", type=int, default=2000, help="cells a side (default 2000)")
    parser.add_argument("--samples", type=int, default=100, help="samples a cell (default 100)")
    parser.add_argument("--chunk", type=int, default=250, help="cells a side of a chunk")
    parser.add_argument("--workers", default="1,2", help="cluster sizes, comma-separated")
    parser.add_argument("--stream", help="read the terrain from and write P(GO) to GeoTIFFs "
                        "in this folder, by chunks")
    parser.add_argument("--gdal-cache", type=int, help="GDAL's block cache in each worker, "
                        "MB (GDAL_CACHEMAX; default GDAL's own, 5 %% of the memory)")
    args = parser.parse_args()
    if args.gdal_cache is not None:
        # The workers are spawned after this, so they read it from the environment they
        # inherit; GDAL reads it when a process first uses its block cache.
        os.environ["GDAL_CACHEMAX"] = str(args.gdal_cache)
    scenario = bekker.Scenario.from_file(ROOT / "examples" / "maps" / "heavy-golden.toml")
    made = time.perf_counter()
    terrain = maps.synthetic_terrain((args.size, args.size), 10.0, seed=1)
    print(f"terrain: {args.size} x {args.size} cells, made in {time.perf_counter() - made:.1f} s; "
          f"chunks of {args.chunk} x {args.chunk} "
          f"({args.chunk**2 * 8 * len(terrain.data_vars) / 2**20:.1f} MB of inputs each)")
    files = write_terrain(terrain, Path(args.stream)) if args.stream else []
    results: List[Dict[str, Any]] = []
    for workers in [int(w) for w in args.workers.split(",")]:
        if args.stream:
            result = stream(workers, files, scenario, args)
        else:
            result = run(workers, terrain, scenario, args)
        results.append(result)
        one = results[0]["rate"] / results[0]["workers"]
        # The seconds a 10^8-cell region takes at this cluster's rate.
        region = 1e8 * args.samples / result["rate"]
        print(f"{workers} worker(s): {result['seconds']:.1f} s, "
              f"{result['rate']:.3g} cells·samples/s ({result['rate'] / one:.2f}x one worker's "
              f"rate), worker peak memory {', '.join(f'{m:.0f}' for m in result['memory_mb'])} "
              f"MB; a 10^8-cell region: {region / 3600:.2f} h on {workers}, "
              f"{region * workers / 3600:.1f} worker-hours, "
              f"{math.ceil(region * workers / 3600):d} workers for one hour")
    print(json.dumps(results))


if __name__ == "__main__":
    main()
