"""``python -m eots``: the ``eots`` command (:mod:`eots.cli.main`)."""

from eots.cli.main import app

app(prog_name="eots")
