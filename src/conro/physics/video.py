"""Offscreen rendering of a physics run: a camera that follows the robot, frames to a file.

MuJoCo renders through EGL (set in conro.physics before mujoco is imported), so no display
is needed.  Shadows are off: software GL draws them with speckles.  The camera looks at the
centre of the modules in the robot and backs off as the pieces spread apart.
"""

import os
import sys
from pathlib import Path

import mujoco
import numpy as np

from . import VIDEO_FORMATS as FORMATS
from .errors import RenderError

PALETTE = [
    np.array(c)
    for c in ((0.2, 0.45, 0.9), (0.95, 0.55, 0.15), (0.3, 0.75, 0.35), (0.85, 0.3, 0.35))
]


def _prefer_headless():
    """Use EGL when mujoco was imported before conro.physics could ask for it (so that it
    chose GLFW) and there is no display for GLFW anyway."""
    if not sys.platform.startswith("linux") or os.environ.get("DISPLAY"):
        return
    try:
        from mujoco.rendering.classic import gl_context
    except ImportError:  # older mujoco
        from mujoco import gl_context
    current = getattr(gl_context, "GLContext", None)
    if current is None or current.__module__ == "mujoco.glfw":
        from mujoco.egl import GLContext

        gl_context.GLContext = GLContext


class Recorder:
    """Attach to a PhysicsWorld: renders one frame every `1/fps` simulated seconds · speed."""

    def __init__(self, world, path, fps=20, speed=2.0, width=640, height=400, stills=()):
        """speed: simulated seconds per second of video; stills: simulated times whose
        frames are kept in `self.stills` (for a picture in a report)."""
        self.world = world
        self.path = Path(path)
        if self.path.suffix.lower() not in FORMATS:
            raise ValueError(f"{path}: a video is .mp4 or .gif")
        self.every = speed / fps  # simulated seconds between frames
        self.fps = fps
        self.want = sorted(stills)
        self.stills = {}
        self.tmp = self.path.with_name(".conro-" + self.path.name)
        self.out = None
        _prefer_headless()
        try:
            self.renderer = mujoco.Renderer(world.m, height, width)
        except Exception as e:  # no GL context: say what is missing, once
            raise RenderError(
                f"offscreen rendering is not available ({e}); it needs EGL (libEGL, e.g."
                " Mesa) or another backend through MUJOCO_GL=osmesa"
            ) from None
        m = world.m  # the two box geoms of each module: (back half, front half)
        self.geoms = [
            (m.body_geomadr[b], m.body_geomadr[f])
            for b, f in zip(world.back_id, world.front_id, strict=True)
        ]
        self.cam = mujoco.MjvCamera()
        self.cam.type = mujoco.mjtCamera.mjCAMERA_FREE
        self.cam.azimuth = 120.0
        self.cam.elevation = -30.0
        self.look = None
        self.dist = None
        self.next = 0.0
        world.on_step.append(self._step)

    def _aim(self):
        w = self.world
        live = [w.slot[i] for i in range(len(w.names)) if w.present[i]]
        pts = w.d.subtree_com[w.back_id[live]]
        centre = pts.mean(axis=0)
        spread = float(np.max(np.linalg.norm(pts[:, :2] - centre[:2], axis=1))) if live else 0
        dist = max(0.6, 2.4 * spread + 0.3)
        if self.look is None:
            self.look, self.dist = centre, dist
        else:  # follow smoothly, so that a cut or a join does not jerk the picture
            self.look = self.look + 0.1 * (centre - self.look)
            self.dist = self.dist + 0.1 * (dist - self.dist)
        self.cam.lookat[:] = self.look
        self.cam.distance = self.dist

    def _step(self, world):
        if world.t_phys + 1e-9 < self.next:
            return
        self.next += self.every
        picture = self.frame()
        if self.want and world.t_phys + 1e-9 >= self.want[0]:
            self.stills[self.want.pop(0)] = picture
        if self.out is None:
            self.out = self._open()
        self.out.append_data(picture)

    def _open(self):
        import imageio.v2 as imageio

        if self.path.suffix.lower() == ".gif":
            return imageio.get_writer(self.tmp, format="GIF", duration=1.0 / self.fps, loop=0)
        return imageio.get_writer(
            self.tmp,
            format="FFMPEG",
            fps=self.fps,
            codec="libx264",
            quality=6,
            macro_block_size=8,
        )

    def _colour(self):
        """Each piece of the robot in its own colour, so that a cut shows."""
        w = self.world
        seen = set()
        piece = 0
        for i in range(len(w.names)):
            if i in seen or not w.present[i]:
                continue
            members = w.piece(i)
            seen |= members
            base = PALETTE[piece % len(PALETTE)]
            piece += 1
            for j in members:
                back, front = self.geoms[w.slot[j]]
                dim = 1.0 if w.alive[j] else 0.35  # a failed module goes dark
                w.m.geom_rgba[back, :3] = base * 0.75 * dim
                w.m.geom_rgba[front, :3] = np.minimum(1.0, base * 1.15) * dim

    def frame(self):
        """The picture now, as an (height, width, 3) uint8 array."""
        self._aim()
        self._colour()
        r = self.renderer
        r.update_scene(self.world.d, camera=self.cam)
        r.scene.flags[mujoco.mjtRndFlag.mjRND_SHADOW] = 0
        r.scene.flags[mujoco.mjtRndFlag.mjRND_REFLECTION] = 0
        return r.render().copy()

    def write(self):
        """Finish the file (frames went to a temporary name: never half a video)."""
        try:
            if self.out is not None:
                self.out.close()
                self.out = None
                self.tmp.replace(self.path)
        finally:
            self.abandon()
        return self.path

    def abandon(self):
        """Close everything and leave no temporary file (all that is left if the run failed)."""
        if self.out is not None:
            self.out.close()
            self.out = None
        if self.tmp.exists():
            self.tmp.unlink()
        self.renderer.close()


__all__ = ["FORMATS", "Recorder", "RenderError"]
