"""The reference (or a mutant of it) behind the answer protocol: python -m conformance.clients.python."""
