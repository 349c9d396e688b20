"""Offline analysis tools of mvp-gnc (``mvp_gnc.analysis``, after a dive); each tool is its own
submodule.

logs     log readers (the project's own CSV/Parquet logs, ``rostopic echo -p`` CSV, ROS 1 / ROS 2 bags
         and MCAP through rosbags) with a mapping YAML, alignment onto one time base, gap reports
         (``mvp_gnc.analysis.logs``)
colour   underwater colour correction after Ancuti et al. (IEEE TIP 27(1), 2018): C++ on OpenCV,
         numpy arrays in and out (``mvp_gnc.analysis.colour``); CLI ``mvp-gnc color-correct``
mosaic   navigation-aided photomosaics (ORB + RANSAC, Ceres adjustment, OpenCV blending; numpy in
         and out) (``mvp_gnc.analysis.mosaic``); CLI ``mvp-gnc mosaic``; synthetic cases with known
         truth in ``mosaic_synthetic``
image_metrics   UCIQE, UIQM, CIEDE2000 and sRGB -> CIELAB (numpy)
chart    the 24-patch colour chart: patch location and colour differences

>>> from mvp_gnc import analysis
>>> out = analysis.correct_colour(image)          # doctest: +SKIP   (height, width, 3) uint8 RGB
"""

from .._core import HAVE_IMAGING

if HAVE_IMAGING:  # built with OpenCV (MVP_WITH_OPENCV)
    from .colour import ColourCorrectionSettings, correct_colour, read_image, write_image
    from .._core import imaging as _imaging
    if hasattr(_imaging, "build_mosaic"):  # and Ceres (the mosaics' adjustment)
        from .mosaic import MosaicSettings, build_mosaic
