"""Validation stage of turnout-wear: predicted against measured wear (the paper's Tables 4-6).

* :mod:`~turnout_wear.validation.metrics`: MAE, RMSE, R^2, ratio of maximum depths, wear range, wear
  rate per tonnage interval, and the comparison of two depth curves on a common lateral grid;
* :mod:`~turnout_wear.validation.align`: rigid robust alignment of a measured worn profile to the new
  profile on unworn reference regions, and the measured depth along the new profile's normal;
* :mod:`~turnout_wear.validation.validate`: :func:`validate` one section of a results file against a
  measured profile, :func:`report_markdown`;
* :mod:`~turnout_wear.validation.sections`: a run's metadata and results-entry labels
  (:func:`read_run_info`, what ``--section`` takes);
* :mod:`~turnout_wear.validation.examples`: the shipped SYNTHETIC example profile (:func:`example_path`).
"""

from turnout_wear.validation.align import (
    Alignment,
    align_profile,
    measured_wear,
    measured_wear_depth,
    normal_depth,
)
from turnout_wear.validation.examples import example_path
from turnout_wear.validation.metrics import compare_depths, depth_ratio, mae, r2, rmse, wear_range, wear_rates
from turnout_wear.validation.sections import RunInfo, SectionEntry, read_run_info
from turnout_wear.validation.validate import (
    ValidationReport,
    load_section,
    measured_wear_rates,
    report_markdown,
    validate,
)

__all__ = [
    "Alignment",
    "RunInfo",
    "SectionEntry",
    "ValidationReport",
    "align_profile",
    "compare_depths",
    "depth_ratio",
    "example_path",
    "load_section",
    "mae",
    "measured_wear",
    "measured_wear_depth",
    "measured_wear_rates",
    "normal_depth",
    "r2",
    "read_run_info",
    "report_markdown",
    "rmse",
    "validate",
    "wear_range",
    "wear_rates",
]
