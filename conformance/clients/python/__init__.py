"""The reference behind the answer protocol: python -m conformance.clients.python (a variant of it: python -m conformance.variants.client)."""
