"""scenery's conformance suite: exact vectors, their oracles, and the runner."""
