"""Frames and movies of any data, drawn as ``sinew run --frames`` / ``--movie`` draw them:
:class:`Renderer` (sinew_renderer_*, OSMesa off-screen) and :class:`MovieWriter`
(sinew_movie_*, H.264 MP4 through ffmpeg)."""

import ctypes
import numbers
import os
import weakref

import numpy as np

from . import _lib as L
from ._core import Data, Model
from ._errors import Error, LoadError, from_c


def _data_roots(model):
    """Where a camera preset is looked for, as the CLI's cli_find_data looks (the current
    folder, then the source tree, then the installed data): here the current folder, the
    environment variable SINEW_ROOT, the folder above the limb file's (limbs/NAME.xml sits
    beside renders/ in the source tree and the installed share/sinew), and share/sinew of the
    installed library's prefix."""
    roots = [os.curdir]
    if os.environ.get("SINEW_ROOT"):
        roots.append(os.environ["SINEW_ROOT"])
    if model is not None and model.file:
        roots.append(os.path.dirname(os.path.dirname(os.path.abspath(model.file))))
    try:
        from . import _paths  # written by cmake --install
        libdir = getattr(_paths, "LIBDIR", None)
    except ImportError:
        libdir = None
    if libdir:
        for up in (os.pardir, os.path.join(os.pardir, os.pardir)):
            roots.append(os.path.join(libdir, up, "share", "sinew"))
    return roots


def camera_file(model, camera=None):
    """The camera file for ``camera``, as ``sinew run --camera`` resolves it: a path (one
    with a '/' or ending in .cam) as given; a preset name NAME (None: the limb's own name,
    ``model.name``) as renders/NAME.cam, looked for in the current folder, $SINEW_ROOT, the
    folder above the limb file's and the installed share/sinew (the first that exists; else
    renders/NAME.cam, which the renderer then refuses naming it)."""
    if camera is None:
        if not isinstance(model, Model):
            raise TypeError("a camera preset defaults to the limb's name: give a sinew.Model")
        name = model.name
    else:
        name = os.fsdecode(L.fspath(camera, "camera", none_ok=False))
    if "/" in name or ".cam" in name:
        return name
    rel = os.path.join("renders", name + ".cam")
    for root in _data_roots(model):
        p = os.path.join(root, rel)
        if os.access(p, os.R_OK):
            return os.path.normpath(p) if root != os.curdir else p
    return rel


def _size(v, what):
    if isinstance(v, bool) or not isinstance(v, numbers.Integral):
        raise TypeError(f"{what} must be an int, not {type(v).__name__}")
    return int(v)


class Renderer:
    """An off-screen renderer of a model's data: each frame is drawn as ``sinew run
    --frames`` draws the frame of that instant (bodies, muscles coloured by activation,
    fascicles, the time stamp), pixel for pixel.

    ``Renderer(model, width=640, height=480, camera=None)``: ``camera`` is a preset name
    (``"planar_arm"``: renders/planar_arm.cam, see :func:`camera_file`; None: the limb's
    name, as the command's default) or the path of a .cam file. Sides in [16, 8192] pixels.

    A renderer belongs to one thread at a time. Use as a context manager (or :meth:`close`)
    to free its OpenGL context at once.
    """

    def __init__(self, model, width=640, height=480, camera=None):
        if not isinstance(model, Model):
            raise TypeError(f"Renderer needs a sinew.Model, not {type(model).__name__}")
        self.width, self.height = _size(width, "width"), _size(height, "height")
        self.model = model
        self.camera = camera_file(model, camera)
        mh = model._handle()
        err = L.sinew_error()
        ptr = L.sinew_renderer_new(mh.ptr, os.fsencode(self.camera), self.width, self.height, ctypes.byref(err))
        if not ptr:
            raise from_c(LoadError, err)
        self._ptr = ptr
        self._mh = mh  # the model outlives its renderer
        self._fin = weakref.finalize(self, L.sinew_renderer_free, ptr)
        self._err = L.sinew_error()

    def _live(self, data):
        if not self._fin.alive:
            raise Error("this sinew.Renderer is closed")
        if not isinstance(data, Data):
            raise TypeError(f"render needs a sinew.Data, not {type(data).__name__}")
        return data._live()

    def overlay(self, labels=False, panel=None, show=None):
        """What frames show over the limb, as ``sinew run --labels --panel --show`` draw it:
        muscle names, a readout of these columns (a list or comma-separated names as the CSVs
        name them) with a 3 s trace each, rings following ``"ia"``, ``"ii"`` or ``"ib"``.
        An unknown column or rate raises :class:`sinew.Error` (the overlays stay as they were)."""
        if not self._fin.alive:
            raise Error("this sinew.Renderer is closed")
        if panel is not None and not isinstance(panel, str):
            panel = ",".join(panel)
        if L.sinew_renderer_overlay(self._ptr, int(bool(labels)), L.fspath(panel, "panel"), L.fspath(show, "show"),
                                    ctypes.byref(self._err)):
            raise from_c(Error, self._err)

    def render_rgba(self, data):
        """The data's instant as RGBA pixels: a new uint8 array (height, width, 4), row 0 at
        the top (the buffer sinew_render draws, copied)."""
        dptr = self._live(data)
        px = L.sinew_render(self._ptr, dptr, ctypes.byref(self._err))
        if not px:
            raise from_c(Error, self._err)
        n = self.width * self.height * 4
        buf = ctypes.cast(px, ctypes.POINTER(ctypes.c_ubyte * n)).contents
        return np.frombuffer(buf, dtype=np.uint8).reshape(self.height, self.width, 4).copy()

    def render(self, data):
        """The data's instant as RGB pixels: a new uint8 array (height, width, 3), row 0 at
        the top."""
        return np.ascontiguousarray(self.render_rgba(data)[:, :, :3])

    def save_png(self, data, path):
        """Draw the data's instant and write it as a PNG (staged: complete or not at all), the
        same bytes as ``sinew run --frames`` writes for that instant."""
        dptr = self._live(data)
        if L.sinew_render_png(self._ptr, dptr, L.fspath(path, "path", none_ok=False), ctypes.byref(self._err)):
            raise from_c(Error, self._err)

    def close(self):
        """Free the renderer (later use raises :class:`sinew.Error`)."""
        self._fin()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False

    def __repr__(self):
        return f"<sinew.Renderer {self.width}x{self.height} of {self.model.name!r}, camera {self.camera!r}>"


