"""Offline analysis tools of mvp-gnc (``mvp_gnc.analysis``, after a dive or over many simulated
runs); each tool is its own submodule, imported on use (none is imported here but the colour and
mosaic entry points, so that ``import mvp_gnc`` pulls neither matplotlib nor pandas).

nav_drift        dead-reckoning drift of the EKF without position fixes, over IMU/DVL presets and
                 seeds (CLI ``mvp-gnc nav-drift``)
nav_consistency  NEES/NIS of the EKF over seeded Monte Carlo runs (CLI ``mvp-gnc nav-consistency``)
navigation_data  real acoustic fixes fused with the constant-velocity filter and compared with the
                 vendor's track (CLI ``mvp-gnc nav-fixes``)
metrics  step-response figures (rise, overshoot, settling, steady-state error, max thrust)
plots    matplotlib figures of a step response and of a mission (``mvp-gnc step`` / ``sim``)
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
