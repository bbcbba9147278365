"""Creating the OpenGL context: headless EGL first (Mesa llvmpipe or a GPU), then the default."""

from __future__ import annotations

import contextlib
import ctypes
import ctypes.util
import functools
import os
import threading

import moderngl

from luciole.errors import ContextError, RendererReleasedError, ValidationError

REQUIRED_VERSION = 330


def create_context(backend: str | None = None, device: int | None = None) -> moderngl.Context:
    """A standalone (headless) OpenGL 3.3 core context.

    ``backend`` (or the ``LUCIOLE_GL_BACKEND`` environment variable) forces a glcontext
    backend such as ``"egl"``; by default EGL is tried, then the platform default.
    ``device`` (an index into :func:`luciole.gl.devices.list_devices`) creates it on that EGL
    device; None is EGL's device 0 (or glcontext's ``GLCONTEXT_DEVICE_INDEX``).
    """
    backend = backend or os.environ.get("LUCIOLE_GL_BACKEND")
    attempts = [backend] if backend else ["egl", None]
    device_kwargs = {}
    if device is not None:
        from luciole.gl.devices import check_device

        if backend not in (None, "egl"):
            raise ValidationError(
                f"device: choosing a device needs the EGL backend, not {backend!r}"
            )
        device_kwargs = {"device_index": check_device(device)}
        attempts = ["egl"]
    errors = []
    for candidate in attempts:
        try:
            kwargs = {"backend": candidate} if candidate else {}
            ctx = moderngl.create_context(standalone=True, require=REQUIRED_VERSION,
                                          **kwargs, **device_kwargs)  # fmt: skip
        except Exception as exc:  # glcontext raises bare Exceptions with the driver's reason
            errors.append(f"{candidate or 'default'}: {exc}")
            continue
        ctx.extra = {"backend": candidate or "default", "device": device}
        return ctx
    raise ContextError(
        "could not create an OpenGL 3.3 core context ("
        + "; ".join(errors)
        + "). On Linux install Mesa's EGL and DRI drivers (Debian: libegl1 libgl1-mesa-dri)."
    )


def context_info(ctx: moderngl.Context) -> dict[str, str]:
    """Renderer, version, vendor, GLSL version and backend of ``ctx``."""
    info = ctx.info
    extra = getattr(ctx, "extra", None) or {}
    return {
        "renderer": info.get("GL_RENDERER", "?"),
        "version": info.get("GL_VERSION", "?"),
        "vendor": info.get("GL_VENDOR", "?"),
        "glsl": info.get("GL_SHADING_LANGUAGE_VERSION") or _glsl_from_gl(ctx.version_code),
        "backend": extra.get("backend", "window") if isinstance(extra, dict) else "window",
        "device": str(extra.get("device") or 0) if isinstance(extra, dict) else "window",
    }


def _glsl_from_gl(version_code: int) -> str:
    # moderngl's ctx.info has no GL_SHADING_LANGUAGE_VERSION; since OpenGL 3.3 the core GLSL
    # version is numbered like the GL version (4.5 -> GLSL 4.50).
    return f"{version_code // 100}.{version_code % 100:02d}"


def check_target(ctx: moderngl.Context, width: int, height: int, samples: int = 0) -> None:
    """Refuse a render size the driver cannot give a framebuffer, before allocating one.

    Checked against ``GL_MAX_TEXTURE_SIZE`` and ``GL_MAX_VIEWPORT_DIMS`` (and
    ``GL_MAX_RENDERBUFFER_SIZE`` with multisampling), and, for a software renderer (llvmpipe),
    whose framebuffers are this machine's memory, against the memory available; the message
    starts ``render size:``.
    """
    info = ctx.info
    limits = [("GL_MAX_TEXTURE_SIZE", info.get("GL_MAX_TEXTURE_SIZE"))]
    if samples > 1:
        limits.append(("GL_MAX_RENDERBUFFER_SIZE", info.get("GL_MAX_RENDERBUFFER_SIZE")))
    viewport = info.get("GL_MAX_VIEWPORT_DIMS")
    for name, limit in limits + [("GL_MAX_VIEWPORT_DIMS", viewport)]:
        most = min(limit) if isinstance(limit, tuple) else limit
        if isinstance(most, int) and max(width, height) > most:
            raise ValidationError(
                f"render size: {width} x {height} is larger than this OpenGL driver allows "
                f"({name} = {most}); lower the size"
            )
    renderer = str(info.get("GL_RENDERER", ""))
    free = available_memory()
    if free and software_renderer(ctx):
        needed = framebuffer_bytes(width, height, samples)
        if needed > free:  # a software renderer's framebuffers live in this machine's memory
            raise ValidationError(
                f"render size: {width} x {height}"
                + (f" with {samples} samples" if samples > 1 else "")
                + f" needs about {needed / 1e9:.1f} GB of framebuffer memory, more than the "
                f"{free / 1e9:.1f} GB available to {renderer}; lower the size or the samples"
            )


_SOFTWARE_RENDERERS = ("llvmpipe", "softpipe", "lavapipe", "SwiftShader")


