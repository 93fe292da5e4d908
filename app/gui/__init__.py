"""viser GUI panels of the teaching app: layout only; :mod:`app.participant` wires their callbacks."""
