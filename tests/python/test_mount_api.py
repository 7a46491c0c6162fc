# tests/python/test_mount_api.py: the mount quantities of contract section 10 read through the
# module equal what the vibopt command writes for the same file, to the last digit it prints
# (results.json %.10g, the CSVs %.9g): per mount and load case moment and tangent_stiffness
# (10.4, 10.6), a link's mounts and bodies (10.5), isolation_db per grid point and its minimum
# (10.6), an amplitude axis' amplitude per grid point (10.2), a mount axis' storage rate and
# loss angle at the spec_frequencies (10.7). tests/test_api_mount.c checks the same against
# closed forms.
import csv
import json
import os
import re
import subprocess

import numpy as np
import pytest

import vibopt
from conftest import ROOT, problem_path

SMALL = """vibopt: 1
name: ampl-attach
units: {length: mm, stiffness: N/mm, damping: N*s/mm}
bodies:
  - {name: b, mass: 100 kg, cog: [0, 0, 0], inertia: {Ixx: 10, Iyy: 10, Izz: 10}}
mounts:
  - {name: m1, position: [100, 100, 0], stiffness: [100, 100, 100], damping: [0.2, 0.2, 0.2], dynamic: {w: {amplitudes: [{amplitude: 0.01 mm, ratio: 1.6, loss_factor: 0.05}, {amplitude: 1 mm, ratio: 1.1, loss_factor: 0.2}]}}, attachment: {stiffness: [400, 400, 400], damping: [0.5, 0.5, 0.5]}}
  - {name: m2, position: [-100, 100, 0], stiffness: [100, 100, 100], damping: [0.2, 0.2, 0.2], dynamic: {w: {amplitudes: [{amplitude: 0.01 mm, ratio: 1.6, loss_factor: 0.05}, {amplitude: 1 mm, hydro: {track_frequency: 11 Hz, track_damping: 0.3, notch_frequency: 7 Hz, high_frequency_ratio: 2.2}}]}}}
  - {name: m3, position: [100, -100, 0], stiffness: [100, 100, 100], loss_factor: 0.1, rotational_stiffness: [10, 20, 30]}
  - {name: m4, position: [-100, -100, 0], stiffness: [100, 100, 100], dynamic: {table: {columns: [frequency, storage_rate, loss_angle], rows: [[5 Hz, 90 N/mm, 4 deg], [20 Hz, 110 N/mm, 9 deg], [100 Hz, 150 N/mm, 14 deg]]}}}
loads:
  - {name: weight, gravity: true}
  - {name: push, gravity: true, body: b, force: [100 N, 50 N, 0], moment: [5 N*m, 0, 3 N*m]}
harmonics:
  - {name: h, body: b, force: [0, 0, 200 N], moment: [0, 10 N*m, 0], range: [2 Hz, 30 Hz], points: 29}
spec_frequencies: [10 Hz, 25 Hz, 100 Hz]
"""


def j(v):
    """A number as results.json prints it."""
    v = float(v)
    return None if not np.isfinite(v) else "0" if v == 0 else "%.10g" % v


def c(v):
    """A number as a CSV cell prints it (empty: not available)."""
    v = float(v)
    return "" if not np.isfinite(v) else "%.9g" % (0.0 if v == 0 else v)


def js(x):
    return [None if v is None else j(v) for v in x]


def command_run(command, path, out, analyze=True):
    args = [command, "--quiet", "--no-plots", "--out", str(out), path]
    subprocess.run(args[:1] + (["--analyze"] if analyze else []) + args[1:], check=True,
                   capture_output=True, cwd=out.parent)
    with open(out / "results.json", encoding="utf-8") as f:
        return json.load(f)


def rows(path):
    with open(path, newline="", encoding="utf-8") as f:
        return list(csv.DictReader(f))


def small_file(tmp_path, extra=""):
    path = tmp_path / "ampl.problem"
    path.write_text(SMALL + extra)
    return str(path)


CASES = ["fwd-pendulum", "small", "small-modes-amplitude", "attach-sdof", "attach-shock-damped"]


def case_path(name, tmp_path):
    if name == "small":
        return small_file(tmp_path)
    if name == "small-modes-amplitude":   # the modes, and mounts.csv's rates, at 0.1 mm
        return small_file(tmp_path, "dynamic_amplitude: {modes: 0.1 mm, shock: 0.5 mm}\n")
    if name == "fwd-pendulum":
        return problem_path("fwd-pendulum.problem")
    return os.path.join(ROOT, "tests", "problems", name + ".problem")


