"""plane/beam (spec/09, "Bulk cases"): groups of 2^16 serials sharing a plane drawn from the
group's own Philox stream, with binary32 quads exactly on it; and Embree through trimesh graded
on it (bench/peer_kernels.py), whose failures are trimesh's drop of near-parallel rays."""
import random
from fractions import Fraction

import numpy as np
import pytest

from conformance.bulk import api, draws, grade, philox
from conformance.generator import counter, fresh
from conformance.generator.plane import beam_frame

GROUP = 1 << counter.GROUP_BITS
EDGE = 3 * GROUP                                 # a group boundary: serials EDGE - 40 ... EDGE + 39


def test_a_group_word_is_its_block_and_the_array_one_is_the_scalar_one():
    rand = random.Random("scenery/tests/group-stream")
    seeds = [0, 5, 2 ** 32 + 9, 2 ** 64 - 1]
    serials = np.array([1, 2, GROUP - 1, GROUP, GROUP + 1, EDGE, 2 ** 40 + 3, 2 ** 63 - 1]
                       + [rand.randrange(1, 2 ** 63) for _ in range(30)], dtype=np.int64)
    for seed in seeds:
        bits = philox.ArrayBits(seed, serials)
        for i in (0, 3, 4, 9):
            array = bits.group_word(i)
            for k, serial in enumerate(serials.tolist()):
                one = counter.Bits(seed, serial)
                g = serial >> counter.GROUP_BITS
                block = counter.block(*counter.case_key(seed), g & counter.MASK, g >> 32, i // 4,
                                      counter.GROUP_STREAM)
                assert one.group_word(i) == int(array[k]) == block[i % 4], (seed, serial, i)
                assert one.shared().word(i) == one.group_word(i)


def test_a_group_shares_its_words_and_its_stream_is_no_cases():
    bits = philox.ArrayBits(42, np.arange(EDGE - 40, EDGE + 40))
    below, above = bits.group_word(0)[:40], bits.group_word(0)[40:]
    assert len(set(below.tolist())) == 1 and len(set(above.tolist())) == 1
    assert below[0] != above[0]
    own = {int(w) for i in range(12) for w in bits.word(i)}
    assert not own & {int(w) for i in range(12) for w in bits.group_word(i)}


def _beam(count=80, start=EDGE - 40, precision="binary32", seed=42):
    return api.draw("plane/beam", count, seed=seed, precision=precision, start=start)


def test_a_group_is_one_plane_and_its_frame_is_exact():
    columns = _beam()
    I = columns.inputs
    planes = np.column_stack([I["normal0"], I["normal1"], I["normal2"], I["distance"]])
    assert (planes[:40] == planes[0]).all() and (planes[40:] == planes[40]).all()
    assert (planes[0] != planes[40]).any()
    for N0, N1, N2, d in (planes[0], planes[40]):
        N = (N0, N1, N2)
        Q, a, b = beam_frame(N, d)
        exact = [Fraction(x) for x in N]
        assert sum(Fraction(q) * n for q, n in zip(Q, exact)) + Fraction(d) == 0
        for v in (a, b):
            assert sum(Fraction(x) * n for x, n in zip(v, exact)) == 0 and any(v)
        assert sum(Fraction(x) * Fraction(y) for x, y in zip(a, b)) == 0


@pytest.mark.parametrize("precision", ["binary32", "binary64"])
def test_across_a_group_boundary_the_fast_draw_is_the_exact_generator(precision):
    """tests/test_bulk_identity.py checks serials 1 ... 2,000, one group: here two."""
    from test_bulk_identity import identical
    identical(_beam(precision=precision),
              draws.exact_columns("plane/beam", 42, np.arange(EDGE - 40, EDGE + 40), precision))


