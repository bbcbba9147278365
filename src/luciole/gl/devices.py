"""The EGL devices of this machine (GPUs, and Mesa's software renderer), by index.

``Renderer(device=N)`` renders on the Nth device of ``eglQueryDevicesEXT``
(EGL_EXT_device_enumeration), the order glcontext's ``device_index`` uses; the default context
is device 0. On a machine with only Mesa's llvmpipe there is one device, 0.
"""

from __future__ import annotations

import ctypes
import functools
from dataclasses import dataclass

from luciole.errors import ContextError, ValidationError

_EGL_EXTENSIONS = 0x3055
_EGL_DRM_DEVICE_FILE = 0x3233  # EGL_EXT_device_drm
_EGL_DRM_RENDER_NODE_FILE = 0x3377  # EGL_EXT_device_drm_render_node
_MAX_DEVICES = 64


@dataclass(frozen=True)
class EGLDevice:
    """One EGL device: its ``index`` (for ``device=``), the OpenGL ``renderer`` and
    ``version`` strings of a context created on it, its DRM node (empty for software
    devices) and its EGL device extensions."""

    index: int
    renderer: str
    version: str
    drm_node: str
    extensions: tuple[str, ...]

    @property
    def software(self) -> bool:
        """A CPU renderer (Mesa's llvmpipe), not a GPU."""
        return "EGL_MESA_device_software" in self.extensions

    def describe(self) -> str:
        """``"0: llvmpipe (LLVM 15.0.6, 256 bits)"``, with its DRM node if it has one."""
        node = f" ({self.drm_node})" if self.drm_node else ""
        return f"{self.index}: {self.renderer}{node}"


@functools.cache
def _device_functions():
    """``(eglQueryDevicesEXT, eglQueryDeviceStringEXT)``, or None without the extension."""
    from luciole.gl.context import egl_library

    egl = egl_library()
    if egl is None:
        return None
    get = egl.eglGetProcAddress
    get.restype, get.argtypes = ctypes.c_void_p, [ctypes.c_char_p]
    query_devices, query_string = get(b"eglQueryDevicesEXT"), get(b"eglQueryDeviceStringEXT")
    if not query_devices:
        return None
    devices = ctypes.CFUNCTYPE(ctypes.c_uint32, ctypes.c_int32,
                               ctypes.POINTER(ctypes.c_void_p),
                               ctypes.POINTER(ctypes.c_int32))(query_devices)  # fmt: skip
    strings = None
    if query_string:
        strings = ctypes.CFUNCTYPE(ctypes.c_char_p, ctypes.c_void_p, ctypes.c_int32)(query_string)
    return devices, strings


def _raw_devices() -> list[tuple[str, tuple[str, ...]]] | None:
    """``(drm node, extensions)`` of each device in EGL's order; None if EGL cannot say."""
    functions = _device_functions()
    if functions is None:
        return None
    query_devices, query_string = functions
    handles = (ctypes.c_void_p * _MAX_DEVICES)()
    count = ctypes.c_int32(0)
    if not query_devices(_MAX_DEVICES, handles, ctypes.byref(count)):
        return None
    found = []
    for handle in handles[: count.value]:
        extensions = _string(query_string, handle, _EGL_EXTENSIONS)
        node = ""
        if "EGL_EXT_device_drm_render_node" in extensions:
            node = _string(query_string, handle, _EGL_DRM_RENDER_NODE_FILE)
        if not node and "EGL_EXT_device_drm" in extensions.split():
            node = _string(query_string, handle, _EGL_DRM_DEVICE_FILE)
        found.append((node, tuple(extensions.split())))
    return found


def _string(query_string, handle, name: int) -> str:
    if query_string is None:
        return ""
    value = query_string(handle, name)
    return value.decode("utf-8", "replace") if value else ""


def device_count() -> int | None:
    """How many EGL devices this machine has, or None where EGL cannot enumerate them."""
    raw = _raw_devices()
    return None if raw is None else len(raw)


def gpu_devices() -> list[int]:
    """Indices of the devices that are not software renderers (no context is created);
    empty where there are none or EGL cannot enumerate them."""
    raw = _raw_devices() or []
    return [i for i, (_node, extensions) in enumerate(raw)
            if "EGL_MESA_device_software" not in extensions]  # fmt: skip


def list_devices() -> list[EGLDevice]:
    """Every EGL device, in the order ``device=`` counts them (a context is created on each
    to read its renderer; one that fails says why in ``renderer``)."""
    import moderngl

    from luciole.gl.context import REQUIRED_VERSION, context_owner

    raw = _raw_devices()
    if raw is None:
        return []
    devices = []
    for index, (node, extensions) in enumerate(raw):
        try:
            with context_owner():
                ctx = moderngl.create_context(standalone=True, require=REQUIRED_VERSION,
                                              backend="egl", device_index=index)  # fmt: skip
                renderer, version = ctx.info["GL_RENDERER"], ctx.info["GL_VERSION"]
                ctx.release()
        except Exception as exc:  # glcontext raises bare Exceptions with the driver's reason
            renderer, version = f"(no OpenGL 3.3 context: {exc})", "?"
        devices.append(EGLDevice(index, renderer, version, node, extensions))
    return devices


def check_device(device) -> int:
    """``device`` as a valid device index, or an error listing the devices there are."""
    if isinstance(device, bool) or not isinstance(device, int) or device < 0:
        raise ValidationError(f"device: expected a device index 0, 1, 2..., got {device!r}")
    count = device_count()
    if count is None:
        if device == 0:
            return 0  # no enumeration: the one default device
        raise ContextError(
            f"device: {device} requested, but this EGL cannot enumerate devices "
            "(EGL_EXT_device_enumeration is missing); only device 0, the default, is available"
        )
    if device >= count:
        listing = "; ".join(d.describe() for d in list_devices())
        plural = "device" if count == 1 else "devices"
        raise ValidationError(
            f"device: {device} is out of range: this machine has {count} EGL {plural} "
            f"({listing}); `luciole info` lists them"
        )
    return device
