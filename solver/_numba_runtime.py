"""numba's reference counts made plain (non-atomic) increments: the solver is single-threaded.

numba counts the references to every array that compiled code passes on or slices, with an
atomic read-modify-write each time so that several threads may share arrays. The per-step path
of `solve run` makes a few thousand of them per force evaluation (every view of a work row,
every array handed to a helper); on the CRH380A car of benchmarks/vehicle.py one evaluation of
all forces took 181 us with atomic counts and 106 us with plain ones. The solver never runs
compiled code in two threads at once (no ``parallel=True``, no threads), so plain counts are
exact here. numba keeps the switch for this very comparison
(``numba.core.runtime.nrtdynmod._disable_atomicity``); it is read once, when numba first
builds its runtime, so this must run before anything is compiled or loaded from the cache.
``FLEXWHEELSET_ATOMIC_REFCOUNTS=1`` keeps numba's default (for code that does use threads).

The functions a time step runs (the forces, the contact kernel, the step itself) go further:
they allocate nothing, so they are compiled without numba's runtime (``_nrt=False``) and keep
no reference counts at all; the suspension forces of that car took 8.5 us with plain counts
and 2.0 us without (docs/benchmarks-speed.md). The plain counts still serve everything else.

Importing numba takes about 1 s, which commands such as ``solve --help`` and ``solve summary``
never need: solver.runtime.configure sets the switch when numba loads its runtime module
(`switch_when_numba_loads`), or at once when numba is already imported.
"""

import importlib.abc
import importlib.util
import os
import sys

_RUNTIME_MODULE = "numba.core.runtime.nrtdynmod"


def _atomic_wanted(environ) -> bool:
    return environ.get("FLEXWHEELSET_ATOMIC_REFCOUNTS", "0") not in ("", "0")


def use_plain_reference_counts(environ=os.environ) -> bool:
    """Switch numba's runtime to plain reference counts unless the environment asks for
    atomic ones or the runtime is already built; returns True when the counts are plain."""
    from numba.core.runtime import nrt, nrtdynmod

    if _atomic_wanted(environ):
        return False
    if not nrt.rtsys._init:
        nrtdynmod._disable_atomicity = 1
    return bool(nrtdynmod._disable_atomicity)


class _AfterRuntimeImport(importlib.abc.MetaPathFinder):
    """Finds numba's runtime module with the other finders and sets its switch once the
    module has executed (before any runtime is built, which needs the module)."""

    def find_spec(self, fullname, path, target=None):
        if fullname != _RUNTIME_MODULE:
            return None
        sys.meta_path.remove(self)
        spec = importlib.util.find_spec(fullname)
        execute = spec.loader.exec_module

        def exec_module(module):
            execute(module)
            module._disable_atomicity = 1

        spec.loader.exec_module = exec_module
        return spec


def switch_when_numba_loads(environ=os.environ) -> None:
    """Plain reference counts (`use_plain_reference_counts`) without importing numba now."""
    if _atomic_wanted(environ):
        return
    if _RUNTIME_MODULE in sys.modules:
        use_plain_reference_counts(environ)
    elif not any(isinstance(finder, _AfterRuntimeImport) for finder in sys.meta_path):
        sys.meta_path.insert(0, _AfterRuntimeImport())


def plain_reference_counts() -> bool:
    """True when this process's numba runtime counts references with plain increments."""
    from numba.core.runtime import nrtdynmod

    return bool(nrtdynmod._disable_atomicity)
