"""Writing RGB frames to a GIF (Pillow) or an MP4 (an ffmpeg process fed raw frames).

The file is written under a temporary name next to the target and renamed when complete, so
an interrupted or failing write leaves nothing behind.
"""

from __future__ import annotations

import os
import shutil
import subprocess
from pathlib import Path

import numpy as np

from ..errors import CacheError, SolveError


def _gif(tmp: Path, frames, fps: int) -> int:
    from PIL import Image

    images, palette = [], None
    for rgb in frames:
        im = Image.fromarray(np.ascontiguousarray(rgb[..., :3]))
        if palette is None:  # one palette from the first frame: fast, and no flicker
            palette = im.quantize(colors=128, method=Image.Quantize.MEDIANCUT)
            images.append(palette)
        else:
            images.append(im.quantize(palette=palette, dither=Image.Dither.NONE))
    if not images:
        raise SolveError("no frames to write")
    images[0].save(tmp, format="GIF", save_all=True, append_images=images[1:],
                   duration=max(1, round(1000 / fps)), loop=0, optimize=False)
    return len(images)


def _mp4(tmp: Path, frames, fps: int) -> int:
    ffmpeg = shutil.which("ffmpeg")
    if ffmpeg is None:
        raise SolveError("writing .mp4 needs ffmpeg, which is not on the PATH")
    proc, count = None, 0
    try:
        for rgb in frames:
            rgb = np.ascontiguousarray(rgb[..., :3], dtype=np.uint8)
            if proc is None:
                h, w = rgb.shape[:2]
                proc = subprocess.Popen(
                    [ffmpeg, "-y", "-loglevel", "error", "-f", "rawvideo", "-pix_fmt", "rgb24",
                     "-s", f"{w}x{h}", "-r", str(fps), "-i", "-", "-vf",
                     "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-pix_fmt", "yuv420p", "-f", "mp4",
                     str(tmp)], stdin=subprocess.PIPE, stderr=subprocess.PIPE)
            proc.stdin.write(rgb.tobytes())
            count += 1
        if proc is None:
            raise SolveError("no frames to write")
        proc.stdin.close()
        err = proc.stderr.read().decode(errors="replace").strip()
        if proc.wait() != 0:
            raise SolveError(f"ffmpeg failed: {err.splitlines()[-1] if err else proc.returncode}")
    finally:
        if proc is not None and proc.poll() is None:
            proc.kill()
            proc.wait()
    return count


def write_frames(out, frames, fps: int) -> int:
    """Write the frames (an iterable of H x W x 3 or 4 uint8 arrays) to `out` (.gif or .mp4);
    returns the number of frames."""
    out = Path(out)
    tmp = out.with_name(f".{out.stem}.{os.getpid()}.tmp{out.suffix}")
    try:
        n = (_gif if out.suffix.lower() == ".gif" else _mp4)(tmp, frames, fps)
        os.replace(tmp, out)
    except OSError as exc:  # a full disk, a vanished folder: one line, no debris
        tmp.unlink(missing_ok=True)
        raise CacheError(f"{out}: cannot write the animation ({exc.strerror or exc})") from None
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    return n
