"""The colour-correction figures: metrics on the shared underwater images, the colour chart, speed.

``python -m mvp_gnc.analysis.colour_study [--data ../shared/data/images] [--figures DIR]`` prints

1. UCIQE and UIQM of each LSUI raw image, of Gray-World alone, of CLAHE, of ours (the full method)
   and of the human-picked LSUI reference;
2. on the colour chart, the CIEDE2000 between the in-air patches and the underwater ones: raw,
   Gray-World, CLAHE, ours (mean and max over the 24 patches);
3. megapixels per second of ours (C++ on OpenCV) and of the numpy/scipy implementation of the same
   method (:mod:`mvp_gnc.analysis.colour_numpy`), in the same run on the same image, with the
   largest and mean difference of their 8-bit outputs;

4. with ``--stages``, the same means after each stage of the method (compensation, Gray-World,
   range normalisation, the two inputs, the fusion) and for the paper's pipeline as printed
   (``stretch_range=False``), which is how the stage that costs contrast was found;

and with ``--figures`` writes ``colour_lsui.jpg`` and ``colour_chart.jpg`` there (small versions of
the images, for docs/).
"""

from __future__ import annotations

import argparse
import os
import time
from pathlib import Path
from typing import Callable

import numpy as np

from .._core import imaging as _im
from . import chart, colour, colour_numpy, image_metrics

LSUI_NAMES = ("30", "44", "47", "49")
#: The shared images: $MVP_SHARED_DATA_DIR/images, else ../shared/data/images from the repository root.
DEFAULT_DATA = Path(os.environ.get("MVP_SHARED_DATA_DIR", "../shared/data")) / "images"


def _gray_world_u8(img: np.ndarray) -> np.ndarray:
    return np.round(colour.gray_world(img) * 255).astype(np.uint8)


def methods() -> dict[str, Callable[[np.ndarray], np.ndarray]]:
    """The compared corrections of an 8-bit RGB image, by name."""
    return {"gray-world": _gray_world_u8, "clahe": _im.clahe_lightness, "ours": colour.correct_colour}


def lsui_table(data: Path) -> list[dict]:
    rows = []
    for name in LSUI_NAMES:
        raw = colour.read_image(data / "lsui_paired" / "raw" / f"{name}.jpg")
        ref = colour.read_image(data / "lsui_paired" / "reference" / f"{name}.jpg")
        images = {"raw": raw, **{k: f(raw) for k, f in methods().items()}, "reference": ref}
        rows.append({"image": name, "images": images,
                     "uciqe": {k: image_metrics.uciqe(v) for k, v in images.items()},
                     "uiqm": {k: image_metrics.uiqm(v) for k, v in images.items()}})
    return rows


def chart_table(data: Path) -> dict:
    air = colour.read_image(data / "colorchart" / "calib_1_above.png")
    under = colour.read_image(data / "colorchart" / "calib_1_under.png")
    ca, cu = chart.locate_chart(air), chart.locate_chart(under)
    images = {"raw": under, **{k: f(under) for k, f in methods().items()}}
    de = {k: chart.chart_delta_e(ca.rgb, chart.sample_patches(v, cu)) for k, v in images.items()}
    return {"air": air, "air_chart": ca, "under_chart": cu, "images": images, "delta_e": de}


def speed(image: np.ndarray, repeats: int = 3) -> dict:
    """Best-of-``repeats`` wall time of ours and of the numpy peer on ``image``."""
    def best(f):
        times = []
        for _ in range(repeats):
            t0 = time.perf_counter()
            out = f(image)
            times.append(time.perf_counter() - t0)
        return min(times), out
    t_ours, ours = best(colour.correct_colour)
    t_np, peer = best(colour_numpy.correct_colour)
    mp = image.shape[0] * image.shape[1] / 1e6
    diff = np.abs(ours.astype(int) - peer.astype(int))
    return {"megapixels": mp, "ours_mp_s": mp / t_ours, "numpy_mp_s": mp / t_np,
            "ours_s": t_ours, "numpy_s": t_np, "max_diff": int(diff.max()),
            "mean_diff": float(diff.mean())}


def _u8(unit: np.ndarray) -> np.ndarray:
    return np.round(np.clip(unit, 0.0, 1.0) * 255.0).astype(np.uint8)


def stage_images(image: np.ndarray) -> dict[str, np.ndarray]:
    """The 8-bit image after each stage of the method (default settings), by stage name."""
    s = colour.make_settings()
    compensated = colour.compensate_channels(image, s)
    balanced = colour.gray_world(compensated)
    ranged = colour.normalize_range(balanced, s.range_clip_percent)
    return {
        "raw": image,
        "1 compensated": _u8(compensated),
        "2 gray-world (linear light)": _u8(balanced),
        "2b range normalised": _u8(ranged),
        "3 input 1: gamma": _u8(colour.gamma_input(ranged, s.gamma)),
        "3 input 2: sharpened": _u8(colour.sharpened_input(ranged, s.sharpen_sigma_px,
                                                           s.sharpen_clip_percent)),
        "5 fused (ours)": colour.correct_colour(image, s),
        "paper as printed (no 2b)": colour.correct_colour(image, s, stretch_range=False),
    }


