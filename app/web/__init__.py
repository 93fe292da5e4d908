"""The viser web layer: one tab per participant, translating clicks and drags into session calls
and the session's state into the scene and the panels. It holds no study state of its own."""
