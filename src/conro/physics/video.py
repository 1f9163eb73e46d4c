"""Offscreen rendering of a physics run: a camera that follows the robot, frames to a file.

MuJoCo renders through mujoco.Renderer with the backend MUJOCO_GL names, so no display is
needed with EGL: run_scenario asks for it (gl.prefer_headless_gl) before mujoco is first
imported; code that builds a PhysicsWorld itself calls that first, or sets MUJOCO_GL.
Shadows are off: software GL draws them with speckles.  The camera looks at the centre of
the modules in the robot and backs off as the pieces spread apart.

A video plays in real time unless a speed is asked for, which the caption then says; the
caption (drawn with Pillow, which imageio needs anyway) gives the simulated time and what
the scenario layer says of each piece, next to the piece's colour.  A GIF is rendered at
half size and ten frames a second, and thinned out further until it is under GIF_BUDGET.
"""

import os
from collections.abc import Callable, Collection, Iterable
from pathlib import Path
from typing import TYPE_CHECKING, Any

import mujoco
import numpy as np
import numpy.typing as npt

from . import VIDEO_FORMATS as FORMATS
from . import gl
from .errors import RenderError

if TYPE_CHECKING:
    from PIL.Image import Image as PILImage

    from .world import PhysicsWorld

Picture = npt.NDArray[np.uint8]  # (height, width, 3) RGB
# caption(world, pieces): the caption's lines
Caption = Callable[["PhysicsWorld", Iterable[Collection[int]]], list[str]]

GIF_BUDGET = 5_000_000  # bytes
PALETTE = [
    np.array(c)
    for c in ((0.2, 0.45, 0.9), (0.95, 0.55, 0.15), (0.3, 0.75, 0.35), (0.85, 0.3, 0.35))
]


class Recorder:
    """Attach to a PhysicsWorld: renders one frame every `1/fps` simulated seconds · speed."""

    def __init__(
        self,
        world: "PhysicsWorld",
        path: str | os.PathLike[str],
        fps: int | None = None,
        speed: float = 1.0,
        width: int = 640,
        height: int = 400,
        stills: Iterable[float] = (),
        caption: Caption | None = None,
    ) -> None:
        """speed: simulated seconds per second of video (1: real time); fps: frames per
        second of video (20 for MP4, 10 for GIF); stills: simulated times whose frames are
        kept in `self.stills` (for a picture in a report); caption(world, pieces): lines
        of text for the caption, the first about the whole robot and then one per piece
        (pieces: sets of module numbers, in the order of their colours)."""
        self.world = world
        self.path = Path(path)
        if self.path.suffix.lower() not in FORMATS:
            raise ValueError(f"{path}: a video is .mp4 or .gif")
        self.gif = self.path.suffix.lower() == ".gif"
        fps = fps or (10 if self.gif else 20)
        self.every = speed / fps  # simulated seconds between frames
        self.fps = fps
        self.speed = speed
        self.caption = caption
        self.font: Any = None  # Pillow's font, once the first caption is drawn
        self.pieces: list[set[int]] = []
        self.want = sorted(stills)
        self.stills: dict[float, Picture] = {}
        self.tmp = self.path.with_name(".conro-" + self.path.name)
        self.out: Any = None  # imageio's writer, or a _Gif
        try:
            self.renderer = mujoco.Renderer(world.m, height, width)
        except Exception as e:  # no GL context: say what is missing, once
            raise RenderError(f"offscreen rendering is not available ({e}); {gl.hint()}") from None
        m = world.m  # the two box geoms of each module: (back half, front half)
        self.geoms = [
            (m.body_geomadr[b], m.body_geomadr[f])
            for b, f in zip(world.back_id, world.front_id, strict=True)
        ]
        self.cam = mujoco.MjvCamera()
        self.cam.type = mujoco.mjtCamera.mjCAMERA_FREE
        self.cam.azimuth = 120.0
        self.cam.elevation = -30.0
        self.look: npt.NDArray[np.float64] | None = None
        self.dist: float | None = None
        self.next = 0.0
        world.on_step.append(self._step)

    def _aim(self) -> None:
        w = self.world
        live = [w.slot[i] for i in range(len(w.names)) if w.present[i]]
        pts = w.d.subtree_com[w.back_id[live]]
        centre = pts.mean(axis=0)
        spread = float(np.max(np.linalg.norm(pts[:, :2] - centre[:2], axis=1))) if live else 0
        dist = max(0.6, 2.4 * spread + 0.3)
        if self.look is None or self.dist is None:  # (the two are set together)
            self.look, self.dist = centre, dist
        else:  # follow smoothly, so that a cut or a join does not jerk the picture
            self.look = self.look + 0.1 * (centre - self.look)
            self.dist = self.dist + 0.1 * (dist - self.dist)
        self.cam.lookat[:] = self.look
        self.cam.distance = self.dist

    def _step(self, world: "PhysicsWorld") -> None:
        if world.t_phys + 1e-9 < self.next:
            return
        self.next += self.every
        picture = self._captioned(self.frame())
        if self.want and world.t_phys + 1e-9 >= self.want[0]:
            self.stills[self.want.pop(0)] = picture
        if self.out is None:
            self.out = self._open()
        self.out.append_data(picture)

    def _captioned(self, picture: Picture) -> Picture:
        """The frame with its caption: time and speed, then each piece by its colour."""
        from PIL import Image, ImageDraw, ImageFont

        lines = [f"t = {self.world.t_phys:5.1f} s"]
        if self.caption is not None:
            lines = self.caption(self.world, self.pieces)
        if self.speed != 1:
            lines[0] += f"   (played at {self.speed:g}x)"
        image = Image.fromarray(picture)
        draw = ImageDraw.Draw(image, "RGBA")
        size = 26 if self.gif else 15  # the GIF is halved: its text is drawn twice as big
        if self.font is None:
            self.font = ImageFont.load_default(size=size)
        font = self.font
        step = size + 5
        shown = lines[: 1 + 6]  # at most six pieces: the rest would hide the robot
        draw.rectangle((0, 0, image.width, 6 + step * len(shown)), fill=(255, 255, 255, 200))
        for k, text in enumerate(shown):
            x, y = 8, 4 + step * k
            if k:  # a swatch of the piece's colour
                colour = tuple(int(255 * c) for c in PALETTE[(k - 1) % len(PALETTE)])
                draw.rectangle((x, y + 3, x + size, y + size), fill=colour, outline=(0, 0, 0))
                x += size + 8
            draw.text((x, y), text, fill=(0, 0, 0), font=font)
        return np.asarray(image)

    def _open(self) -> Any:
        import imageio.v2 as imageio

        if self.gif:
            return _Gif(self.tmp, self.fps)
        return imageio.get_writer(
            self.tmp,
            format="FFMPEG",
            fps=self.fps,
            codec="libx264",
            quality=6,
            macro_block_size=8,
        )

    def _colour(self) -> None:
        """Each piece of the robot in its own colour, so that a cut shows."""
        w = self.world
        seen = set()
        piece = 0
        self.pieces = []
        for i in range(len(w.names)):
            if i in seen or not w.present[i]:
                continue
            members = w.piece(i)
            seen |= members
            self.pieces.append(members)
            base = PALETTE[piece % len(PALETTE)]
            piece += 1
            for j in members:
                back, front = self.geoms[w.slot[j]]
                dim = 1.0 if w.alive[j] else 0.35  # a failed module goes dark
                w.m.geom_rgba[back, :3] = base * 0.75 * dim
                w.m.geom_rgba[front, :3] = np.minimum(1.0, base * 1.15) * dim

    def frame(self) -> Picture:
        """The picture now, as an (height, width, 3) uint8 array."""
        self._aim()
        self._colour()
        r = self.renderer
        r.update_scene(self.world.d, camera=self.cam)
        r.scene.flags[mujoco.mjtRndFlag.mjRND_SHADOW] = 0
        r.scene.flags[mujoco.mjtRndFlag.mjRND_REFLECTION] = 0
        return r.render().copy()

    def write(self) -> Path:
        """Finish the file (frames went to a temporary name: never half a video)."""
        try:
            if self.out is not None:
                self.out.close()
                self.out = None
                self.tmp.replace(self.path)
        finally:
            self.abandon()
        return self.path

    def abandon(self) -> None:
        """Close everything and leave no temporary file (all that is left if the run failed)."""
        if self.out is not None:
            self.out.close()
            self.out = None
        if self.tmp.exists():
            self.tmp.unlink()
        self.renderer.close()


