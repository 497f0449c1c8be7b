"""Repeated calls do not grow the process: records, arrays and models are freed."""

import gc

import nsprc


def _resident_bytes():
    with open("/proc/self/statm") as f:
        pages = int(f.read().split()[1])
    import resource
    return pages * resource.getpagesize()


def _calls(model, count):
    for _ in range(count):
        r = nsprc.cycle(model)
        assert r.ok
        r.cycle.x, r.events, r.to_dict(), r.report()  # the arrays and texts made, then dropped


def test_no_growth_over_a_thousand_calls():
    model = nsprc.load("stuart-landau")
    _calls(model, 100)  # allocator pools and caches filled first
    gc.collect()
    before = _resident_bytes()
    _calls(model, 1000)
    gc.collect()
    grown = _resident_bytes() - before
    # One cycle's record is about 55 kB: a leak of it per call would be 55 MB.
    assert grown < 4 * 2**20, "grew by %.1f MB" % (grown / 2**20)