def software_renderer(ctx: moderngl.Context) -> bool:
    """Whether ``ctx`` renders on the CPU (Mesa's llvmpipe or softpipe, SwiftShader)."""
    renderer = str(ctx.info.get("GL_RENDERER", ""))
    return any(name in renderer for name in _SOFTWARE_RENDERERS)


def framebuffer_bytes(width: int, height: int, samples: int = 0) -> int:
    """Bytes of a scene target: colour and depth per sample, plus the resolved pair."""
    return width * height * (8 * max(samples, 1) + (8 if samples > 1 else 0))


def available_memory() -> int | None:
    """Physical memory available now, in bytes (None where the system does not say)."""
    try:
        return os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    except (AttributeError, ValueError, OSError):
        return None


def target_failure(
    ctx: moderngl.Context, error: Exception, width: int, height: int, samples: int
) -> ValidationError:
    """The error for a framebuffer the driver refused (``error``, moderngl's) at this size."""
    gigabytes = framebuffer_bytes(width, height, samples) / 1e9
    renderer = ctx.info.get("GL_RENDERER", "this OpenGL driver")
    with_samples = f" with {samples} samples" if samples > 1 else ""
    return ValidationError(
        f"render size: {width} x {height}{with_samples} needs about {gigabytes:.1f} GB of "
        f"framebuffer memory, which {renderer} could not allocate ({error}); lower the size "
        "or the samples"
    )


# -- which EGL context is current on this thread (to put it back after a call) ------------------
_EGL_DRAW, _EGL_READ = 0x3059, 0x305A


@functools.cache
def egl_library():
    """libEGL through ctypes (None where it is not installed)."""
    name = ctypes.util.find_library("EGL")
    try:
        egl = ctypes.CDLL(name or "libEGL.so.1")
    except OSError:
        return None
    for fn in ("eglGetCurrentDisplay", "eglGetCurrentContext", "eglGetCurrentSurface"):
        getattr(egl, fn).restype = ctypes.c_void_p
    egl.eglGetCurrentSurface.argtypes = [ctypes.c_int32]
    egl.eglMakeCurrent.argtypes = [ctypes.c_void_p] * 4
    egl.eglMakeCurrent.restype = ctypes.c_uint32
    return egl


def current_egl_state() -> tuple | None:
    """``(display, draw, read, context)`` current on this thread, or None (none, or no EGL)."""
    egl = egl_library()
    if egl is None:
        return None
    context = egl.eglGetCurrentContext()
    if not context:
        return None
    surfaces = egl.eglGetCurrentSurface(_EGL_DRAW), egl.eglGetCurrentSurface(_EGL_READ)
    return (egl.eglGetCurrentDisplay(), *surfaces, context)


def make_egl_current(state: tuple) -> bool:
    """Make a state from :func:`current_egl_state` current again on this thread."""
    egl = egl_library()
    return bool(egl is not None and egl.eglMakeCurrent(*state))


@contextlib.contextmanager
def context_owner():
    """Create (and release) a context inside: the EGL state current before comes back."""
    previous = current_egl_state()
    try:
        yield
    finally:
        if previous is not None:
            make_egl_current(previous)


class ContextCurrency:
    """Makes one context current for the calls of its owner, one call at a time.

    Every call that touches GL runs in :meth:`current`: one at a time (the lock, held by the
    calling thread), with the context made current on the calling thread, so an owner gives
    correct results from any thread. A context can be current on one thread only, so when
    the outermost call ends, a context the owner created (``owns``) is released again and
    whatever EGL context was current before on this thread is current again (another
    thread's call could not make it current otherwise, and code using its own context finds
    it as it left it). A borrowed context (a window's) stays current: its owner decides.
    Several owners, contexts and windows can take turns on one thread.
    """

    def __init__(self, ctx: moderngl.Context, owns: bool, egl_state: tuple | None):
        self.ctx = ctx
        self.owns = owns
        self.lock = threading.RLock()  # RLock: calls nest
        self.released = False
        self._egl_state = egl_state  # this context's own (display, draw, read, context)
        self._nesting = 0
        self._previous = None  # the EGL state current before the outermost call

    @contextlib.contextmanager
    def current(self, previous=False, released_message: str = "released"):
        """Run the block with the context current; ``previous``: the EGL state to restore
        after the outermost call (by default whatever is current now)."""
        with self.lock:
            if self.released:
                raise RendererReleasedError(released_message)
            outermost = self._nesting == 0
            if outermost and self.owns:
                self._previous = current_egl_state() if previous is False else previous
            self.ctx.mglo.__enter__()
            self._nesting += 1
            try:
                yield
            except moderngl.Error as exc:  # none escapes raw
                raise ContextError(f"OpenGL error: {exc}") from exc
            finally:
                self._nesting -= 1
                if outermost and self.owns:
                    self._put_back_previous()

    def _put_back_previous(self) -> None:
        """After the outermost call: release the owned context, restore the one that was
        current before (unless it was this one)."""
        previous, self._previous = self._previous, None
        mine = self._egl_state[3] if self._egl_state else None
        if previous is not None and previous[3] != mine and make_egl_current(previous):
            return
        self.ctx.mglo.__exit__()
