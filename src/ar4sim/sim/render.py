"""Offscreen pictures of a MuJoCo world: cameras, an OpenGL context without a display, PNG and MP4.

The OpenGL context is made here, not by `mujoco.Renderer`, because MuJoCo picks its backend from
`MUJOCO_GL` once, at import: a process that imported mujoco before asking for a picture would
otherwise be stuck with GLFW, which needs a display. EGL (Mesa's software EGL on a machine
without a GPU) is the default; `MUJOCO_GL=osmesa` or `glfw` choose another.
"""

from __future__ import annotations

import logging
import os
import struct
import zlib
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, Protocol

import numpy as np
from numpy.typing import NDArray

from ar4sim.sim.errors import SimError
from ar4sim.sim.pose import Pose

if TYPE_CHECKING:
    import mujoco

GL_ENV = "MUJOCO_GL"
BACKENDS = ("egl", "osmesa", "glfw")
#: The camera an SDF world's `<gui><camera>` becomes (see sdf.add_gui_camera).
GUI_CAMERA = "gui"
#: What to install where the OpenGL libraries are missing (Debian names).
SYSTEM_PACKAGES = ("libegl1", "libgl1-mesa-dri", "libosmesa6")

Image = NDArray[np.uint8]


class RenderError(SimError):
    """A picture cannot be made: no OpenGL backend, an unknown camera, an unwritable file."""


@dataclass(frozen=True)
class CameraPose:
    """A camera placed by its pose in the world frame, Gazebo's way: it looks along its +x, z up."""

    pose: Pose

    @classmethod
    def from_xyz_rpy(cls, x: float, y: float, z: float,
                     roll: float, pitch: float, yaw: float) -> CameraPose:
        """Return the camera at (x, y, z) m, turned by fixed-axis roll, pitch, yaw (rad)."""
        return cls(Pose.from_xyz_rpy(x, y, z, roll, pitch, yaw))


#: A camera: None (every model framed, see render_framing), a camera name, or a pose.
Camera = str | CameraPose | None


class _GLContext(Protocol):
    def make_current(self) -> None: ...

    def free(self) -> None: ...


def gl_backend(environ: dict[str, str] | None = None) -> str:
    """Return the OpenGL backend `MUJOCO_GL` names (default egl); raise RenderError if unknown."""
    env = os.environ if environ is None else environ
    name = env.get(GL_ENV, "").strip().lower() or "egl"
    if name not in BACKENDS:
        raise RenderError(
            f"{GL_ENV}={name!r} is not an offscreen backend; use one of {', '.join(BACKENDS)}"
        )
    return name


def _make_gl_context(backend: str, width: int, height: int) -> _GLContext:
    try:
        if backend == "egl":
            from mujoco.egl import GLContext
        elif backend == "osmesa":
            from mujoco.osmesa import GLContext  # type: ignore[no-redef]
        else:
            from mujoco.glfw import GLContext  # type: ignore[no-redef]
        context: _GLContext = GLContext(width, height)
    except Exception as exc:  # noqa: BLE001 - each backend fails in its own way (OSError, ...)
        raise RenderError(
            f"cannot open an OpenGL context with {GL_ENV}={backend}: {type(exc).__name__}: {exc}."
            f" Install the system libraries ({'apt-get install -y ' + ' '.join(SYSTEM_PACKAGES)},"
            " or `make system-deps` as root), or set MUJOCO_GL to another of "
            + ", ".join(BACKENDS)
        ) from exc
    return context


def camera_names(model: mujoco.MjModel) -> list[str]:
    """Return the names of the model's cameras."""
    import mujoco

    return [mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_CAMERA, i) or f"#{i}"
            for i in range(model.ncam)]


