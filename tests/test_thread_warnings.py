"""Warnings recorded per thread (eots.thread_warnings): each thread of a pool keeps what
it raises, however the threads interleave, where catch_warnings(record=True) per thread
loses or swaps them."""

from __future__ import annotations

import sys
import threading
import warnings
from concurrent.futures import ThreadPoolExecutor

import pytest

from eots.thread_warnings import recorded_here, thread_recording


def _interleaved(record) -> list[list[str]]:
    """Two threads that enter their recording, warn and leave in the order A in, B in,
    A warns, A out, B warns, B out (held by events); what each recorded."""
    steps = [threading.Event() for _ in range(5)]

    def thread(name: str, enter: int, warn: int, leave: int) -> list[str]:
        steps[enter - 1].wait() if enter else None
        with record() as caught:
            steps[enter].set()
            steps[warn - 1].wait()
            warnings.warn(f"from {name}", UserWarning, stacklevel=1)
            steps[warn].set()
            steps[leave - 1].wait()
        if leave < len(steps):
            steps[leave].set()
        return [str(w.message) for w in caught]

    with ThreadPoolExecutor(2) as pool:
        a = pool.submit(thread, "A", 0, 2, 3)
        b = pool.submit(thread, "B", 1, 4, 5)
        return [a.result(timeout=10), b.result(timeout=10)]


def _catch_all():
    context = warnings.catch_warnings(record=True)

    class Recording:
        def __enter__(self):
            caught = context.__enter__()
            warnings.simplefilter("always")
            return caught

        def __exit__(self, *exc):
            return context.__exit__(*exc)

    return Recording()


def test_each_thread_keeps_its_own_warnings() -> None:
    with thread_recording():
        assert _interleaved(recorded_here) == [["from A"], ["from B"]]


@pytest.mark.skipif(sys.version_info >= (3, 14),
                    reason="3.14's context-aware warnings may keep them per thread")
def test_catch_warnings_per_thread_would_lose_them() -> None:
    """The same interleaving with catch_warnings(record=True) in each thread: B's exit
    order leaves A's warning in B's list (or lost): why isolation_response uses the
    per-thread recording."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # what escapes goes nowhere visible
        assert _interleaved(_catch_all) != [["from A"], ["from B"]]


def test_warnings_outside_a_recording_thread_go_where_they_went_before() -> None:
    with warnings.catch_warnings(record=True) as outer:
        warnings.simplefilter("always")
        with thread_recording():
            warnings.warn("from the caller", UserWarning, stacklevel=1)
            with recorded_here() as mine:
                warnings.warn("kept here", UserWarning, stacklevel=1)
    assert [str(w.message) for w in outer] == ["from the caller"]
    assert [str(w.message) for w in mine] == ["kept here"]


def test_nested_recordings_keep_their_own_and_restore_the_outer() -> None:
    with thread_recording(), recorded_here() as outer:
        warnings.warn("before", UserWarning, stacklevel=1)
        with recorded_here() as inner:
            warnings.warn("inside", UserWarning, stacklevel=1)
        warnings.warn("after", UserWarning, stacklevel=1)
    assert [str(w.message) for w in inner] == ["inside"]
    assert [str(w.message) for w in outer] == ["before", "after"]


def test_recording_without_the_hook_is_refused() -> None:
    refused = pytest.raises(RuntimeError, match=r"only under thread_recording\(\)")
    with refused, recorded_here():
        pass
