"""The reference behind the answer protocol: python -m conformance.clients.python (a mutant of it: python -m conformance.variants.client)."""