class _Gif:
    """A GIF at half size in one palette (the pieces' colours in it), without dithering,
    which keeps it small; written on close, every other frame dropped (each shown twice
    as long) until it is under GIF_BUDGET."""

    def __init__(self, path: Path, fps: float) -> None:
        self.path = path
        self.fps = fps
        self.frames: list[PILImage] = []
        self.palette: PILImage | None = None

    def append_data(self, picture: Picture) -> None:
        from PIL import Image

        image = Image.fromarray(picture)
        image = image.resize((image.width // 2, image.height // 2), Image.Resampling.BOX)
        if self.palette is None:
            self.palette = _palette(image)
        self.frames.append(image.quantize(palette=self.palette, dither=Image.Dither.NONE))

    def close(self) -> None:
        frames, ms = self.frames, 1000 / self.fps
        while True:
            frames[0].save(
                self.path, format="GIF", save_all=True, append_images=frames[1:],
                duration=round(ms), loop=0,
            )  # fmt: skip
            if self.path.stat().st_size <= GIF_BUDGET or len(frames) < 2:
                return
            frames, ms = frames[::2], 2 * ms


def _palette(first: "PILImage") -> "PILImage":
    """128 colours from the first frame and every piece colour in light and shade."""
    from PIL import Image

    shades = [(c * k).clip(0, 1) for c in PALETTE for k in (0.3, 0.5, 0.75, 0.9, 1.0, 1.15)]
    strip = np.repeat(np.array([[(255 * c).astype(np.uint8) for c in shades]]), 8, axis=0)
    sheet = Image.new("RGB", (first.width, first.height + 8))
    sheet.paste(first, (0, 0))
    sheet.paste(
        Image.fromarray(strip).resize((first.width, 8), Image.Resampling.NEAREST),
        (0, first.height),
    )
    return sheet.quantize(colors=128, dither=Image.Dither.NONE)


__all__ = ["FORMATS", "Recorder", "RenderError"]
