"""``eots warm``'s lanes (eots.sim.warm.warm): opposite orders, one lock and one marker per
part, so that two processes warming at once never compile the same part twice."""

from __future__ import annotations

import threading

import pytest

from eots.sim import warm as warm_module


@pytest.fixture
def fake_parts(tmp_path, monkeypatch):
    calls: list[str] = []

    def part(name):
        return lambda: calls.append(name)

    monkeypatch.setattr("eots._numba_cache.cache_folder", lambda: tmp_path)
    monkeypatch.setattr(warm_module, "_laws", part("laws"))
    monkeypatch.setattr(warm_module, "PARTS", (("controller laws", warm_module._laws),
                                               ("first loop", part("first")),
                                               ("second loop", part("second"))))
    return calls


def test_lanes_take_the_parts_from_opposite_ends(fake_parts) -> None:
    assert [what for what, _ in warm_module.warm(1)] == ["second loop", "first loop",
                                                         "controller laws"]
    assert fake_parts == ["second", "first", "laws"]


def test_a_part_done_once_is_skipped_but_the_laws_always_run(fake_parts) -> None:
    first = dict(warm_module.warm(0))
    again = dict(warm_module.warm(1))
    assert all(seconds is not None for seconds in first.values())
    assert again["first loop"] is None and again["second loop"] is None
    assert again["controller laws"] is not None
    assert fake_parts == ["laws", "first", "second", "laws"]


def test_two_lanes_at_once_run_each_part_once(fake_parts) -> None:
    lanes = [threading.Thread(target=warm_module.warm_lane, args=(lane,)) for lane in (0, 1)]
    for t in lanes:
        t.start()
    for t in lanes:
        t.join()
    assert sorted(p for p in fake_parts if p != "laws") == ["first", "second"]


def test_a_marker_from_other_sources_is_not_trusted(fake_parts, tmp_path) -> None:
    """A marker left by another checkout of the same sources (another stamp: numba would
    not load those kernels) does not skip the part."""
    dict(warm_module.warm(0))
    for marker in tmp_path.glob(".warm-*.done"):
        marker.write_text("another checkout")
    again = dict(warm_module.warm(0))
    assert again["first loop"] is not None and again["second loop"] is not None
    assert fake_parts == ["laws", "first", "second", "laws", "first", "second"]
