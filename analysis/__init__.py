"""Offline analysis tools of mvp-gnc (``mvp_gnc.analysis``); each tool is its own submodule.

- ``mvp_gnc.analysis.logs``: log readers (the project's own CSV/Parquet logs, ``rostopic echo -p``
  CSV) with a mapping YAML, alignment onto one time base, gap reports.
"""
