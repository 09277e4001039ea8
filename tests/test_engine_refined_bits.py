"""The refined ideal loop (docs/numerics.md "NFTSM ideal: refinement at e2 = 0") gives the
bits it gave before its stages became one loop (docs/numerics.md "Compile time").

Values of main at c68be5e (the ideal step as ``_start`` + ``_advance`` and a separate
``_refined_step``): 2 s of sim-sine with the docs/model.md §3 starting gains, h = 1e-4 s,
at the logged rows of tests/test_refinement.py, exactly (hex floats), and the number of
refined steps.
"""

from __future__ import annotations

import pytest
from test_refinement import ROWS, sim_sine

from eots import simulate

BEFORE = {
    # a few steps refined, 4 substeps each
    ("3e-9 rad/s", 4): (486, {
        "angle": ["0x0.0p+0", "0x1.02eb6e949e1ecp-7", "0x1.cdf5509f96cfep-7",
                  "0x1.1d80460fdeaefp-6", "0x1.1d9612b3bd7cfp-6", "0x1.1da16526690e2p-6",
                  "0x1.100b9d16e8fd0p-6", "0x1.61e8805715ba6p-8", "-0x1.4fef40e5b3436p-7"],
        "rate": ["0x0.0p+0", "0x1.e03db0a9985b6p-6", "0x1.3cd21517bf724p-6",
                 "0x1.b1741620f1bedp-11", "0x1.efbca1a3ca91bp-13", "0x1.84f553f14466bp-12",
                 "-0x1.4c8d57525d8c6p-7", "-0x1.00506080a07adp-5", "-0x1.b411ceae77556p-6"],
        "voltage": ["0x1.cd04de3e5185cp+2", "0x1.9521150665ca6p+2", "0x1.8f8ccdd2d5de5p+2",
                    "0x1.87a2916b986e1p+2", "0x1.89383f3a072f3p+2", "0x1.8ba03c97b7bffp+2",
                    "-0x1.4fd917e0034e2p+2", "-0x1.5a4073cced916p+2",
                    "-0x1.53d61871624fcp+2"],
    }),
    # most steps refined, 3 substeps each
    ("1e-2 rad/s", 3): (19963, {
        "angle": ["0x0.0p+0", "0x1.02eb6e937ddb5p-7", "0x1.cdf5509f1bcbap-7",
                  "0x1.1d80460ffe7a8p-6", "0x1.1d979e82ff16ep-6", "0x1.1dadb7de6ac93p-6",
                  "0x1.100ba24392973p-6", "0x1.61e8805b7cf74p-8", "-0x1.4fef40e5f5c76p-7"],
        "rate": ["0x0.0p+0", "0x1.e03db0adf2b49p-6", "0x1.3cd2151a293b9p-6",
                 "0x1.b174265dc0994p-11", "0x1.ba6ad9355e4eep-12", "0x1.f1965a1f99e2bp-12",
                 "-0x1.4c8e3c98c09f5p-7", "-0x1.005060856b902p-5", "-0x1.b411ceb79c1cfp-6"],
        "voltage": ["0x1.cd04de3e5185cp+2", "0x1.9521150658bd3p+2", "0x1.8f8ccdc344288p+2",
                    "0x1.87a291159f610p+2", "0x1.8e651c03c65c8p+2", "0x1.884fea5ec104bp+2",
                    "-0x1.4fef96732500fp+2", "-0x1.5a4073d3a42bap+2",
                    "-0x1.53d6170cd70d1p+2"],
    }),
}


@pytest.mark.parametrize(("below", "substeps"), sorted(BEFORE))
def test_refined_run_keeps_its_bits(below: str, substeps: int) -> None:
    scenario = sim_sine(2.0, 1e-4, {"rate_error_below": below, "substeps": substeps})
    count, values = BEFORE[below, substeps]
    result = simulate(scenario)
    for name, expected in values.items():
        assert [float(getattr(result, name)[i]).hex() for i in ROWS] == expected, name
    assert result.meta["refined_steps"] == count
