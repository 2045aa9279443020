"""Resumable parameter studies: study files, cases with stable hashes, a results store."""

from dihw.study.cases import Case, expand_cases
from dihw.study.evaluators import EVALUATORS, Evaluator
from dihw.study.runner import StudyOutcome, run_study
from dihw.study.spec import Study, load_study
from dihw.study.store import CaseResult, ResultStore

__all__ = [
    "EVALUATORS",
    "Case",
    "CaseResult",
    "Evaluator",
    "ResultStore",
    "Study",
    "StudyOutcome",
    "expand_cases",
    "load_study",
    "run_study",
]