class OffscreenRenderer:
    """Draws a model's state into RGB images of `width` × `height` pixels, without a display.

    Use it from one thread: an OpenGL context belongs to the thread that made it current.
    """

    def __init__(self, model: mujoco.MjModel, width: int = 640, height: int = 480,
                 backend: str | None = None) -> None:
        import mujoco

        if width < 1 or height < 1 or width > 8192 or height > 8192:
            raise RenderError(f"image size {width}x{height} is outside 1..8192 pixels a side")
        self.model = model
        self.width, self.height = width, height
        # The offscreen buffer is as large as the model's visual settings say: grow it to fit.
        model.vis.global_.offwidth = max(int(model.vis.global_.offwidth), width)
        model.vis.global_.offheight = max(int(model.vis.global_.offheight), height)
        self._gl = _make_gl_context(backend or gl_backend(), width, height)
        self._gl.make_current()
        self._context = mujoco.MjrContext(model, mujoco.mjtFontScale.mjFONTSCALE_150)
        mujoco.mjr_setBuffer(mujoco.mjtFramebuffer.mjFB_OFFSCREEN, self._context)
        self._scene = mujoco.MjvScene(model, maxgeom=10_000)
        self._option = mujoco.MjvOption()
        self._perturb = mujoco.MjvPerturb()
        self._viewport = mujoco.MjrRect(0, 0, width, height)
        self._pixels = np.empty((height, width, 3), dtype=np.uint8)

    def framing(self, data: mujoco.MjData) -> CameraPose:
        """Return the camera that shows every model drawn in `data`, whole, in this picture."""
        from ar4sim.sim.render_framing import fit_camera, visible_box

        lower, upper = visible_box(self.model, data, self._option.geomgroup)
        return CameraPose(fit_camera(lower, upper, float(self.model.vis.global_.fovy),
                                     self.width / self.height))

    def _mjv_camera(self, camera: Camera, data: mujoco.MjData
                    ) -> tuple[mujoco.MjvCamera, CameraPose | None]:
        import mujoco

        cam = mujoco.MjvCamera()
        if camera is None:
            camera = self.framing(data)
        if isinstance(camera, str):
            index = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_CAMERA, camera)
            if index < 0:
                names = ", ".join(camera_names(self.model)) or "(none)"
                raise RenderError(f"no camera '{camera}' in the model; cameras: {names}")
            cam.type = mujoco.mjtCamera.mjCAMERA_FIXED
            cam.fixedcamid = index
            return cam, None
        # A free camera gives the frustum (the model's fovy, the picture's aspect) that the
        # pose then places; framing counts on that fovy.
        mujoco.mjv_defaultFreeCamera(self.model, cam)
        return cam, camera

    def render(self, data: mujoco.MjData, camera: Camera = None) -> Image:
        """Return the picture of `data` seen from `camera`, as a (height, width, 3) uint8 array."""
        import mujoco

        cam, pose = self._mjv_camera(camera, data)
        self._gl.make_current()
        mujoco.mjv_updateScene(self.model, data, self._option, self._perturb, cam,
                               mujoco.mjtCatBit.mjCAT_ALL, self._scene)
        if pose is not None:
            R = pose.pose.rotation()
            for eye in self._scene.camera:
                eye.pos[:] = pose.pose.position
                eye.forward[:] = R[:, 0]
                eye.up[:] = R[:, 2]
        mujoco.mjr_render(self._viewport, self._scene, self._context)
        mujoco.mjr_readPixels(self._pixels, None, self._viewport, self._context)
        # OpenGL's rows start at the bottom.
        return np.flipud(self._pixels).copy()

    def close(self) -> None:
        """Free the OpenGL context."""
        gl = getattr(self, "_gl", None)
        if gl is not None:
            # MuJoCo frees its GL objects in the current context: this renderer's must be it,
            # not another renderer's of the same thread.
            gl.make_current()
            self._context.free()
            gl.free()
            self._gl = None  # type: ignore[assignment]

    def __enter__(self) -> OffscreenRenderer:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


