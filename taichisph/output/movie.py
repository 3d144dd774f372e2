"""`taichisph movie out/<case>`: a run's PNG frames (output.frames) as one MP4 or GIF.

Needs imageio and, for MP4, its ffmpeg wheel (`pip install "taichisph[movie]"`). The frames are
read in their numbered order; an MP4 frame's sides are padded to even sizes with white (H.264's
4:2:0 colour needs them even). The file is written under a temporary name and renamed, so a
stopped conversion leaves no half-written movie.
"""
from __future__ import annotations

import glob
import os
import sys

import numpy as np

from ..files import atomic_path

FORMATS = ("mp4", "gif")


class MovieError(RuntimeError):
    """No frames to convert, or the packages that write movies are missing."""


def frame_files(run_dir):
    files = sorted(glob.glob(os.path.join(run_dir, "frames", "*.png")))
    if not files:
        raise MovieError(f"no PNG frames in {os.path.join(run_dir, 'frames')} (a run writes them "
                         "with output.frames: true)")
    return files


def even_sides(image):
    """The image padded with white to an even height and width."""
    pad_h, pad_w = image.shape[0] % 2, image.shape[1] % 2
    if not (pad_h or pad_w):
        return image
    return np.pad(image, ((0, pad_h), (0, pad_w), (0, 0)), constant_values=255)


def make_movie(run_dir, fmt="mp4", fps=20.0, output=None, progress="stderr"):
    """Write the frames of `run_dir` as a movie, by default <run_dir>/<case>.<fmt>; returns its
    path. `progress`: a terminal stream for the progress bar, None, or "stderr": sys.stderr as it is
    at the call (not as it was at import: a stream replaced since may be closed)."""
    progress = sys.stderr if progress == "stderr" else progress
    if fmt not in FORMATS:
        raise MovieError(f"movie format {fmt!r}: expected one of {', '.join(FORMATS)}")
    files = frame_files(run_dir)
    try:
        import imageio.v2 as imageio
    except ImportError:
        raise MovieError('taichisph movie needs imageio: pip install "taichisph[movie]"') from None
    name = os.path.basename(files[0]).rsplit("_", 1)[0]  # frames are <case>_NNNNNN.png
    output = output or os.path.join(run_dir, f"{name}.{fmt}")
    if progress is not None and not progress.isatty():
        progress = None  # a bar redrawn in place is for a terminal, not a log
    with atomic_path(output) as tmp:
        options = {"fps": fps, "macro_block_size": 1, "format": "FFMPEG"} if fmt == "mp4" else \
            {"duration": 1000.0 / fps, "loop": 0, "format": "GIF"}
        try:
            writer = imageio.get_writer(tmp, **options)
        except (ImportError, RuntimeError, ValueError) as err:
            raise MovieError(f'cannot write {fmt.upper()} ({err}): pip install "taichisph[movie]"') from None
        with writer:
            for k, path in enumerate(files, 1):
                image = imageio.imread(path)[..., :3]
                writer.append_data(even_sides(image) if fmt == "mp4" else image)
                if progress is not None:
                    _bar(progress, k, len(files))
    if progress is not None:
        progress.write("\n")
    return output


def _bar(stream, done, total, width=40):
    filled = int(width * done / total)
    stream.write(f"\r[{'#' * filled}{'.' * (width - filled)}] {done}/{total} frames")
    stream.flush()
