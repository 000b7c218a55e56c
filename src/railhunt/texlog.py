"""Checks of a LaTeX log: what makes a built article wrong although LaTeX produced a PDF.

LaTeX in nonstop mode turns a missing label, citation or an oversized float into a warning and writes a PDF
with "??" or a float running off the page. :func:`problems` lists them; ``python -m railhunt.texlog ms.log``
prints them and exits 1 if there are any (the ``paper`` rule and CI use it).
"""

from __future__ import annotations

import re
import sys
from pathlib import Path

#: TeX breaks log lines at this many characters (max_print_line); a line of exactly this length continues
MAX_PRINT_LINE = 79

_CHECKS = (
    (re.compile(r"^! (.*)"), "LaTeX error: {0}"),
    (re.compile(r"LaTeX Warning: Reference `([^']*)' on page \S+ undefined"), "undefined reference {0}"),
    (re.compile(r"(?:LaTeX|Package natbib) Warning: Citation `([^']*)' on page \S+ undefined"),
     "undefined citation {0}"),
    (re.compile(r"LaTeX Warning: Float too large for page by ([0-9.]+pt)"), "float too large for the page by {0}"),
    (re.compile(r"LaTeX Warning: There were undefined references"), "undefined references"),
)
_OVERFULL = re.compile(r"^Overfull \\hbox \(([0-9.]+)pt too wide\) (.*)")


def unwrap(text: str) -> list[str]:
    """Log lines with TeX's hard line breaks at :data:`MAX_PRINT_LINE` characters joined again."""
    out, cur = [], ""
    for line in text.splitlines():
        cur += line
        if len(line) != MAX_PRINT_LINE:
            out.append(cur)
            cur = ""
    if cur:
        out.append(cur)
    return out


def problems(text: str, overfull_pt: float = 3.0) -> list[str]:
    """Every LaTeX error, undefined reference or citation, oversized float, and overfull box wider than
    ``overfull_pt`` (a table or figure running into the margin) in a log, in log order, each once."""
    found = []
    for line in unwrap(text):
        for rx, msg in _CHECKS:
            m = rx.search(line)
            if m:
                found.append(msg.format(*m.groups()))
        m = _OVERFULL.match(line)
        if m and float(m.group(1)) > overfull_pt:
            found.append(f"overfull box, {m.group(1)}pt too wide, {m.group(2)}")
    return list(dict.fromkeys(found))


def main(argv=None) -> int:
    args = sys.argv[1:] if argv is None else argv
    if len(args) != 1:
        print("usage: python -m railhunt.texlog <file.log>", file=sys.stderr)
        return 2
    found = problems(Path(args[0]).read_text(errors="replace"))
    for p in found:
        print(f"{args[0]}: {p}", file=sys.stderr)
    if not found:
        print(f"{args[0]}: no undefined references, citations or macros, no overfull floats")
    return 1 if found else 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