# -- PNG ------------------------------------------------------------------------------------------
def _chunk(kind: bytes, body: bytes) -> bytes:
    return struct.pack(">I", len(body)) + kind + body + struct.pack(
        ">I", zlib.crc32(kind + body) & 0xFFFFFFFF
    )


def encode_png(image: Image) -> bytes:
    """Return the PNG file of an RGB (h, w, 3) or RGBA (h, w, 4) uint8 image."""
    pixels = np.ascontiguousarray(image)
    if pixels.dtype != np.uint8 or pixels.ndim != 3 or pixels.shape[2] not in (3, 4):
        raise RenderError(
            f"a PNG needs an (h, w, 3) or (h, w, 4) uint8 image, got {pixels.shape} {pixels.dtype}"
        )
    height, width, channels = pixels.shape
    colour_type = 2 if channels == 3 else 6
    # Each row starts with its filter byte: 0, no filter.
    rows = np.concatenate([np.zeros((height, 1), np.uint8), pixels.reshape(height, -1)], axis=1)
    header = struct.pack(">IIBBBBB", width, height, 8, colour_type, 0, 0, 0)
    return (b"\x89PNG\r\n\x1a\n" + _chunk(b"IHDR", header)
            + _chunk(b"IDAT", zlib.compress(rows.tobytes(), 6)) + _chunk(b"IEND", b""))


def write_png(path: str | Path, image: Image) -> Path:
    """Write `image` as a PNG file at `path`; return the path."""
    target = Path(path)
    try:
        target.write_bytes(encode_png(image))
    except OSError as exc:
        raise RenderError(f"cannot write '{target}': {exc.strerror}") from exc
    return target


# -- MP4 ------------------------------------------------------------------------------------------
class VideoWriter:
    """Writes RGB frames to an H.264 MP4 through the ffmpeg that imageio-ffmpeg ships."""

    def __init__(self, path: str | Path, width: int, height: int, fps: float = 30.0) -> None:
        try:
            import imageio_ffmpeg
        except ImportError as exc:
            raise RenderError(
                "writing MP4 needs the imageio-ffmpeg package: pip install imageio-ffmpeg"
            ) from exc
        if fps <= 0:
            raise RenderError(f"frames per second must be > 0, got {fps}")
        self.path = Path(path)
        self.size = (width, height)
        self.frames = 0
        # H.264 in yuv420p wants even sizes; the renderer is asked for even sizes by the callers.
        self._writer: Any = imageio_ffmpeg.write_frames(
            str(self.path), (width, height), fps=fps, codec="libx264", pix_fmt_out="yuv420p",
            macro_block_size=2, ffmpeg_log_level="error",
        )
        self._writer.send(None)

    def append(self, image: Image) -> None:
        """Add one frame, (height, width, 3) uint8."""
        if image.shape != (self.size[1], self.size[0], 3):
            raise RenderError(
                f"frame of shape {image.shape} does not match the video's "
                f"{self.size[1]}x{self.size[0]}x3"
            )
        self._writer.send(np.ascontiguousarray(image))
        self.frames += 1

    def close(self) -> None:
        """Finish the file."""
        if self._writer is not None:
            self._writer.close()
            self._writer = None

    def discard(self) -> None:
        """Stop writing and remove the file."""
        # With no frame sent, imageio-ffmpeg warns that the file is invalid: it is going.
        quiet = logging.getLogger("imageio_ffmpeg")
        was_disabled, quiet.disabled = quiet.disabled, True
        try:
            self.close()
        finally:
            quiet.disabled = was_disabled
        self.path.unlink(missing_ok=True)

    def __enter__(self) -> VideoWriter:
        return self

    def __exit__(self, exc_type: type[BaseException] | None, *exc: object) -> None:
        # A file cut short by an error goes; one stopped by Ctrl-C is kept, as far as it got.
        if exc_type is not None and issubclass(exc_type, Exception):
            self.discard()
        else:
            self.close()