def test_every_ray_crosses_its_plane_well_inside_the_kernels_quad():
    """The crossing of each ray's line (ahead or behind) lies inside the quad the Embree
    kernel builds for its plane, at most half way to its edge: the quad's extent never
    decides a case; and a case's answer is the same cast alone or beside other rays."""
    from bench import peer_kernels
    columns = _beam(4000, start=GROUP - 2000)
    I = columns.inputs
    vector = lambda name: np.stack([I[f"{name}{i}"] for i in range(3)], axis=1)
    P, D, N = vector("origin"), vector("direction"), vector("normal")
    for rows in (np.arange(2000), np.arange(2000, 4000)):
        n, d = N[rows[0]], I["distance"][rows[0]]
        corners = peer_kernels.beam_quad(n, d)
        Q, a, b = (np.array(v) for v in beam_frame(n, d))
        t = -(P[rows] @ n + d) / (D[rows] @ n)
        X = P[rows] + D[rows] * t[:, None]
        for v, edge in ((a, corners[1] - corners[0]), (b, corners[3] - corners[0])):
            half = (edge @ v) / (v @ v) / 2
            assert np.abs((X - Q) @ v / (v @ v)).max() <= half / 2


def test_the_fast_path_settles_most_beam_cases():
    """The plane's fast path settles the beam's cases but for the nearly parallel ones whose
    interval its bounds on the unit direction cannot round (binary32), a few per cent."""
    for precision, least in (("binary32", 0.9), ("binary64", 0.99)):
        inputs, _ = draws.drawn("plane/beam", 42, np.arange(GROUP - 3000, GROUP + 3000), precision)
        from conformance.bulk import fast_plane
        assert fast_plane.of_inputs(inputs, precision).settled.mean() >= least, precision


def test_embree_through_trimesh_fails_only_where_trimesh_drops_a_near_parallel_ray():
    """Graded on two groups of plane/beam at binary32, Embree through trimesh answers every
    case right but where |d-hat.n-hat| <= 1e-5: trimesh's intersections.planes_lines drops
    those crossings (trimesh_oracle.PARALLEL), a miss where the exact answer is a hit."""
    pytest.importorskip("embreex")
    from bench import peer_kernels
    from conformance.oracles.trimesh_oracle import PARALLEL
    columns = _beam(6000, start=GROUP - 3000)
    answers = peer_kernels.embree_plane(columns.inputs)
    status, _ = grade.graded(columns, grade.answer_arrays(columns, answers))
    I = columns.inputs
    D = np.stack([I[f"direction{i}"] for i in range(3)], axis=1)
    N = np.stack([I[f"normal{i}"] for i in range(3)], axis=1)
    cosine = np.abs(np.einsum("ij,ij->i", D, N)) / np.linalg.norm(D, axis=1) / np.linalg.norm(N, axis=1)
    failed = status == grade.FAILED
    assert failed.sum() >= 30, failed.sum()
    assert (cosine[failed] <= PARALLEL * (1 + 1e-6)).all()
    assert (answers["count"][failed] == 0).all() and (columns.expected["count"][failed] == 1).all()
    assert (status[cosine > PARALLEL * (1 + 1e-6)] != grade.FAILED).all()
    assert (answers["count"] == 1).sum() > 3000           # the hits are graded too


def test_a_cases_embree_answer_is_the_same_alone_and_beside_other_rays():
    """The quad is the plane's alone: each case's answer is the same cast in one call with
    7,000 others across a group boundary, in slices, and alone (the soak's chunks cut groups,
    and a kept failure's command grades its case by itself)."""
    pytest.importorskip("embreex")
    from bench import peer_kernels
    columns = _beam(7000, start=GROUP - 3500)
    whole = peer_kernels.embree_plane(columns.inputs)
    for rows in (slice(3490, 3510), slice(0, 1), slice(3500, 3501), slice(6999, 7000)):
        part = peer_kernels.embree_plane({k: v[rows] for k, v in columns.inputs.items()})
        for name in ("count", "value0"):
            assert part[name].tobytes() == whole[name][rows].tobytes(), (rows, name)


def test_a_beam_case_is_no_fresh_family():
    assert "plane/beam" in fresh.BULK and "plane/beam" not in fresh.FRESH
    with pytest.raises(fresh.FreshError, match="bulk cases only"):
        fresh.parse_id("plane/beam/s1-2")
    assert fresh.parse_id("plane/beam/p1-2")[0] is fresh.BULK["plane/beam"]
