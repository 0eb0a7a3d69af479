"""Write docs/case_keys.md: every case key with its type, default, unit and range.

    python tools/write_case_keys.py

The page is ``ispher check --schema`` in a code block; ``tests/test_case.py`` fails when it is
out of date, so run this after changing ``ispher/case/schema.py``.
"""
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PAGE = ROOT / "docs" / "case_keys.md"
HEAD = """# Case keys

Every key of a case file, with its type, default, unit and allowed range: the output of
`ispher check --schema`, written by `python tools/write_case_keys.py` (a test fails when this
page falls behind `ispher/case/schema.py`). Any key can be overridden on the command line with
`--set dotted.key=value`, varied by `ispher sweep --vary`, and is recorded in the run's resolved
`case.yaml`. Why the discretisation defaults are what they are: `docs/method.md`.

```text
"""


def page() -> str:
    import sys

    sys.path.insert(0, str(ROOT))
    from ispher.case import describe_schema

    return HEAD + describe_schema() + "```\n"


if __name__ == "__main__":
    PAGE.write_text(page())
    print(f"wrote {PAGE.relative_to(ROOT)}")
