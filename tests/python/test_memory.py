# tests/python/test_memory.py: the module frees what it makes: Results, their records and
# results.json, the analyses, copies and studies do not pile up over many calls (Python
# objects measured by tracemalloc, the library's memory by the resident size and malloc's
# count); a dropped Run (its Results hold it, it holds them) is collected.
import gc
import tracemalloc

import vibopt


def rss_kb():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * 4


def malloc_used_kb():
    """The bytes malloc has handed out and not had back (glibc's mallinfo2), kB: unlike
    the resident size, not moved by the allocator's heap growing and trimming."""
    import ctypes

    class MallInfo2(ctypes.Structure):
        _fields_ = [(n, ctypes.c_size_t) for n in ("arena", "ordblks", "smblks", "hblks",
                                                   "hblkhd", "usmblks", "fsmblks",
                                                   "uordblks", "fordblks", "keepcost")]
    libc = ctypes.CDLL(None)
    libc.mallinfo2.restype = MallInfo2
    m = libc.mallinfo2()
    return (m.uordblks + m.hblkhd) // 1024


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


def test_a_dropped_run_is_freed(engine):
    # Run.results and Run.initial keep their Run alive (they read its pipeline) and the Run
    # holds them: the cycle must be collectable, else every optimize() keeps its pipeline,
    # both analyses and the optimum's copy for good
    run = engine.optimize(starts=1, max_evaluations=30)
    res = run.results
    assert run.initial is not None
    freq = res.modes.frequency_hz.copy()
    del run
    gc.collect()
    assert (res.modes.frequency_hz == freq).all()   # the Results still read their Run
    del res
    for _ in range(3):
        engine.optimize(starts=1, max_evaluations=30)
    gc.collect()
    used0 = malloc_used_kb()
    for _ in range(10):
        engine.optimize(starts=1, max_evaluations=30)
    gc.collect()
    grown = malloc_used_kb() - used0
    assert grown < 1024, grown   # ~890 kB a run when the Runs were kept
