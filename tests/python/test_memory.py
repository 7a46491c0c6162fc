# tests/python/test_memory.py: the module frees what it makes: Results, their records and
# results.json, the analyses, copies and studies do not pile up over many calls (Python
# objects measured by tracemalloc, the library's memory by the resident size).
import gc
import tracemalloc

import vibopt


def rss_kb():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * 4


def tour(p):
    r = p.analyze()
    r.modes.frequency_hz, r.modes.ked, r.static["weight"].deflection
    r.harmonic["unbalance"].amplitude, r.harmonic["unbalance"].mount_peaks.peak_force
    r.shock["vertical-shock"].peak_deflection, r.tra, r.center_of_stiffness
    r.json
    q = p.copy()
    q.mounts["front-left"].stiffness = [2e5, 2e5, 4e5]
    try:
        q.mounts["front-left"].stiffness = [-1, 0, 0]
    except vibopt.Error:
        pass
    return q.analyze(analyses="modes").modes.frequency_hz


def test_no_growth(engine):
    tracemalloc.start()
    for _ in range(100):   # what is allocated once (caches, interned names) is allocated
        tour(engine)
    gc.collect()
    before, rss0 = tracemalloc.get_traced_memory()[0], rss_kb()
    for _ in range(300):
        tour(engine)
    gc.collect()
    grown, rss1 = tracemalloc.get_traced_memory()[0] - before, rss_kb()
    tracemalloc.stop()
    assert grown < 64 * 1024, grown          # one results.json alone is ~100 kB as objects
    assert rss1 - rss0 < 8 * 1024, (rss0, rss1)   # an analysis is tens of kB
