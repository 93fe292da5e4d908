"""The paper's Results computed from the participants in a study database.

:func:`analyse_study` reads the database read-only (:mod:`~app.domain.analysis.source`), decides
who is in which part (:mod:`~app.domain.analysis.cohort`) and computes experiment 1's and 2's
measures; :meth:`Analysis.to_dict` is the ``prefteach analyze --json`` document (a contract: keys
are only ever added).

Example:
    >>> import os, tempfile
    >>> from app.domain.store import Store
    >>> with tempfile.TemporaryDirectory() as folder:
    ...     path = os.path.join(folder, "study.sqlite")
    ...     Store.open(path).close()
    ...     analyse_study(path)
    Traceback (most recent call last):
    ...
    app.domain.analysis.exceptions.EmptyStudyError: study database '...' has no study participants ...
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from typing import Any

from app.domain.analysis.cohort import Cohort, select_cohort
from app.domain.analysis.exceptions import EmptyStudyError
from app.domain.analysis.experiment1 import Experiment1, analyse_experiment1
from app.domain.analysis.experiment2 import Experiment2, analyse_experiment2
from app.domain.analysis.pushes import Pushes, analyse_pushes
from app.domain.analysis.questions import Questions, analyse_questions
from app.domain.analysis.source import StudyData, load_study
from app.provenance import provenance


@dataclass(frozen=True)
class Analysis:
    """One database's analysis: who took part, and both experiments' results.

    Example:
        >>> from app.domain.analysis.source import Participant
        >>> data = StudyData.empty(participants=(Participant("A", 0, "study", "e1-tlx", "scenario-1"),))
        >>> doc = analyse(data).to_dict()
        >>> doc["participants"]["total"], doc["experiment1"]["n"], len(doc["participants"]["excluded"])
        (1, 0, 2)
    """

    data: StudyData
    cohort: Cohort
    experiment1: Experiment1
    experiment2: Experiment2
    questions: Questions
    pushes: Pushes

    def to_dict(self) -> dict[str, Any]:
        """The JSON document: only JSON types, no NaN (``json.dumps(..., allow_nan=False)`` holds)."""
        study = [p for p in self.data.participants if p.mode == "study"]
        doc = {
            **provenance(),  # the prefteach that analysed; the database's own record is under "database"
            "database": {
                "path": self.data.path,
                "schema_version": self.data.schema_version,
                "meta": dict(self.data.meta),
            },
            "participants": {
                "total": len(self.data.participants),
                "study": len(study),
                "free_play": len(self.data.participants) - len(study),
                "experiment1": list(self.cohort.experiment1),
                "experiment2": list(self.cohort.experiment2),
                "excluded": [e.to_dict() for e in self.cohort.excluded],
                "forced_steps": [{"participant": p, "step": s} for p, s in self.data.forced],
            },
            "experiment1": self.experiment1.to_dict(),
            "experiment2": self.experiment2.to_dict(),
            "questions": self.questions.to_dict(),  # comparison questions, free play included
            "pushes": self.pushes.to_dict(),  # pushes while the arm moved, free play included
        }
        json.dumps(doc, allow_nan=False)  # a NaN here is a bug: fail now, not in the reader's parser
        return doc


def analyse(data: StudyData) -> Analysis:
    """The analysis of already loaded study data (raises :class:`EmptyStudyError` without study participants)."""
    if not any(p.mode == "study" for p in data.participants):
        raise EmptyStudyError(data.path, len(data.participants))
    cohort = select_cohort(data.participants)
    return Analysis(
        data,
        cohort,
        analyse_experiment1(data, cohort.experiment1),
        analyse_experiment2(data, cohort.experiment2),
        analyse_questions(data.comparisons),
        analyse_pushes(data.pushes),
    )


def analyse_study(path: str) -> Analysis:
    """Read the study database at ``path`` (never writing it) and analyse it."""
    return analyse(load_study(path))
