"""viser GUI panels of the teaching app: layout only; :mod:`app.web.tab` wires their callbacks."""
