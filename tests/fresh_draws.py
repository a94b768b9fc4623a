"""Fresh draws of families and the exact generator's record of each, made once per process
for every test file that asks (the fast paths' tests compare against them)."""
import functools

from conformance.generator import fresh


@functools.cache
def fresh_draws(families, seed, count):
    """{family: (inputs, cases)}: serials 1 ... `count` of each of `families` (a tuple) at
    `seed`, each draw's inputs and its record."""
    out = {}
    for family in families:
        record = fresh.FRESH[family]
        serials = range(1, count + 1)
        out[family] = ([fresh.spec(record, seed, s).inputs for s in serials],
                       [fresh.case_object(record, seed, s) for s in serials])
    return out
