"""Frequency response of the nonlinear loop by sine-stream simulation (docs/frequency.md).

``frequency_response`` measures, ``analytic`` gives the closed forms the tests compare
with, ``plot`` draws Bode plots.
"""

from eots.analysis.freqresp.excitation import DEFAULT_RULE, FrequencyResponseError, SettleRule
from eots.analysis.freqresp.point import Point
from eots.analysis.freqresp.sweep import FrequencyResponse, frequency_response, log_frequencies

__all__ = [
    "DEFAULT_RULE",
    "FrequencyResponse",
    "FrequencyResponseError",
    "Point",
    "SettleRule",
    "frequency_response",
    "log_frequencies",
]
