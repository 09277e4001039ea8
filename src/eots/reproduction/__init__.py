"""The paper end to end: which scenarios and controllers run (``plan``), the paper's
numbers (``paper``), the run matrix (``runner``), verdicts per claim (``verdicts``) and
the metrics files (``collect``). The report is written by ``eots.report.build``."""