def stage_table(data: Path) -> list[dict]:
    """Mean UCIQE and UIQM over the LSUI images and the chart's mean CIEDE2000 after each stage."""
    per_image = [stage_images(colour.read_image(data / "lsui_paired" / "raw" / f"{n}.jpg"))
                 for n in LSUI_NAMES]
    air = colour.read_image(data / "colorchart" / "calib_1_above.png")
    under = colour.read_image(data / "colorchart" / "calib_1_under.png")
    ca, cu = chart.locate_chart(air), chart.locate_chart(under)
    chart_stages = stage_images(under)
    rows = []
    for k in per_image[0]:
        terms = [image_metrics.uciqe_terms(imgs[k]) for imgs in per_image]
        rows.append({"stage": k, "uciqe": float(np.mean([t.uciqe for t in terms])),
                     "con_l": float(np.mean([t.con_l for t in terms])),
                     "sigma_c": float(np.mean([t.sigma_c for t in terms])),
                     "mu_s": float(np.mean([t.mu_s for t in terms])),
                     "uiqm": float(np.mean([image_metrics.uiqm(imgs[k]) for imgs in per_image])),
                     "delta_e": float(chart.chart_delta_e(
                         ca.rgb, chart.sample_patches(chart_stages[k], cu)).mean())})
    return rows


def _figure_lsui(rows: list[dict], path: Path) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    cols = ["raw", "gray-world", "clahe", "ours", "reference"]
    fig, axes = plt.subplots(len(rows), len(cols), figsize=(2.2 * len(cols), 1.75 * len(rows)))
    for i, row in enumerate(rows):
        for j, k in enumerate(cols):
            ax = axes[i, j]
            ax.imshow(row["images"][k])
            ax.set_xticks([]), ax.set_yticks([])
            ax.set_xlabel(f"UCIQE {row['uciqe'][k]:.1f}  UIQM {row['uiqm'][k]:.2f}", fontsize=6.5)
            if i == 0:
                ax.set_title(k, fontsize=9)
        axes[i, 0].set_ylabel(f"LSUI {row['image']}", fontsize=8)
    fig.tight_layout(pad=0.3)
    fig.savefig(path, dpi=110, pil_kwargs={"quality": 85})
    plt.close(fig)


def _figure_chart(ct: dict, path: Path) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    panels = [("in air", ct["air"], ct["air_chart"], None)] + [
        (k, v, ct["under_chart"], ct["delta_e"][k].mean()) for k, v in ct["images"].items()]
    fig, axes = plt.subplots(1, len(panels), figsize=(2.6 * len(panels), 1.9))
    for ax, (title, img, c, de) in zip(axes, panels):
        ax.imshow(img)
        xy = c.centres_px.reshape(-1, 2)
        ax.plot(xy[:, 0], xy[:, 1], "+", color="white", ms=3, mew=0.6)
        ax.set_xticks([]), ax.set_yticks([])
        ax.set_title(title if de is None else f"{title}: mean ΔE00 {de:.1f}", fontsize=8)
    fig.tight_layout(pad=0.3)
    fig.savefig(path, dpi=110, pil_kwargs={"quality": 85})
    plt.close(fig)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m mvp_gnc.analysis.colour_study", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--data", type=Path, default=DEFAULT_DATA,
                   help="the shared images folder (lsui_paired/, colorchart/)")
    p.add_argument("--figures", type=Path, default=None, help="write the figures into this folder")
    p.add_argument("--stages", action="store_true",
                   help="also print the metrics after each stage of the method")
    args = p.parse_args(argv)

    rows = lsui_table(args.data)
    cols = ["raw", "gray-world", "clahe", "ours", "reference"]
    for metric in ("uciqe", "uiqm"):
        print(f"\n{metric.upper()} (higher is better) on ../shared/data/images/lsui_paired")
        print("| image | " + " | ".join(cols) + " |")
        print("|---" * (len(cols) + 1) + "|")
        for r in rows:
            print(f"| {r['image']} | " + " | ".join(f"{r[metric][k]:.3f}" for k in cols) + " |")
        print("| mean | " + " | ".join(f"{np.mean([r[metric][k] for r in rows]):.3f}" for k in cols) + " |")

    ct = chart_table(args.data)
    print("\nCIEDE2000, underwater chart patches vs the same patches in air (24 patches)")
    print("| image | mean ΔE00 | max ΔE00 |")
    print("|---|---|---|")
    for k, de in ct["delta_e"].items():
        print(f"| {k} | {de.mean():.2f} | {de.max():.2f} |")

    s = speed(ct["images"]["raw"])
    print(f"\nSpeed on the {s['megapixels']:.2f} MP chart image (best of 3, same run): "
          f"ours (C++/OpenCV) {s['ours_mp_s']:.2f} MP/s ({s['ours_s'] * 1e3:.0f} ms), "
          f"numpy/scipy {s['numpy_mp_s']:.3f} MP/s ({s['numpy_s'] * 1e3:.0f} ms), "
          f"{s['ours_mp_s'] / s['numpy_mp_s']:.1f}x; 8-bit outputs differ by at most "
          f"{s['max_diff']} levels, {s['mean_diff']:.3f} on average")

    if args.stages:
        print("\nAfter each stage: mean UCIQE (its terms: lightness contrast con_l, chroma spread "
              "sigma_c, saturation mu_s) and UIQM over the 4 LSUI images, mean ΔE00 on the chart")
        print("| stage | UCIQE | con_l | sigma_c | mu_s | UIQM | chart ΔE00 |")
        print("|---|---|---|---|---|---|---|")
        for r in stage_table(args.data):
            print(f"| {r['stage']} | {r['uciqe']:.3f} | {r['con_l']:.1f} | {r['sigma_c']:.2f} | "
                  f"{r['mu_s']:.3f} | {r['uiqm']:.3f} | {r['delta_e']:.2f} |")

    if args.figures:
        args.figures.mkdir(parents=True, exist_ok=True)
        _figure_lsui(rows, args.figures / "colour_lsui.jpg")
        _figure_chart(ct, args.figures / "colour_chart.jpg")
        print(f"\nfigures: {args.figures / 'colour_lsui.jpg'}, {args.figures / 'colour_chart.jpg'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
