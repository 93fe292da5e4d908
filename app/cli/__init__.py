"""The ``prefteach`` console script: argument parsing, one module per command, JSON output."""
