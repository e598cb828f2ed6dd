"""sinew.import_osim: OpenSim 4.0 models to limb files (the library's sinew_import_osim)."""
import ctypes

from . import _lib as L
from ._errors import LoadError, from_c

_import = L._proto("sinew_import_osim_ranges", L._I, L._S, L._S, L._I, L._S, L._S, ctypes.POINTER(ctypes.c_char_p),
                   ctypes.POINTER(ctypes.c_double), L._I, L._E)
_PLANAR = 1
_SKIP_UNSUPPORTED = 2


def import_osim(model, out, planar=False, fiber_types=None, report=None, skip_unsupported=False, ranges=None):
    """Import an OpenSim 4.0 model (``.osim``, OpenSimDocument Version >= 40000) into the limb
    file ``out``, as ``sinew import-osim`` does; returns ``out``.

    ``planar`` projects onto the x-y plane (every hinge within 5 deg of z); ``fiber_types`` is a
    CSV table ``muscle,<type>,...`` of fibre-type PCSA fractions (default: slow 0.5, fast 0.5);
    ``report`` a Markdown report of what was mapped, chosen and skipped; ``skip_unsupported``
    leaves out elements sinew cannot model, listing each in the report. ``ranges`` maps
    coordinate names to ``(lo, hi)`` in rad, set in place of the model's (``--range``): for the
    output, the wraps' choice and the planar fit. With ``planar``, a path more than 2 mm from
    the 3-D model's moment arms about a joint is fitted to them (the report lists each fit).

    Raises :class:`sinew.LoadError` (``file:line: message``) on an unsupported element or a
    malformed model; nothing is written then.
    """
    err = L.sinew_error()
    flags = (_PLANAR if planar else 0) | (_SKIP_UNSUPPORTED if skip_unsupported else 0)
    items = list((ranges or {}).items())
    names = (ctypes.c_char_p * max(1, len(items)))(*[str(k).encode() for k, _ in items])
    lo_hi = (ctypes.c_double * max(2, 2 * len(items)))()
    for k, (_, (lo, hi)) in enumerate(items):
        lo_hi[2 * k], lo_hi[2 * k + 1] = float(lo), float(hi)
    rc = _import(L.fspath(model, "the model path", none_ok=False), L.fspath(out, "the output path", none_ok=False),
                 flags, L.fspath(fiber_types, "the fibre-type table"), L.fspath(report, "the report path"),
                 names, lo_hi, len(items), ctypes.byref(err))
    if rc != 0:
        raise from_c(LoadError, err)
    return out
