"""``mvp-gnc color-correct``: underwater colour correction of image files and folders, in parallel,
with a before/after contact sheet."""

from __future__ import annotations

import argparse
import math
import os
import sys
import time
from concurrent.futures import ThreadPoolExecutor, as_completed
from pathlib import Path
from typing import Optional, Sequence

import numpy as np

from .colour import (ColourCorrectionSettings, SETTINGS_FIELDS, collect_images, correct_colour,
                     make_settings, read_image, write_image)

#: Longest side of a contact-sheet thumbnail, px.
THUMB_PX = 256
#: Suffixes that cannot hold 16-bit samples: a 16-bit image read from one is written as PNG.
_EIGHT_BIT_ONLY = {".jpg", ".jpeg", ".bmp", ".webp"}
CONTACT_SHEET = "contact_sheet.png"


def thumbnail(image: np.ndarray, longest_px: int = THUMB_PX) -> np.ndarray:
    """8-bit RGB thumbnail by block averaging with an integer factor (longest side <= longest_px)."""
    a = image.astype(np.float64) / (65535.0 if image.dtype == np.uint16 else 255.0)
    f = max(1, math.ceil(max(a.shape[:2]) / longest_px))
    h, w = (a.shape[0] // f) or 1, (a.shape[1] // f) or 1
    if f > 1 and a.shape[0] >= f and a.shape[1] >= f:
        a = a[:h * f, :w * f].reshape(h, f, w, f, 3).mean(axis=(1, 3))
    return np.round(np.clip(a, 0, 1) * 255).astype(np.uint8)


def contact_sheet(pairs: Sequence[tuple[np.ndarray, np.ndarray]], longest_px: int = THUMB_PX,
                  gap_px: int = 4) -> np.ndarray:
    """One row per image: before on the left, after on the right, on a white background."""
    thumbs = [(thumbnail(b, longest_px), thumbnail(a, longest_px)) for b, a in pairs]
    if not thumbs:
        raise ValueError("pairs = []: expected at least one (before, after) pair")
    cell_h = max(t[0].shape[0] for t in thumbs)
    cell_w = max(t[0].shape[1] for t in thumbs)
    sheet = np.full((len(thumbs) * (cell_h + gap_px) + gap_px, 2 * cell_w + 3 * gap_px, 3), 255,
                    dtype=np.uint8)
    for i, (b, a) in enumerate(thumbs):
        y = gap_px + i * (cell_h + gap_px)
        sheet[y:y + b.shape[0], gap_px:gap_px + b.shape[1]] = b
        x = 2 * gap_px + cell_w
        sheet[y:y + a.shape[0], x:x + a.shape[1]] = a
    return sheet


def output_stems(files: Sequence[Path]) -> list[str]:
    """Output file stems in input order: the source stem, ``_2``, ``_3``... on a clash (so the
    names do not depend on which image finishes first)."""
    taken: set[str] = {Path(CONTACT_SHEET).stem}
    out = []
    for src in files:
        stem, n = src.stem, 2
        while stem.lower() in taken:
            stem = f"{src.stem}_{n}"
            n += 1
        taken.add(stem.lower())
        out.append(stem)
    return out


def output_suffix(source: Path, image: np.ndarray) -> str:
    """The source's suffix, or ``.png`` for 16-bit data read from an 8-bit-only format."""
    suffix = source.suffix.lower()
    return ".png" if image.dtype == np.uint16 and suffix in _EIGHT_BIT_ONLY else suffix


class _Progress:
    """A one-line progress bar on a terminal; one line per image otherwise (logs)."""

    def __init__(self, total: int, stream=None) -> None:
        self.total, self.done = total, 0
        self.stream = sys.stderr if stream is None else stream
        self.tty = hasattr(stream, "isatty") and stream.isatty()

    def step(self, label: str) -> None:
        self.done += 1
        width = 30
        filled = width * self.done // self.total
        line = f"[{'#' * filled}{'.' * (width - filled)}] {self.done}/{self.total} {label}"
        if self.tty:
            self.stream.write("\r" + line[:100].ljust(100))
            if self.done == self.total:
                self.stream.write("\n")
        else:
            self.stream.write(line + "\n")
        self.stream.flush()


def run(inputs: Sequence[str], out_dir: str | Path, settings: ColourCorrectionSettings,
        jobs: Optional[int] = None, sheet: bool = True, stream=None) -> dict:
    """Correct every image of ``inputs`` into ``out_dir`` (see ``mvp-gnc color-correct -h``).

    Returns a summary: ``written`` (list of (source, target)), ``failed`` (list of (source,
    message)), ``megapixels``, ``seconds`` and ``contact_sheet`` (path or None).
    """
    files = collect_images(list(inputs))
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    jobs = max(1, jobs or os.cpu_count() or 1)
    stems = output_stems(files)
    progress = _Progress(len(files), stream)
    results: dict[int, tuple] = {}
    start = time.perf_counter()

    def work(i: int, src: Path):
        image = read_image(src)
        fixed = correct_colour(image, settings)
        target = out / f"{stems[i]}{output_suffix(src, fixed)}"
        write_image(target, fixed)
        return target, image, fixed

    with ThreadPoolExecutor(max_workers=jobs) as pool:
        futures = {pool.submit(work, i, src): (i, src) for i, src in enumerate(files)}
        for fut in as_completed(futures):
            i, src = futures[fut]
            try:
                target, image, fixed = fut.result()
                thumbs = (thumbnail(image), thumbnail(fixed)) if sheet else None
                results[i] = (src, target, image.shape[0] * image.shape[1], thumbs, None)
            except (ValueError, OSError) as err:
                results[i] = (src, None, 0, None, str(err))
            progress.step(src.name)
    seconds = time.perf_counter() - start
    ordered = [results[i] for i in sorted(results)]
    summary = {
        "written": [(r[0], r[1]) for r in ordered if r[4] is None],
        "failed": [(r[0], r[4]) for r in ordered if r[4] is not None],
        "megapixels": sum(r[2] for r in ordered) / 1e6,
        "seconds": seconds,
        "contact_sheet": None,
    }
    pairs = [r[3] for r in ordered if r[3] is not None]
    if sheet and pairs:
        path = out / CONTACT_SHEET
        write_image(path, contact_sheet(pairs))
        summary["contact_sheet"] = path
    return summary


def _color_correct(args: argparse.Namespace) -> int:
    settings = make_settings(**{f: getattr(args, f) for f in SETTINGS_FIELDS})
    summary = run(args.inputs, args.out, settings, jobs=args.jobs, sheet=not args.no_sheet)
    for src, target in summary["written"]:
        print(f"{src} -> {target}")
    for src, message in summary["failed"]:
        print(f"error: {message}", file=sys.stderr)
    n = len(summary["written"])
    rate = summary["megapixels"] / summary["seconds"] if summary["seconds"] > 0 else float("nan")
    print(f"{n} image(s) corrected, {len(summary['failed'])} failed, "
          f"{summary['megapixels']:.2f} MP in {summary['seconds']:.2f} s ({rate:.2f} MP/s)")
    if summary["contact_sheet"]:
        print(f"contact sheet (before | after, one row per image in the order above): "
              f"{summary['contact_sheet']}")
    return 1 if summary["failed"] else 0


def register(sub: argparse._SubParsersAction) -> None:
    d = ColourCorrectionSettings()
    p = sub.add_parser(
        "color-correct", help="underwater colour correction of images (Ancuti et al. 2018)",
        description="Colour-correct underwater images by colour balance and multi-scale fusion "
        "(Ancuti et al., IEEE TIP 27(1), 2018): red compensation from green, Gray-World in linear "
        "light, a range normalisation, a gamma-corrected and a sharpened input fused with "
        "Laplacian, saliency and saturation weights over a Laplacian pyramid. 8- and 16-bit "
        "images, EXIF orientation applied.")
    p.add_argument("inputs", nargs="+", metavar="IN", help="image files or folders of images")
    p.add_argument("--out", required=True, metavar="DIR", help="output folder (created)")
    p.add_argument("--jobs", type=int, default=None,
                   help="images corrected at once (default: the number of CPUs)")
    p.add_argument("--no-sheet", action="store_true", help="do not write contact_sheet.png")
    p.add_argument("--red-alpha", dest="red_alpha", type=float, default=None,
                   help=f"red compensation alpha (default {d.red_alpha:g}, the paper's)")
    p.add_argument("--compensate-blue", dest="compensate_blue", action="store_const", const=True,
                   default=None, help="also compensate blue from green (turbid water)")
    p.add_argument("--blue-alpha", dest="blue_alpha", type=float, default=None,
                   help=f"blue compensation alpha (default {d.blue_alpha:g})")
    p.add_argument("--gamma", type=float, default=None,
                   help=f"exponent of the gamma-corrected input (default {d.gamma:g})")
    p.add_argument("--sharpen-sigma", dest="sharpen_sigma_px", type=float, default=None,
                   help=f"unsharp-masking Gaussian sigma, px (default {d.sharpen_sigma_px:g})")
    p.add_argument("--no-stretch-range", dest="stretch_range", action="store_const", const=False,
                   default=None, help="do not normalise the balanced image's range before fusion "
                   "(the paper's pipeline as printed; results keep the water's veil)")
    p.add_argument("--range-clip", dest="range_clip_percent", type=float, default=None,
                   help="%% of the channel values saturated at each end by the range normalisation "
                   f"(default {d.range_clip_percent:g}; 0: min-max)")
    p.add_argument("--sharpen-clip", dest="sharpen_clip_percent", type=float, default=None,
                   help="%% of pixels saturated at each end by the unsharp mask's stretch "
                   f"(default {d.sharpen_clip_percent:g}; 0: min-max)")
    p.add_argument("--delta", type=float, default=None,
                   help=f"weight regularisation delta (default {d.delta:g}, the paper's)")
    p.add_argument("--levels", type=int, default=None,
                   help="pyramid levels (default: from the image size)")
    p.set_defaults(func=_color_correct)
