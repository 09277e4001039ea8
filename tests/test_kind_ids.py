"""Kind ids in one place (issue 20): the built-in controller ids appear as string literals
only in the kinds' own modules, their presets and the paper reproduction's plan; every
other module asks the registry."""

from __future__ import annotations

import re
from pathlib import Path

import eots
from eots.catalog import BUILTIN_CONTROLLER_IDS

SRC = Path(eots.__file__).parent
#: file (relative to src/eots) -> why it may name a built-in id
ALLOWED = {
    "control/builtin.py": "the built-ins' registrations",
    "control/builtin_facts.py": "the built-ins' colours and C generator titles",
    "config/controllers.py": "the built-in gains models (their kind literals)",
    "codegen/templates.py": "the built-in laws' C template (branches per law)",
    "catalog.py": "the fast `eots list` copy of the built-in ids (checked against the "
                  "registry by tests/test_hardening_cli.py)",
    "control/rate_loop_kind.py": "the rate-loop kind's registration and search space",
}
ALLOWED_FOLDERS = ("presets/", "reproduction/")
IDS = "|".join(map(re.escape, BUILTIN_CONTROLLER_IDS))
LITERAL = re.compile(rf"""["']({IDS})["']""")


def test_builtin_ids_appear_only_where_allowed() -> None:
    offenders = []
    for path in sorted(SRC.rglob("*.py")):
        name = path.relative_to(SRC).as_posix()
        if name in ALLOWED or name.startswith(ALLOWED_FOLDERS):
            continue
        for number, line in enumerate(path.read_text().splitlines(), 1):
            if LITERAL.search(line):
                offenders.append(f"{name}:{number}: {line.strip()}")
    assert not offenders, "kind ids outside the allowed files:\n" + "\n".join(offenders)


def test_the_allow_list_is_needed() -> None:
    """Every allowed file still names an id (else it should leave the list)."""
    unused = [name for name in ALLOWED if not LITERAL.search((SRC / name).read_text())]
    assert not unused
