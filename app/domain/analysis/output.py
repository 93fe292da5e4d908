"""Everything ``prefteach analyze`` writes into its output folder, in one call.

``report.md``, the PNG figures (:mod:`~app.domain.analysis.figures`), the tidy CSV tables
(:mod:`~app.domain.analysis.tables`) and ``analysis.json`` (the ``--json`` document).

Example:
    >>> import os, tempfile
    >>> from app.domain.analysis.study import analyse
    >>> from app.domain.analysis.source import Participant, StudyData
    >>> analysis = analyse(StudyData.empty(participants=(Participant("A", 0, "study", "done", "scenario-1"),)))
    >>> with tempfile.TemporaryDirectory() as out:
    ...     written = write_analysis(analysis, os.path.join(out, "analysis"))
    ...     os.path.basename(written.report), len(written.figures) >= 5, os.path.isfile(written.json)
    ('report.md', True, True)
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass

from app.domain.analysis.figures import draw_figures
from app.domain.analysis.report import report_markdown
from app.domain.analysis.study import Analysis
from app.domain.analysis.tables import write_tables


@dataclass(frozen=True)
class Written:
    """The paths one :func:`write_analysis` call wrote.

    Example:
        >>> Written("out/report.md", ("out/tlx.png",), ("out/summary.csv",), "out/analysis.json").report
        'out/report.md'
    """

    report: str
    figures: tuple[str, ...]
    tables: tuple[str, ...]
    json: str


def write_analysis(analysis: Analysis, out_dir: str) -> Written:
    """Write the report, figures, tables and JSON into ``out_dir`` (created if needed)."""
    os.makedirs(out_dir, exist_ok=True)
    figures = tuple(draw_figures(analysis, out_dir))
    tables = tuple(write_tables(analysis, out_dir))
    report = os.path.join(out_dir, "report.md")
    with open(report, "w", encoding="utf-8") as fh:
        fh.write(report_markdown(analysis, figures))
    doc = os.path.join(out_dir, "analysis.json")
    with open(doc, "w", encoding="utf-8") as fh:
        json.dump(analysis.to_dict(), fh, indent=1, allow_nan=False)
        fh.write("\n")
    return Written(report, figures, tables, doc)
