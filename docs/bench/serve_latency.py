#!/usr/bin/env python3
"""Request latency and memory of `bdtm serve`.

Starts the release binary on a free port, sends 1,000 requests to each measured route one
after another (the page's pattern: one client), and prints the median and 99th percentile
latency per route with the server's resident memory (VmRSS) and its peak (VmHWM) after them.

    cargo build --release
    python3 docs/bench/serve_latency.py [N]
"""
import json
import pathlib
import statistics
import subprocess
import sys
import time
import tomllib
import urllib.request

ROOT = pathlib.Path(__file__).resolve().parents[2]
N = int(sys.argv[1]) if len(sys.argv) > 1 else 1000


def post(url, body, content_type="application/json"):
    request = urllib.request.Request(url, data=body, headers={"Content-Type": content_type})
    start = time.perf_counter()
    with urllib.request.urlopen(request) as response:
        response.read()
        status = response.status
    return time.perf_counter() - start, status


def memory(pid):
    fields = {}
    for line in pathlib.Path(f"/proc/{pid}/status").read_text().splitlines():
        key, _, value = line.partition(":")
        fields[key] = value.strip()
    return fields["VmRSS"], fields["VmHWM"]


def main():
    binary = ROOT / "target" / "release" / "bdtm"
    server = subprocess.Popen([binary, "serve", "--port", "0"], stdout=subprocess.PIPE, text=True)
    try:
        url = next(w for w in server.stdout.readline().split() if w.startswith("http://"))
        golden = json.dumps(tomllib.loads((ROOT / "examples" / "spreadsheet.toml").read_text())).encode()
        clay = (ROOT / "examples" / "uncertain-clay.toml").read_bytes()
        routes = [
            ("POST /api/evaluate (spreadsheet case, JSON)", url + "api/evaluate", golden, "application/json", N),
            ("POST /api/evaluate?format=html", url + "api/evaluate?format=html", golden, "application/json", N),
            ("POST /api/chart/dpw-vs-k", url + "api/chart/dpw-vs-k", golden, "application/json", N),
            ("POST /api/chart/tractive-force", url + "api/chart/tractive-force", golden, "application/json", N),
            ("POST /api/risk (uncertain-clay, 5 vehicles, 5 inputs, the most samples a request may ask)", url + "api/risk", clay, "application/toml", max(N // 10, 20)),
        ]
        print(f"bdtm serve at {url}, one client, requests one after another")
        for name, target, body, content_type, count in routes:
            for _ in range(10):
                post(target, body, content_type)
            times = []
            for _ in range(count):
                seconds, status = post(target, body, content_type)
                assert status == 200, status
                times.append(seconds * 1000)
            times.sort()
            p99 = times[min(len(times) - 1, int(0.99 * len(times)))]
            print(f"{name}: {count} requests, median {statistics.median(times):.2f} ms, p99 {p99:.2f} ms, max {times[-1]:.2f} ms")
        # The largest requests the server takes: every key of a scenario (rigid and
        # Wong-Reece wheels, bulldozing, WES with NRMM's VCI), as many vehicles as allowed.
        every = tomllib.loads((ROOT / "examples" / "every-key.toml").read_text())

        def largest(count, uncertain):
            tree = json.loads(json.dumps(every))
            base = tree["vehicle"]
            tree["vehicle"] = [dict(base[i % len(base)], name=f"v{i}") for i in range(count)]
            tree.pop("uncertainty", None)
            if uncertain:
                names = ["cohesion", "friction_angle_deg", "kc", "kphi", "n", "k1", "k2"]
                tree["uncertainty"] = {f"soil.{k}": {"dist": "lognormal", "cv": 0.1} for k in names}
            return json.dumps(tree).encode()

        print("the largest requests the server accepts (examples/every-key.toml, many vehicles):")
        for name, path, body in [
            ("evaluate, 64 vehicles", "api/evaluate", largest(64, False)),
            ("chart dpw-vs-k, 7 vehicles", "api/chart/dpw-vs-k", largest(7, False)),
            ("chart wheel-vs-slip (Wong-Reece at 101 slips)", "api/chart/wheel-vs-slip?index=1", largest(2, False)),
            ("risk, 16 vehicles, 7 inputs", "api/risk", largest(16, True)),
            ("risk, 1 vehicle, 7 inputs", "api/risk", largest(1, True)),
        ]:
            times = sorted(post(url + path, body)[0] * 1000 for _ in range(100))
            print(f"  {name}: 100 requests, median {statistics.median(times):.1f} ms, p99 {times[98]:.1f} ms, max {times[-1]:.1f} ms")
        rss, hwm = memory(server.pid)
        print(f"server memory after the run: VmRSS {rss}, peak VmHWM {hwm}")
    finally:
        server.terminate()
        server.wait()


if __name__ == "__main__":
    main()
