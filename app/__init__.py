"""prefteach's application layer: teaching session, study store, viser server, CLI, headless client."""
