"""Deferred imports of the heavy libraries a run needs only after its time loop.

``scipy.signal`` takes about 0.6 s to import (its docstrings are processed at import), xarray with
pandas about 0.3 s and h5netcdf with h5py about 0.1 s, while a run needs them only for its
postprocessing and its results file. :class:`LazyModule` stands in for such a module at import
time and imports it on first use; :func:`prefetch` imports modules on a second thread, which
``tblad.case_study.run_case`` starts while the C++ time loop runs with the GIL released, so that
their import overlaps the loop instead of adding to the run's wall time.
"""
from __future__ import annotations

import contextlib
import importlib
import sys
import threading
from typing import Iterable, Iterator, Optional

__all__ = ["LazyModule", "prefetch", "prefetching"]


class LazyModule:
    """A module imported on the first attribute access: ``signal = LazyModule("scipy.signal")``
    at a module's top, then ``signal.butter(...)`` inside its functions as before."""

    __slots__ = ("_name", "_module")

    def __init__(self, name: str):
        self._name = name
        self._module = None

    def __getattr__(self, attr: str):
        module = self._module
        if module is None:
            module = self._module = importlib.import_module(self._name)
        return getattr(module, attr)

    def __repr__(self) -> str:
        state = "imported" if self._module is not None else "not yet imported"
        return f"<LazyModule {self._name!r} ({state})>"


def prefetch(names: Iterable[str]) -> Optional[threading.Thread]:
    """Imports the modules of ``names`` not yet imported on a daemon thread and returns it (None
    when every one is imported already). Join it before the calling thread imports anything that
    the modules import in turn (two threads importing the same modules in opposite order could
    meet each other's partly initialised modules): ``run_case`` starts it just before the C++ loop,
    which imports nothing, and joins it right after. An import that fails here is left to fail
    again, with its own traceback, where the module is used."""
    missing = [n for n in names if n not in sys.modules]
    if not missing:
        return None

    def work():
        for n in missing:
            try:
                importlib.import_module(n)
            except Exception:  # reported where it is used, not on this thread
                pass

    t = threading.Thread(target=work, name="tblad-prefetch", daemon=True)
    t.start()
    return t


@contextlib.contextmanager
def prefetching(names: Iterable[str]) -> Iterator[None]:
    """:func:`prefetch` around a block that runs without the GIL (a C++ loop that imports nothing),
    joined when the block ends. A loop that takes the GIL now and then (``simulate_coupled`` polls
    for Ctrl-C every 100 steps) would wait up to the interpreter's switch interval (5 ms by
    default) while the importing thread holds it, so the interval is shortened to 0.1 ms meanwhile
    and restored after."""
    pending = prefetch(names)
    if pending is None:
        yield
        return
    switch = sys.getswitchinterval()
    sys.setswitchinterval(min(switch, 1e-4))
    try:
        yield
    finally:
        pending.join()
        sys.setswitchinterval(switch)
