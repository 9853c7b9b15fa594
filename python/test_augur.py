"""The augur Python module (ctest runs it with /usr/bin/python3 and PYTHONPATH set to the build's
python/ folder): a case changed by path, a run in process equal bitwise to the same run through
the command line and through C++ (tests/test_case.cpp), numpy series, the summary, the GIL
released during a run, Ctrl-C stopping a run cleanly, and the particles of every snapshot
handed to an observer in memory."""
import csv
import json
import os
import signal
import subprocess
import sys
import tempfile
import threading
import time

import numpy as np

import augur

SRC = os.environ["AUGUR_SOURCE_DIR"]
EXE = os.environ["AUGUR_EXE"]
SMALL = """augur: 1
name: small
seed: 3
time: {end_s: 0.006, rayleigh_fraction: 0.2}
materials:
  - {name: grains, youngs_modulus_Pa: 5.0e6, poisson_ratio: 0.3, density_kg_m3: 1000}
interactions:
  default: {friction: 0.5, restitution: 0.5}
domain: {lo_m: [0, 0, 0], hi_m: [0.02, 0.02, 0.04]}
walls:
  - {name: box, type: box, material: grains, lo_m: [0, 0, 0], hi_m: [0.02, 0.02, 0.04]}
fill:
  - {name: bed, region: {box: {lo_m: [0, 0, 0], hi_m: [0.02, 0.02, 0.04]}}, count: 300, material: grains,
     size: {diameter_m: 0.002}, velocity_jitter_m_s: 0.1}
output: {snapshot_interval_s: 0, series_interval_s: 0.0005, energy_balance: true}
"""  # the case of tests/test_case.cpp (kSmall): the command line, C++ run() and Python give one hash
failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


def parameters_by_path():
    c = augur.Case(os.path.join(SRC, "scenarios", "screw_conveyor.yaml"))
    c["screw.rpm"] = 45
    check(c["machine.drive.rpm"] == 45.0, "an alias sets its parameter")
    c["materials[0].density_kg_m3"] = 1100
    check(c["materials[0].density_kg_m3"] == 1100.0, "a parameter set by path reads back")
    c["materials[grains].density_kg_m3"] = 1150
    check(c["materials[0].density_kg_m3"] == 1150.0 and c["interactions.pairs[steel,grains].friction"] == 0.4,
          "a list element by its name, a pair by its materials")
    before = c["machine.gearbox.ratio"]
    try:
        c["machine.gearbox.ratio"] = -2
        check(False, "a bad value is refused")
    except augur.ScenarioError as e:
        check("machine.gearbox.ratio: '-2'; expected" in str(e), "a bad value is refused with its message: " + str(e))
    check(c["machine.gearbox.ratio"] == before, "a refused value leaves the case as it was")
    p = {x["path"]: x for x in c.params()}
    check(p["materials[0].density_kg_m3"]["unit"] == "kg/m^3" and p["materials[0].density_kg_m3"]["given"],
          "params() lists units and where a value came from")
    check(not p["health.max_speed_ratio"]["given"] and p["health.max_speed_ratio"]["value"] == 1.0, "and the defaults")
    d = c.copy()
    d["screw.rpm"] = 30
    check(c["screw.rpm"] == 45.0 and d["screw.rpm"] == 30.0, "a copy changes apart")


def same_as_the_command_line(tmp):
    path = os.path.join(tmp, "small.yaml")
    with open(path, "w") as f:
        f.write(SMALL)
    subprocess.run([EXE, "run", path, "--out", os.path.join(tmp, "cli"), "--threads", "1", "--quiet"], check=True)
    r = augur.Case(path).run(threads=1)
    with open(os.path.join(tmp, "cli", "summary.json")) as f:
        cli = json.load(f)
    check(r.state_hash == cli["state_hash"], "Python and the command line give the same state hash (%s, %s)" % (r.state_hash, cli["state_hash"]))
    with open(os.path.join(tmp, "cli", "series.csv")) as f:
        rows = list(csv.reader(f))
    names, values = rows[0], np.array(rows[1:], dtype=float)
    same = all(np.array_equal(r.series[n], values[:, k]) for k, n in enumerate(names))
    check(same and list(r.series) == names, "and the same series, bitwise")
    check(isinstance(r.series["kinetic_energy_J"], np.ndarray) and r.units["kinetic_energy_J"] == "J", "series are numpy arrays with units")
    check(r.summary["status"] == "completed" and r.summary["particles"] == 300, "the summary is summary.json's dict")
    check(not os.path.exists(os.path.join(tmp, "small")), "a run without out= writes no folder")
    two = augur.Case(path).run(threads=2, out=os.path.join(tmp, "two"))
    with open(os.path.join(tmp, "two", "summary.json")) as f:
        check(json.load(f)["state_hash"] == two.state_hash and two.summary["threads"] == 2, "out= writes the run folder")


