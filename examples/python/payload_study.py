"""The paper's payload study (Laughery, Gerhart and Goetz, TACOM 1999, Examples): DP/W of the
track and of the four 3x6 wheels against the payload, on the wet clay of Example 1, for three
values of kphi. One bekker.evaluate call a vehicle, on arrays broadcast like NumPy's.

    python examples/python/payload_study.py [docs/payload_study.png]
"""
import json
import sys
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

import bekker

scenario = bekker.Scenario.from_file(Path(__file__).parents[1] / "example1-clay-vehicles.toml")
tree = json.loads(scenario.to_json())
payload = np.linspace(0, 400, 41)[:, None]  # lb, one row a payload
kphi = np.array([1.0, 3.0, 10.0])[None, :]  # lb/in^(n+2), one column a kphi
figure, axes = plt.subplots(figsize=(9, 5), layout="constrained")
for vehicle, style in (("track", "-"), ("four-3x6", "--")):
    table = next(v for v in tree["vehicle"] if v["name"] == vehicle)
    out = bekker.evaluate({**table, "weight": table["weight"] + payload},
                          {**tree["soil"], "kphi": kphi}, tree["operating"], units="imperial")
    for k in range(kphi.shape[1]):
        axes.plot(payload[:, 0], out["dp_per_weight"][:, k], style, color=f"C{k}", linewidth=2,
                  label=f"{vehicle}, kφ = {kphi[0, k]:g} lb/in^(n+2)")
axes.set(xlabel="payload (lb)", ylabel="DP/W", title="Wet clay (Example 1): DP/W against payload")
axes.axhline(0.0, color="grey", linewidth=0.8)
figure.legend(loc="outside right upper")
figure.savefig(sys.argv[1] if len(sys.argv) > 1 else "payload_study.png", dpi=150)
