"""The study's analysis: the paper's Results from the participants in a study database.

``prefteach analyze --db DB --out DIR`` runs it: :func:`~app.domain.analysis.study.analyse_study`
reads the database read-only and computes every statistic; :mod:`~app.domain.analysis.tables`,
:mod:`~app.domain.analysis.figures` and :mod:`~app.domain.analysis.report` write the tidy CSV
tables, the PNG figures and ``report.md``; :func:`~app.domain.analysis.output.write_analysis`
writes all three.
"""