def gil_released_and_ctrl_c(tmp):
    c = augur.Case(os.path.join(SRC, "scenarios", "drum.yaml"), ["fill[0].count=500", "machine.drive.start_s=0"])
    ticks = []
    stop = threading.Event()

    def count():
        while not stop.is_set():
            ticks.append(1)
            time.sleep(0.01)

    t = threading.Thread(target=count)
    t.start()
    threading.Timer(1.0, lambda: os.kill(os.getpid(), signal.SIGINT)).start()
    t0 = time.time()
    try:
        c.run(end_s=30.0, out=os.path.join(tmp, "drum"), quiet=True)
        check(False, "Ctrl-C stops the run")
    except KeyboardInterrupt:
        took = time.time() - t0
        check(took < 20, "Ctrl-C stops the run (after %.1f s)" % took)
    stop.set()
    t.join()
    check(len(ticks) > 20, "other Python threads run during a run (the GIL is released: %d ticks)" % len(ticks))
    check(os.path.exists(os.path.join(tmp, "drum", "checkpoint.bin")), "the interrupted run wrote its checkpoint")
    with open(os.path.join(tmp, "drum", "summary.json")) as f:
        check(json.load(f)["status"] == "interrupted", "and says it was interrupted")


def snapshots_in_memory(tmp):
    path = os.path.join(tmp, "small.yaml")
    with open(path, "w") as f:
        f.write(SMALL)
    seen = []
    r = augur.Case(path, ["output.snapshot_interval_s=0.002"]).run(threads=1, on_snapshot=seen.append)
    times = [p["time_s"] for p in seen]
    # snapshots fall on whole steps (dt = 1.99701e-5 s here), the last on the run's end
    check(len(seen) == 5 and times[0] == 0 and np.allclose(np.diff(times[:4]), 0.002, rtol=0.01) and times[-1] >= 0.006,
          "on_snapshot sees the first state, every snapshot and the last (%s)" % times)
    last = seen[-1]
    check(last["position_m"].shape == (300, 3) and last["velocity_m_s"].shape == (300, 3) and len(last["id"]) == 300,
          "as numpy arrays, (n, 3) for vectors")
    check(np.allclose(last["mass_kg"], 1000 * 4 / 3 * np.pi * last["radius_m"] ** 3, rtol=1e-12), "with each particle's mass")
    ke = 0.5 * np.sum(last["mass_kg"][:, None] * last["velocity_m_s"] ** 2)
    check(abs(ke - r.series["kinetic_energy_J"][-1]) <= 1e-9 * max(ke, 1e-30) + 1e-15,
          "the last snapshot is the run's final state (kinetic energy %.6e against the series' %.6e)" % (ke, r.series["kinetic_energy_J"][-1]))
    check(r.state_hash == augur.Case(path).run(threads=1).state_hash, "an observer does not change the run")

    def fail(p):
        if p["time_s"] > 0.001:
            raise RuntimeError("observer failed")
    try:
        augur.Case(path, ["output.snapshot_interval_s=0.002"]).run(threads=1, on_snapshot=fail, quiet=True)
        check(False, "an exception in on_snapshot stops the run")
    except RuntimeError as e:
        check(str(e) == "observer failed", "an exception in on_snapshot stops the run and is raised: " + str(e))


with tempfile.TemporaryDirectory() as tmp:
    parameters_by_path()
    same_as_the_command_line(tmp)
    snapshots_in_memory(tmp)
    gil_released_and_ctrl_c(tmp)
sys.exit(1 if failures else 0)