class MovieWriter:
    """An H.264 MP4 (yuv420p) of frames, through ffmpeg, staged: the file appears at
    :meth:`close` only if ffmpeg succeeded; :meth:`discard` (or an exception in a ``with``
    block) leaves nothing.

    ``MovieWriter(path, fps=30, width=None, height=None)``: sides even, in [16, 8192]; when
    width and height are None the first frame gives them. :meth:`write` takes a frame as
    :meth:`Renderer.render` (H, W, 3) or :meth:`Renderer.render_rgba` (H, W, 4) gives it.
    """

    def __init__(self, path, fps=30, width=None, height=None):
        self.path = L.fspath(path, "path", none_ok=False)
        self.fps = _size(fps, "fps")
        if (width is None) != (height is None):
            raise ValueError("give both width and height, or neither (the first frame's)")
        self.width = None if width is None else _size(width, "width")
        self.height = None if height is None else _size(height, "height")
        self.frames = 0
        self._err = L.sinew_error()
        self._fin = None
        self._closed = False
        if self.width is not None:
            self._open()

    def _open(self):
        ptr = L.sinew_movie_open(self.path, self.width, self.height, self.fps, ctypes.byref(self._err))
        if not ptr:
            raise from_c(Error, self._err)
        self._ptr = ptr
        self._fin = weakref.finalize(self, L.sinew_movie_free, ptr)

    def write(self, frame):
        """Append one frame: a uint8 array (height, width, 3) RGB or (height, width, 4) RGBA,
        row 0 at the top."""
        if self._closed:
            raise Error("the movie is closed")
        a = np.asarray(frame)
        if a.dtype != np.uint8 or a.ndim != 3 or a.shape[2] not in (3, 4):
            raise ValueError(f"a frame is a uint8 array (height, width, 3 or 4), got {a.dtype} of shape {a.shape}")
        if self._fin is None:
            self.height, self.width = _size(a.shape[0], "height"), _size(a.shape[1], "width")
            self._open()
        if a.shape[:2] != (self.height, self.width):
            raise ValueError(f"the movie is {self.width}x{self.height}, the frame {a.shape[1]}x{a.shape[0]}")
        if a.shape[2] == 3:  # the C takes RGBA; ffmpeg drops the alpha for yuv420p
            rgba = np.empty((self.height, self.width, 4), dtype=np.uint8)
            rgba[:, :, :3] = a
            rgba[:, :, 3] = 255
        else:
            rgba = np.ascontiguousarray(a)
        if L.sinew_movie_frame(self._ptr, rgba.ctypes.data, ctypes.byref(self._err)):
            raise from_c(Error, self._err)
        self.frames += 1

    def close(self):
        """Finish the movie and move it into place (:class:`sinew.Error` if ffmpeg failed;
        then nothing is left)."""
        if self._closed:
            return
        self._closed = True
        if self._fin is None:
            raise Error(f"{os.fsdecode(self.path)}: a movie needs at least one frame")
        try:
            if L.sinew_movie_close(self._ptr, ctypes.byref(self._err)):
                raise from_c(Error, self._err)
        finally:
            self._fin()

    def discard(self):
        """Stop and remove the movie in progress."""
        self._closed = True
        if self._fin is not None:
            self._fin()

    def __enter__(self):
        return self

    def __exit__(self, et, ev, tb):
        if et is None:
            self.close()
        else:
            self.discard()
        return False
