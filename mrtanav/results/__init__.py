"""Results: typed records of the results files, targets, tables and the generated documents.

Layer: above ``train`` and ``eval``, below ``sweep``, ``deploy``, ``integrations`` and the CLI.

* :mod:`~mrtanav.results.records`: ``results.json``, ``summary.json``, ``family.json``, validated;
* :mod:`~mrtanav.results.targets`: :class:`Target` (one ``meets``), the paper's level and every
  target set of the project, the met/missed verdict;
* :mod:`~mrtanav.results.markdown`: the table formatter, the cells and the marked-block splicer;
* one module per generated document or results tool (``shipped``, ``any_n``, ``worlds``,
  ``recipe``, ``solved``, ``shipping``, ``ship_run``, ``sensitivity``, ``reproduce``, ...), each
  the body of a thin ``tools/*.py`` entry point.
"""

from mrtanav.results.markdown import MarkerError, marker, splice, table
from mrtanav.results.records import ComparisonSummary, EvalResult, FamilyTable, PooledRow, RecordError, ShippedSummary
from mrtanav.results.targets import ACCEPTANCE_TARGETS, PAPER_LEVEL, SWEEP_TARGETS, Target, meets_all, verdict

__all__ = ["ACCEPTANCE_TARGETS", "PAPER_LEVEL", "SWEEP_TARGETS", "ComparisonSummary", "EvalResult", "FamilyTable",
           "MarkerError", "PooledRow", "RecordError", "ShippedSummary", "Target", "marker", "meets_all", "splice",
           "table", "verdict"]
