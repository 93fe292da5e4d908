"""The study domain: the protocol, the teaching session, the SQLite store and the CSV export.

Pure of any web framework (no viser import: an import-linter contract checks it). The web layer
and the headless tools drive a study only through :class:`app.domain.session.TeachingSession`.
"""
