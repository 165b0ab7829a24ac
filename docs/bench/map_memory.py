#!/usr/bin/env python3
"""Where a worker's memory goes in map_scale.py's --stream mode: a trace of every task on
every worker of a LocalCluster, the terrain read from GeoTIFFs by chunks and P(GO) written
by chunks, as map_scale.py --stream makes the map.

    python3 docs/bench/map_memory.py --size 1000 --folder FOLDER [--samples 100]
                                     [--chunk 250] [--workers 2]

FOLDER holds the terrain's GeoTIFFs (map_scale.py's, written there if it has none). Printed
as JSON for each worker: its own peak resident memory (VmHWM, the high-water mark of its
address space since its exec) beside its ru_maxrss (which Linux carries over from the
process that spawned it) and both as the worker started; at the moment of its highest
resident memory, Dask's managed memory (the bytes of the results it holds) and those results
by task prefix; and the task prefixes whose transitions raised ru_maxrss, by how much. The
process's own peak before the cluster started is printed too: a worker's ru_maxrss is at
least that. Run it with GDAL_CACHEMAX=64 in the environment to bound GDAL's block cache.
"""

import argparse
import collections
import importlib
import json
import resource
import sys
from pathlib import Path
from typing import Any, Dict

import psutil

import bekker
import bekker.maps as maps

sys.path.insert(0, str(Path(__file__).resolve().parent))
import map_scale  # noqa: E402 - beside this file, not a package

plugin: Any = importlib.import_module("distributed.diagnostics.plugin")


#: This process's own peak resident memory (VmHWM), MB: map_scale's measure.
vmhwm_mb = map_scale.peak_rss_mb


def maxrss_mb() -> float:
    """This process's ru_maxrss, MB (Linux gives KB)."""
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def prefix(key: Any) -> str:
    """The task prefix of a Dask key (its name without the token)."""
    name = key[0] if isinstance(key, tuple) else key
    return str(name).rsplit("-", 1)[0]


class Trace(plugin.WorkerPlugin):  # type: ignore[misc]
    """Per transition: whether ru_maxrss rose (by which task prefix), and at the highest
    resident memory what the worker held."""

    name = "trace"

    def setup(self, worker: Any) -> None:
        self.worker = worker
        self.process = psutil.Process()
        self.started = {"maxrss_mb": maxrss_mb(), "vmhwm_mb": vmhwm_mb()}
        self.last = maxrss_mb()
        self.raised: Dict[str, float] = collections.Counter()
        self.highest: Dict[str, Any] = {"rss_mb": 0.0}

    def transition(self, key: Any, start: str, finish: str, **kwargs: Any) -> None:
        now = maxrss_mb()
        if now > self.last:
            self.raised[prefix(key)] += now - self.last
            self.last = now
        rss = self.process.memory_info().rss / 2**20
        if rss > self.highest["rss_mb"]:
            held = collections.Counter(prefix(k) for k in self.worker.data)
            self.highest = {"rss_mb": rss, "managed_mb": self.worker.state.nbytes / 2**20,
                            "held": dict(held)}


def report(dask_worker: Any) -> Dict[str, Any]:
    """The trace of this worker."""
    trace = dask_worker.plugins["trace"]
    return {"vmhwm_mb": vmhwm_mb(), "maxrss_mb": maxrss_mb(), "at_start": trace.started,
            "at_highest_rss": trace.highest,
            "maxrss_raised_by": dict(collections.Counter(trace.raised).most_common(6))}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--size", type=int, default=1000, help="cells a side")
    parser.add_argument("--samples", type=int, default=100, help="samples a cell")
    parser.add_argument("--chunk", type=int, default=250, help="cells a side of a chunk")
    parser.add_argument("--workers", type=int, default=2, help="worker processes")
    parser.add_argument("--folder", required=True, help="the terrain's GeoTIFFs")
    args = parser.parse_args()
    distributed: Any = importlib.import_module("dask.distributed")
    scenario = bekker.Scenario.from_file(map_scale.ROOT / "examples" / "maps" / "heavy-golden.toml")
    folder = Path(args.folder)
    files = sorted(f for f in folder.glob("*.tif") if f.name != "pgo.tif")
    if not files:
        terrain = maps.synthetic_terrain((args.size, args.size), 10.0, seed=1)
        files = map_scale.write_terrain(terrain, folder)
    before = maxrss_mb()
    with distributed.LocalCluster(n_workers=args.workers, threads_per_worker=1, processes=True,
                                  dashboard_address=None, memory_limit="8GiB") as cluster, \
            distributed.Client(cluster) as client:
        client.register_plugin(Trace())
        terrain = maps.open_terrain(files, chunks={"y": args.chunk, "x": args.chunk})
        m = maps.mobility(terrain, scenario, samples=args.samples, seed=1)
        m["p_go"].rio.to_raster(folder / "pgo.tif", tiled=True, lock=distributed.Lock("pgo"))
        workers = client.run(report)
    print(json.dumps({"size": args.size, "this process's peak before the cluster (MB)": before,
                      "workers": workers}, indent=1))


if __name__ == "__main__":
    main()
