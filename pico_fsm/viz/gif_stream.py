"""A GIF written frame by frame, so a whole maze run never holds its frames in memory.

matplotlib's ``PillowWriter`` (and Pillow's ``save_all``) keep every frame until the end: a
10-minute run at a frame every few ticks would need gigabytes. Here each frame is quantised to
one fixed palette (taken from the first frame plus a swatch of the plot colours), cropped to
the pixels that changed since the previous frame and appended to the file at once; identical
frames only lengthen the previous one. Pillow's GIF encoder does the LZW coding.
"""

from __future__ import annotations

from pathlib import Path
from types import TracebackType
from typing import IO

import numpy as np
from PIL import GifImagePlugin, Image

# Colours the plots use (tab10, greys, the active-state highlight) so that a colour absent from
# the first frame still has an exact palette entry later.
SWATCH = [
    "#1f77b4",
    "#ff7f0e",
    "#2ca02c",
    "#d62728",
    "#9467bd",
    "#8c564b",
    "#e377c2",
    "#7f7f7f",
    "#bcbd22",
    "#17becf",
    "#000000",
    "#404040",
    "#999999",
    "#d9d9d9",
    "#ffffff",
    "#ffd54f",
    "#e65100",
]


def _swatch_rgb() -> np.ndarray:
    return np.array([[int(c[i : i + 2], 16) for i in (1, 3, 5)] for c in SWATCH], dtype=np.uint8)


class GifStream:
    """``with GifStream(path, fps) as gif: gif.add(rgb)`` — frames are H×W×3 (or ×4) uint8."""

    def __init__(self, path: str | Path, fps: float, loop: bool = True) -> None:
        if not fps > 0:
            raise ValueError(f"fps must be > 0, got {fps}")
        self.path = Path(path)
        # GIF delays are in hundredths of a second.
        self.frame_ms = max(10, round(1000.0 / fps / 10) * 10)
        self.loop = loop
        self.frames = 0  # frames added (identical ones included)
        self.size: tuple[int, int] | None = None  # (width, height)
        self._fp: IO[bytes] | None = None
        self._palette: Image.Image | None = None
        self._prev: np.ndarray | None = None  # palette indices of the last frame
        self._pending: tuple[Image.Image, tuple[int, int], int] | None = None

    def __enter__(self) -> GifStream:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close()

    def add(self, frame: np.ndarray) -> None:
        rgb = np.ascontiguousarray(np.asarray(frame)[..., :3], dtype=np.uint8)
        height, width = rgb.shape[:2]
        if self.size is None:
            self._start(rgb)
        elif self.size != (width, height):
            raise ValueError(f"frame is {width}×{height}, the GIF is {self.size[0]}×{self.size[1]}")
        assert self._palette is not None and self._prev is not None
        img = Image.fromarray(rgb, "RGB").quantize(palette=self._palette, dither=Image.Dither.NONE)
        idx = np.asarray(img)
        self.frames += 1
        if self.frames == 1:
            self._pending = (img, (0, 0), self.frame_ms)
            self._prev = idx
            return
        changed = idx != self._prev
        if not changed.any():
            assert self._pending is not None
            im, offset, ms = self._pending
            self._pending = (im, offset, ms + self.frame_ms)
            return
        rows, cols = np.flatnonzero(changed.any(axis=1)), np.flatnonzero(changed.any(axis=0))
        box = (int(cols[0]), int(rows[0]), int(cols[-1]) + 1, int(rows[-1]) + 1)
        self._flush()
        self._pending = (img.crop(box), (box[0], box[1]), self.frame_ms)
        self._prev = idx

    def close(self) -> None:
        """Write the last frame and the trailer. A stream with no frame writes no file."""
        if self._fp is None:
            return
        self._flush()
        self._fp.write(b";")
        self._fp.close()
        self._fp = None

    def _start(self, rgb: np.ndarray) -> None:
        height, width = rgb.shape[:2]
        self.size = (width, height)
        swatch = np.repeat(_swatch_rgb()[None, :, :], 2, axis=0)
        sample = np.concatenate([rgb.reshape(-1, 3), swatch.reshape(-1, 3)])[None, :, :]
        self._palette = Image.fromarray(sample, "RGB").quantize(
            colors=256, method=Image.Quantize.MEDIANCUT, dither=Image.Dither.NONE
        )
        self._prev = np.zeros((height, width), dtype=np.uint8)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._fp = self.path.open("wb")
        first = Image.new("P", (width, height))
        first.putpalette(self._palette.getpalette() or [])
        info: dict[str, object] = {"duration": self.frame_ms}
        if self.loop:
            info["loop"] = 0
        header, _ = GifImagePlugin.getheader(first, None, info)
        for chunk in header:
            self._fp.write(chunk)

    def _flush(self) -> None:
        if self._pending is None or self._fp is None:
            return
        im, offset, ms = self._pending
        # disposal 1: leave the frame in place, the next (cropped) frame draws over it
        for chunk in GifImagePlugin.getdata(im, offset, duration=ms, disposal=1):
            self._fp.write(chunk)
        self._pending = None


def figure_rgb(fig: object) -> np.ndarray:
    """The Agg buffer of a drawn figure as an H×W×4 array (a view: copy before the next draw)."""
    return np.asarray(fig.canvas.buffer_rgba())  # type: ignore[attr-defined]
