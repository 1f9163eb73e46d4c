"""Offscreen rendering of a physics run: a camera that follows the robot, frames to a file.

MuJoCo renders through EGL (set in conro.physics before mujoco is imported), so no display
is needed.  Shadows are off: software GL draws them with speckles.  The camera looks at the
centre of the modules in the robot and backs off as the pieces spread apart.
"""

from pathlib import Path

import mujoco
import numpy as np

FORMATS = (".mp4", ".gif")


class Recorder:
    """Attach to a PhysicsWorld: renders one frame every `1/fps` simulated seconds · speed."""

    def __init__(self, world, path, fps=20, speed=2.0, width=640, height=400):
        self.world = world
        self.path = Path(path)
        if self.path.suffix.lower() not in FORMATS:
            raise ValueError(f"{path}: a video is .mp4 or .gif")
        self.every = speed / fps  # simulated seconds between frames
        self.fps = fps
        self.renderer = mujoco.Renderer(world.m, height, width)
        self.cam = mujoco.MjvCamera()
        self.cam.type = mujoco.mjtCamera.mjCAMERA_FREE
        self.cam.azimuth = 120.0
        self.cam.elevation = -30.0
        self.look = None
        self.dist = None
        self.frames = []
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
        self.frames.append(self.frame())

    def frame(self):
        """The picture now, as an (height, width, 3) uint8 array."""
        self._aim()
        r = self.renderer
        r.update_scene(self.world.d, camera=self.cam)
        r.scene.flags[mujoco.mjtRndFlag.mjRND_SHADOW] = 0
        r.scene.flags[mujoco.mjtRndFlag.mjRND_REFLECTION] = 0
        return r.render().copy()

    def write(self):
        """Write the frames to the file (through a temporary name: never half a video)."""
        import imageio.v2 as imageio

        tmp = self.path.with_name(".conro-" + self.path.name)
        try:
            if self.path.suffix.lower() == ".gif":
                imageio.mimsave(tmp, self.frames, format="GIF", duration=1.0 / self.fps, loop=0)
            else:
                with imageio.get_writer(
                    tmp,
                    format="FFMPEG",
                    fps=self.fps,
                    codec="libx264",
                    quality=6,
                    macro_block_size=8,
                ) as out:
                    for f in self.frames:
                        out.append_data(f)
            tmp.replace(self.path)
        finally:
            if tmp.exists():
                tmp.unlink()
        self.renderer.close()
        return self.path


__all__ = ["FORMATS", "Recorder"]