def check_design(p, r, want, out):
    """Everything section 10 adds to one design's results.json and CSVs against r (the
    module's Results of p)."""
    mounts = p.names("mounts")
    for jm in want["design"]["mounts"]:
        body, to = p.mount_bodies(jm["name"])
        assert (body, to or "ground") == (jm["body"], jm["to"]), jm["name"]
        item = p.mounts[jm["name"]]
        assert js(item.position) == js(jm["position"])
        assert js(item.orientation) == js(jm["orientation"])
    for lc in want["static"]:
        s = r.static[lc["load"]]
        for k, jm in enumerate(lc["mounts"]):
            assert jm["name"] == mounts[k]
            for key in ("moment", "tangent_stiffness", "deflection", "force"):
                assert js(getattr(s, key)[k]) == js(jm[key]), (lc["load"], jm["name"], key)
    checked = 0
    for jh in want["harmonic"]:
        h = r.harmonic[jh["name"]]
        table = rows(out / jh["csv"])
        assert [c(f) for f in h.frequency_hz] == [x["frequency_hz"] for x in table]
        for k, jm in enumerate(jh["mounts"]):
            name = jm["name"]
            if "isolation_db" in jm:
                iso = h.isolation_db[:, k, :]
                low = [np.nanmin(iso[:, a]) if np.isfinite(iso[:, a]).any() else np.nan
                       for a in range(3)]
                assert js(low) == js(jm["isolation_db"]), (jh["name"], name)
            for a, ax in enumerate("uvw"):
                col = "%s.isolation_db_%s" % (name, ax)
                if col in table[0]:
                    assert [c(v) for v in h.isolation_db[:, k, a]] == [x[col] for x in table]
                    checked += 1
                col = "%s.amplitude_%s" % (name, ax)
                if col in table[0]:   # the amplitude the rate belongs to: the mount's own
                    assert [c(v) for v in h.own_deflection[:, k, a]] == [x[col] for x in table]
                    checked += 1
                elif h.own_deflection is not None:   # no amplitude list on this axis
                    assert np.isnan(h.own_deflection[:, k, a]).all()
    sheet = rows(out / "mounts.csv")
    heads = sorted({m.group(1) for key in sheet[0]
                    for m in [re.match(r"storage_rate_u_(.*)Hz \[N/m\]$", key)] if m})
    exact = {"%.6g" % f: f for f in (2 * 700 / 60, 10.0, 25.0, 100.0)}
    for row in sheet:
        for head in heads:
            x = r.mount_rate(row["mount"], exact[head])
            for a, ax in enumerate("uvw"):
                assert c(x.storage[a]) == row["storage_rate_%s_%sHz [N/m]" % (ax, head)]
                assert c(x.loss_angle[a]) == row["loss_angle_%s_%sHz [rad]" % (ax, head)]
                checked += 1
    return checked


@pytest.mark.parametrize("name", CASES)
def test_section_10_equals_command(name, command, tmp_path):
    path = case_path(name, tmp_path)
    want = command_run(command, path, tmp_path / "out")
    p = vibopt.load(path)
    r = p.analyze()
    assert check_design(p, r, want, tmp_path / "out") > 0


def test_optimised_catalogue_attachments_equal_command(command, tmp_path):
    """attach-catalogue.problem: only the optimised design's parts carry attachments."""
    path = os.path.join(ROOT, "tests", "problems", "attach-catalogue.problem")
    want = command_run(command, path, tmp_path / "out", analyze=False)
    run = vibopt.load(path).optimize()
    assert check_design(run.problem, run.results, want, tmp_path / "out") > 0
    iso = want["harmonic"][0]["mounts"][0]["isolation_db"]
    assert all(v is not None for v in iso)


def test_link_mounts(tmp_path):
    p = vibopt.load(problem_path("fwd-pendulum.problem"))
    assert p.mount_bodies("torque-rod.from") == ("torque-rod", "powertrain")
    assert p.mount_bodies("torque-rod.to") == ("torque-rod", None)
    assert p.mount_bodies(0) == ("powertrain", None)
    with pytest.raises(KeyError):
        p.mount_bodies("no-such-mount")
    with pytest.raises(IndexError):
        p.mount_bodies(4)
    with pytest.raises(TypeError):
        p.mount_bodies(None)
    # local u along the rod, from -> to: the first column of Rz(c) Ry(b) Rx(a)
    a, b, cc = p.mounts["torque-rod.from"].orientation
    u = [np.cos(cc) * np.cos(b), np.sin(cc) * np.cos(b), -np.sin(b)]
    rod = np.array([-510, 60, -290]) - np.array([-330, 60, -270])
    assert np.allclose(u, rod / np.linalg.norm(rod), rtol=0, atol=1e-15)


def test_mount_rate_closed_form_and_errors(tmp_path):
    p = vibopt.loads(SMALL, "ampl.problem")
    r = p.analyze()
    x = r.mount_rate("m4", 10.0)   # the table, linear in frequency: 90 + 20 * 5 / 15 N/mm
    assert np.allclose(x.storage, 90e3 + 20e3 / 3, rtol=1e-14)
    assert np.allclose(x.loss_angle, np.radians(4 + 5 / 3), rtol=1e-14)
    x = r.mount_rate(2, 25.0)      # k (1 + i eta)
    assert np.allclose(x.storage, 1e5, rtol=1e-15)
    assert np.allclose(x.loss_angle, np.arctan(0.1), rtol=1e-15)
    with pytest.raises(vibopt.Error) as e:
        r.mount_rate("m1", 2e7)
    assert e.value.message.startswith("mount_rate(): frequency 2e+07 Hz: ")
    assert e.value.status == "EARG"
    with pytest.raises(vibopt.Error):
        r.mount_rate("m1", -1.0)
    with pytest.raises(KeyError):
        r.mount_rate("m9", 10.0)
    with pytest.raises(AttributeError):   # no operating point's tangents without shocks
        p.analyze(analyses="modes").mount_rate("m1", 10.0)


def test_every_attribute_dir_names_is_readable():
    """dir() of an item and the NoSuchAttribute message name the numeric keys: each reads.
    (A load case's list named 'acceleration', which is no key, and left out crank_torque.)"""
    p = vibopt.load(problem_path("fwd-pendulum.problem"))
    for items in (p.mounts, p.bodies, p.loads):
        for item in items.values():
            names = [n for n in dir(item) if n not in ("name", "key", "text", "set_text")]
            assert names
            for n in names:
                getattr(item, n)
    assert "crank_torque" in dir(p.loads["wot-1st"])
    assert p.loads["wot-1st"].crank_torque == -2880.0
