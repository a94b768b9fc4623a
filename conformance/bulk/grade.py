"""Grading answer arrays against a Columns' outcome table, vectorized, and their report.

`statuses` gives what operations.batch_grade gives (suite.PASS, ACCEPTABLE or FAIL per case)
with numpy: every outcome row matched at once by its answer form's rule, then the best
rank matched per case.  `grade` gives the runner's Report (conformance/runner/report.py) on
the same cases and answers: the cases that pass or are acceptable are folded in by their
counts (the error as a multiple of the tolerance, the errors in ulps, the outcomes matched,
the flags that allowed them), computed on arrays to the bit what the runner computes one
answer at a time; each failure is graded by the runner itself (grading.grade on the case
the exact generator builds again from its id), so that its reason, tags, hints and the
command that runs it again are the runner's.  A `State` is mergeable: the states of
shards of a soak, merged, render as the one state of all their cases would.

Answers are a dict in operations.answer_columns' names (kind: the index in
operations.ANSWER_KINDS, then the form's columns: count, value0, value1 for hits; index,
t, normals, normal0..2 for a scene), each an array numpy can read: through DLPack without
a copy where it is offered (Dr.Jit, PyTorch, JAX on the CPU), else np.asarray (numpy
arrays, __array__, lists).  Tested: numpy arrays and Dr.Jit LLVM arrays.
"""
import copy
import math
from dataclasses import dataclass, field

import numpy as np

from .. import operations
from ..flags import FLAGS, UNCERTAIN
from ..operations import ANSWER_KINDS, NO_HIT, OPERATIONS, REFUSED
from ..precision import BY_NAME
from ..runner import diagnose, digits, problems, ulps
from ..runner.grading import grade as grade_one
from ..runner.report import Report
from ..suite import ACCEPTABLE, FAIL, PASS

FAILED, PASSED, ACCEPTED = 0, 1, 2
"""A case's status as a code (statuses' array), in the order of STATUS."""
STATUS = np.array([FAIL, PASS, ACCEPTABLE], dtype=object)

REFUSED_KIND = ANSWER_KINDS.index(REFUSED)
"""The `kind` of an answer that refuses the inputs ('ID error')."""
_UNCERTAIN_BITS = sum(1 << i for i, name in enumerate(FLAGS) if name in UNCERTAIN)
_FLAG_NAMES = list(FLAGS)


# -- the answer columns ----------------------------------------------------------

def answer_column_specs(operation):
    """The answer columns of `operation` (operations.Column: name, meaning, typecode)."""
    form = OPERATIONS[operation].layout.form
    return (operations.Column("kind", "the answer's kind: its index in ANSWER_KINDS", "q"),
            *form.answer)


def answer_arrays(columns, answers):
    """{name: 1-D numpy array} of `answers` for `columns`, each checked: present, one value per
    case, integers in an integer column and binary32 or binary64 numbers in a number column;
    a ValueError names the column that is not."""
    if not hasattr(answers, "keys"):
        raise ValueError(f"answers: expected a dict of answer columns, got {type(answers).__name__}")
    out = {}
    for column in answer_column_specs(columns.operation):
        if column.name not in answers:
            raise ValueError(f"answer column {column.name!r} is missing (a {columns.operation} "
                             f"answer has {', '.join(c.name for c in answer_column_specs(columns.operation))})")
        array = answer_array(answers[column.name], column.name)
        if array.ndim != 1 or len(array) != len(columns):
            raise ValueError(f"answer column {column.name!r} has shape {array.shape}, expected "
                             f"({len(columns)},): one value per case")
        if column.typecode == "q" and not np.issubdtype(array.dtype, np.integer):
            raise ValueError(f"answer column {column.name!r} has dtype {array.dtype}, expected "
                             f"integers ({column.meaning})")
        if column.typecode == "d" and array.dtype not in (np.float32, np.float64):
            raise ValueError(f"answer column {column.name!r} has dtype {array.dtype}, expected "
                             f"float32 or float64 ({column.meaning})")
        out[column.name] = array
    return out


def answer_array(value, name):
    """`value` as a numpy array: through DLPack where it offers it (no copy: a Dr.Jit, PyTorch
    or JAX array on the CPU), else np.asarray (__array__, the buffer protocol, a list)."""
    if hasattr(value, "__dlpack__") and not isinstance(value, np.ndarray):
        try:
            return np.from_dlpack(value)
        except (BufferError, RuntimeError, TypeError, ValueError):
            pass        # on a device numpy cannot read, or a dtype DLPack lacks: __array__ may copy
    try:
        return np.asarray(value)
    except Exception as exc:
        raise ValueError(f"answer column {name!r}: numpy cannot take it as an array ({exc})") from None


# -- matching -----------------------------------------------------------------

def _inside(x, lo, hi):
    return (lo <= x) & (x <= hi)        # NaN compares false: inside nothing


def is_unit(n0, n1, n2, room):
    """| |n| - 1 | <= room, as operations.is_unit (math.hypot): numpy's length, and math.hypot
    itself on the rows whose verdict its last bits could change."""
    with np.errstate(over="ignore", invalid="ignore"):
        length = np.sqrt(n0 * n0 + n1 * n1 + n2 * n2)
        off = np.abs(length - 1)
        ok = np.isfinite(length) & (off <= room)
        # numpy's length and math.hypot's differ by a few ulps of the length at most
        doubt = ~np.isfinite(length) | (np.abs(off - room) <= 8 * np.spacing(np.fmax(length, 1.0)))
    doubt &= np.isfinite(n0) & np.isfinite(n1) & np.isfinite(n2)
    for i in np.flatnonzero(doubt):
        h = math.hypot(float(n0[i]), float(n1[i]), float(n2[i]))
        ok[i] = math.isfinite(h) and abs(h - 1) <= room[i]
    return ok


def _hits_match(slots, o, a):
    count = a["count"]
    ok = count == o["count"]
    for i in range(slots):
        v = a[f"value{i}"]
        ok &= np.where(i < count, _inside(v, o[f"t_lo{i}"], o[f"t_hi{i}"]), v == NO_HIT)
    if slots == 2:      # two hits increasing; two equal t are one hit (decision 1)
        ok &= (count != 2) | (a["value0"] < a["value1"])
    return ok


def _scene_match(o, a):
    same = a["index"] == o["index"]
    t = _inside(a["t"], o["t_lo0"], o["t_hi0"])
    given = a["normals"] != 0
    normal = np.zeros(len(same), dtype=bool)
    need = same & (a["index"] != -1) & t & given & (o["normals"] != 0)
    if need.any():
        rows = np.flatnonzero(need)
        n = [a[f"normal{j}"][rows] for j in range(3)]
        inside = np.ones(len(rows), dtype=bool)
        for j in range(3):
            inside &= _inside(n[j], o[f"normal_lo{j}"][rows], o[f"normal_hi{j}"][rows])
        normal[rows] = inside & is_unit(*(x.astype(np.float64) for x in n), o["unit_room"][rows])
    return same & ((a["index"] == -1) | (t & (~given | normal)))


def hits_form(form):
    """Whether `form` is answered by hits (operations.HitsForm) — else the scene's — raising
    for a form with no bulk grading (a point's, a normal's)."""
    if isinstance(form, operations.HitsForm):
        return True
    if form is operations.SceneForm:
        return False
    raise ValueError(f"the {form.kind} form has no bulk grading")


def _form_match(form, o, a):
    return _hits_match(form.slots, o, a) if hits_form(form) else _scene_match(o, a)


def graded(columns, answers):
    """(status code per case: FAILED, PASSED or ACCEPTED; the index in the case's outcomes of
    the one matched, -1 for a failure) of `answers` (answer_arrays') — batch_grade's rule:
    the valid outcome matched passes, else another matched is acceptable, the first of them."""
    o, form = columns.outcomes, OPERATIONS[columns.operation].layout.form
    case, rank = o["case"], o["rank"]
    a = {name: column[case] for name, column in answers.items()}
    is_error = o["error"] != 0
    kind = a["kind"]
    matched = np.where(is_error, kind == REFUSED_KIND,
                       (kind == ANSWER_KINDS.index(form.kind)) & _form_match(form, o, a))
    n, none = len(columns), np.iinfo(np.int64).max
    first = np.full(n, none, dtype=np.int64)
    other = matched & (rank > 0)
    np.minimum.at(first, case[other], rank[other])      # the acceptable ones: few
    first[case[matched & (rank == 0)]] = 0
    status = np.where(first == 0, PASSED, np.where(first < none, ACCEPTED, FAILED)).astype(np.int8)
    return status, np.where(status == FAILED, -1, first)


def statuses(columns, answers):
    """The status (suite.PASS, ACCEPTABLE or FAIL) of each case of `columns` given `answers`
    (a dict of answer columns, module docstring): what operations.batch_grade gives."""
    status, _ = graded(columns, answer_arrays(columns, answers))
    return list(STATUS[status])


# -- measuring the answers that pass or are acceptable, on arrays --------------------
# Each is what conformance/runner/grading.py and ulps.py compute for one Verdict, in the
# same binary64 operations (IEEE arithmetic gives numpy's and Python's the same bits);
# where the scalar code takes another road (an error in ulps past TwoSum's exact
# difference, a length near the unit room) the rows go to the scalar code itself.

def _excess(x, exact, lo, hi):
    """grading.excess on arrays (an unbounded end is -inf or inf)."""
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        bound = np.where(x > exact, hi, lo)
        clip = (bound == lo) & (lo == 0) & (exact > 0) & np.isfinite(hi)
        bound = np.where(clip, exact + np.maximum(exact, hi - exact), bound)
        room = np.abs(bound - exact)
        out = np.where(room != 0, np.abs(x - exact) / np.where(room != 0, room, 1.0), np.inf)
    out = np.where((x == exact) | np.isinf(bound), 0.0, out)
    return np.where(np.isnan(x), np.inf, out)


def _ulp(exact, precision):
    """One ulp of `exact` rounded to `precision` (ulps.ulp_of), NaN where it has none."""
    p = BY_NAME[precision]
    a = np.abs(exact)
    with np.errstate(over="ignore", invalid="ignore"):
        if precision == "binary32":
            rounded = np.abs(exact.astype(np.float32).astype(np.float64))
            _, e = np.frexp(rounded)
            ulp = np.ldexp(1.0, np.maximum(e - 24, -149))
            ulp = np.where(rounded == 0, 2.0 ** -149, ulp)
        else:
            ulp = np.spacing(a)
    return np.where(a > p.max, np.nan, ulp)


def ulps_errors(x, exact, precision):
    """ulps.error on arrays: |x − exact| in ulps (NaN: exact past the precision's range);
    the rows that TwoSum cannot settle (an inexact difference) get ulps.error itself."""
    x = x.astype(np.float64)
    ulp = _ulp(exact, precision)
    with np.errstate(over="ignore", invalid="ignore"):
        if precision == "binary32":
            x = np.where(np.isfinite(x), x.astype(np.float32).astype(np.float64), x)
        difference = x - exact
        back = difference - x
        settled = ((x - (difference - back)) + (-exact - back) == 0) & np.isfinite(difference)
        quotient = np.abs(difference) / ulp
        settled &= np.isfinite(quotient) & (quotient >= 2.0 ** -1022)
    out = np.where(np.isfinite(x), np.where(x == exact, 0.0, quotient), np.inf)
    out = np.where(np.isnan(ulp), np.nan, out)
    redo = np.flatnonzero(~np.isnan(ulp) & np.isfinite(x) & (x != exact) & ~settled
                          | (np.abs(exact) == BY_NAME[precision].max))
    for i in redo:
        err = ulps.error(float(x[i]), float(exact[i]), precision)
        out[i] = np.nan if err is None else err
    return out


def _is_binary32(x):
    with np.errstate(over="ignore", invalid="ignore"):
        return np.isfinite(x) & (x.astype(np.float32).astype(np.float64) == x)


def binary32_numbers(x):
    """diagnose.binary32_number on arrays: a binary32 number, or the %.9g decimal of the
    nearest one read back.  Only a number within a few ulps of a 9-digit decimal M 10^k next
    to its nearest binary32 number can be the second (M, k within one of their estimates
    here): those go to the scalar test."""
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        nearest = x.astype(np.float32).astype(np.float64)
        out = np.isfinite(x) & (nearest == x)
        # first: within a 9-digit half-unit of the nearest binary32 number, at most 5e-9 of it
        rows = np.flatnonzero(~out & np.isfinite(nearest) & (nearest != 0)
                              & (np.abs(x - nearest) <= 5.1e-9 * np.abs(nearest)))
        nearest, xs = nearest[rows], x[rows]
        k0 = np.floor(np.log10(np.abs(nearest))) - 8
        room = 4 * np.spacing(np.abs(xs))
        maybe = np.zeros(len(rows), dtype=bool)
        for k in (k0 - 1, k0, k0 + 1):
            scale = 10.0 ** k
            m = np.rint(nearest / scale)
            for d in (-1.0, 0.0, 1.0):
                maybe |= np.abs(xs - (m + d) * scale) <= room
    for i in rows[maybe]:
        out[i] = diagnose.binary32_number(float(x[i]))
    return out


@dataclass
class _Measures:
    """Per case: the multiple of the tolerance against the valid outcome (NaN: not
    comparable), the error in ulps (NaN: none measured), the Binary32 diagnosis' telling
    (None: not telling) as two masks."""
    multiple: np.ndarray
    ulps: np.ndarray
    telling: np.ndarray
    binary32: np.ndarray


def _slots(columns, a, valid):
    """[(answered, exact, lo, hi, against valid, against the exact answer)] of each measured
    value's slot: the answered and exact values, the valid outcome's interval, and the masks
    of the cases where measured_values measures it against the valid outcome and against
    the exact answer."""
    o, e, form = columns.outcomes, columns.expected, OPERATIONS[columns.operation].layout.form
    answered = a["kind"] == ANSWER_KINDS.index(form.kind)
    own = answered & (o["error"][valid] == 0)
    out = []
    if hits_form(form):
        count, vcount, ecount = a["count"], o["count"][valid], e["count"]
        for i in range(form.slots):
            x = a[f"value{i}"].astype(np.float64)
            out.append((x, e[f"value{i}"], o[f"t_lo{i}"][valid], o[f"t_hi{i}"][valid],
                        own & (count == vcount) & (i < count) & (i < ecount),
                        answered & (count == ecount) & (i < count)))
        return out
    index, vindex, eindex = a["index"], o["index"][valid], e["index"]
    x = a["t"].astype(np.float64)
    against_valid = own & (index == vindex) & (vindex >= 0)
    has_exact = eindex >= 0
    out.append((x, e["t"], o["t_lo0"][valid], o["t_hi0"][valid], against_valid & has_exact,
                answered & (index == eindex) & has_exact))
    normals = against_valid & (a["normals"] != 0) & (o["normals"][valid] != 0) & has_exact
    for j in range(3):
        out.append((a[f"normal{j}"].astype(np.float64), e[f"normal{j}"], o[f"normal_lo{j}"][valid],
                    o[f"normal_hi{j}"][valid], normals, np.zeros(len(x), dtype=bool)))
    return out


def _measures(columns, a, valid, precision):
    n = len(columns)
    multiple = np.where(_comparable(columns, a, valid), 0.0, np.nan)
    errors = np.full(n, np.nan)
    telling, binary32 = np.zeros(n, dtype=bool), np.ones(n, dtype=bool)
    owed = columns.outcomes["error"][valid] == 0
    for x, exact, lo, hi, versus_valid, versus_exact in _slots(columns, a, valid):
        if versus_valid.any():
            multiple = np.where(versus_valid, np.fmax(multiple, _excess(x, exact, lo, hi)), multiple)
        if versus_exact.any():
            rows = np.flatnonzero(versus_exact & owed)     # ulps.measured: no error owed
            errors[rows] = np.fmax(errors[rows], ulps_errors(x[rows], exact[rows], precision))
            rows = np.flatnonzero(versus_exact)
            if precision == "binary64":
                tells = (np.isfinite(exact[rows]) & ~_is_binary32(exact[rows]) & (x[rows] == x[rows]))
                told = rows[tells]
                telling[told] = True
                binary32[told] &= binary32_numbers(x[told])
    return _Measures(multiple, errors, telling, binary32 & telling)


def _comparable(columns, a, valid):
    """measured_values against the valid outcome is not None: the same count (or object)."""
    o, form = columns.outcomes, OPERATIONS[columns.operation].layout.form
    own = (a["kind"] == ANSWER_KINDS.index(form.kind)) & (o["error"][valid] == 0)
    if hits_form(form):
        return own & (a["count"] == o["count"][valid])
    return own & (a["index"] == o["index"][valid]) & (o["index"][valid] >= 0)


# -- the answer line an array row is ----------------------------------------------

def answer_text(operation, case_id, a, row):
    """The answer line the runner would read for row `row` of answer arrays `a`: the same
    answer, its numbers as hex floats (exact); an index -1 (no hit) with t -1, as the line
    protocol writes it (batch_grade reads no t there)."""
    code = a["kind"][row]
    number = lambda name: float(a[name][row]).hex()
    if code == REFUSED_KIND:
        return f"{case_id} {REFUSED}"
    form = OPERATIONS[operation].layout.form
    if code != ANSWER_KINDS.index(form.kind):       # no answer of the form: the runner's malformed
        return f"{case_id} {ANSWER_KINDS[code] if 0 <= code < len(ANSWER_KINDS) else code}"
    if hits_form(form):
        values = " ".join(number(f"value{i}") for i in range(form.slots))
        if form.slots > 1:
            return f"{case_id} {a['count'][row]} {values}"
        # a plane's line has no count: one that its value contradicts (count 0 with a t,
        # count 1 with NO_HIT) is written too, which the runner reads as malformed
        hit = a["value0"][row] != NO_HIT
        return f"{case_id} {values}" if a["count"][row] == hit else f"{case_id} {a['count'][row]} {values}"
    if a["index"][row] == -1:
        return f"{case_id} -1 -1"
    normal = (" " + " ".join(number(f"normal{j}") for j in range(3))) if a["normals"][row] else ""
    return f"{case_id} {a['index'][row]} {number('t')}{normal}"


# -- the mergeable state and the report ------------------------------------------

@dataclass
class State:
    """What grading some cases folds, mergeable (`merge`): the runner's Report
    of them before its end (counts, errors in ulps, the failures kept: `keep` the worst per
    family, None every one), the answers that tell binary32 from binary64 and those that
    are binary32 numbers, the output's problems, and the first serial graded (shards are
    merged in the order of their serials, as the runner reads the answers)."""
    precision: str
    max_ulps: float = None
    keep: int = None
    report: Report = None
    telling: int = 0
    binary32: int = 0
    output: problems.Output = field(default_factory=problems.Output)
    first: int = None
    fresh: dict = None
    counted: int = 0
    """Failures counted on arrays, not graded one by one (fold's `counted`)."""
    candidates: list = field(default_factory=list)
    """The `keep` worst of them, (-multiple, serial, id, answer line): graded by `render`."""
    failed_as: dict = field(default_factory=dict)
    """The counted failures by how they fail (failure_kinds), each kind's count."""
    counted_family: str = None
    """The one family whose failures are counted (candidates and failed_as are not by
    family, as the report's kept failures are): None until fold(counted=True)."""

    def __post_init__(self):
        if self.report is None:
            self.report = Report(self.precision, max_ulps=self.max_ulps, keep=self.keep)

    def render(self, source="", reproduce=None, suite_version=None, generator_version=None,
               vectors_digest="(fresh cases)", carried=None):
        """The finished Report (a copy: the state can still be merged): the diagnoses of the
        answers as a whole, the output's problems, the title's fields and `reproduce(id)` the
        command that runs a case again; `carried`, the digits of the answer lines read
        (digits.Carried), where there were lines."""
        from .. import __version__
        from ..generator import GENERATOR_VERSION, fresh
        report, output = copy.deepcopy(self.report), copy.deepcopy(self.output)
        for _, serial, case_id, text in self.candidates:     # counted: the worst, graded now
            case = fresh.regenerate(case_id)
            answer = _parse(case.operation, text, serial)
            report.add_kept(_verdict(case, answer, text, serial, self.precision, self.max_ulps,
                                     output), serial)
        report.source = source
        report.suite_version = suite_version or __version__
        report.generator_version = generator_version or GENERATOR_VERSION
        report.vectors_digest = vectors_digest
        report.fresh = self.fresh
        folded = diagnose.Binary32()
        folded.telling, folded.binary32 = self.telling, self.binary32
        if carried is None:
            report.diagnose([d for d in [folded.diagnosis()] if d])
        else:       # the answers' lines were read: what their digits say too, as the runner
            digits.diagnose_answers(report, carried, self.precision, [folded.diagnosis()])
        report.output_problems = output.problems(reproduce)
        report.reproduce = reproduce
        return report


def _merge_noted(mine, theirs):
    mine.count += theirs.count
    mine.examples += theirs.examples[:problems.EXAMPLES - len(mine.examples)]


def merge(states):
    """The State of all the cases of `states` (each a shard's): what grading them all in one
    state gives, whatever the split — each shard's counts are summed, its errors' spreads
    merged, its failures' worst kept, in the order of the shards' first serials."""
    states = sorted(states, key=lambda s: (s.first is None, s.first or 0))   # empty ones last
    if not states:
        raise ValueError("states: nothing to merge")
    head = states[0]
    out = State(head.precision, head.max_ulps, head.keep, first=head.first, fresh=head.fresh)
    for state in states:
        if (state.precision, state.max_ulps, state.keep) != (out.precision, out.max_ulps, out.keep):
            raise ValueError("states: graded at different precisions, --max-ulps or keep")
        out.report.merge(state.report)
        out.telling += state.telling
        out.binary32 += state.binary32
        if None not in (out.counted_family, state.counted_family) and \
                out.counted_family != state.counted_family:
            raise ValueError("states: failures counted for different families")
        out.counted_family = out.counted_family or state.counted_family
        out.counted += state.counted
        out.candidates = sorted(out.candidates + state.candidates)[:out.keep]
        for kind, n in state.failed_as.items():
            out.failed_as[kind] = out.failed_as.get(kind, 0) + n
        for name in vars(out.output):
            if isinstance(getattr(out.output, name), problems.Noted):
                _merge_noted(getattr(out.output, name), getattr(state.output, name))
    return out


def fresh_case(columns):
    """The case of a serial of `columns`, built again by the exact generator from its id (a
    fresh sSEED-SERIAL one or a bulk pSEED-SERIAL one)."""
    from ..generator import fresh
    return lambda serial: fresh.regenerate(columns.ids_of(columns.family, columns.seed, serial))


def fold(columns, answers, state=None, case_of=None, max_ulps=None, keep=None, answer_of=None,
         explain=None, counted=False):
    """Grade `answers` (a dict of answer columns) to the cases of `columns` and fold them into
    `state` (a new State if None): the State.  The cases that pass or are acceptable are
    counted on arrays; each failure is graded by the runner (grading.grade) on its case,
    `case_of(serial)` (by default built again from its id by the exact generator), and its
    answer `answer_of(row)` (an Answer as its line was read; by default rebuilt from the
    arrays); `explain(verdict, case, answer, row)` adds what else explains a failure (the
    line soak: the digits its line printed).

    counted: the failures counted on arrays too (their count, those failing by --max-ulps
    alone, their errors in ulps), none graded one by one (about a millisecond each) but the
    state's `keep` worst, by the report's order (the error as a multiple of the tolerance,
    none the worst, then the serial), which `State.render` grades: a mergeable choice, the
    same whatever the split; what the runner's reasons and tags count (the hints, the
    closest outcomes, the output's problems) is then of those alone."""
    if columns.flags is None:
        raise ValueError("columns.flags: the cases' own flags are needed (the strict grade's "
                         "unflagged cases); Columns built by from_cases carry them")
    state = state or State(columns.precision, max_ulps, keep)
    if state.precision != columns.precision:
        raise ValueError(f"columns: at {columns.precision}, the state grades {state.precision}")
    if counted and state.keep is None:
        raise ValueError("keep: counting the failures on arrays keeps the worst `keep` of them "
                         "to grade, a number; got None (every one)")
    if counted and (answer_of is not None or explain is not None):
        raise ValueError("answer_of, explain: a counted failure is graded from the arrays, "
                         "not from its line; fold every failure (counted=False) to use them")
    if counted:
        if state.counted_family not in (None, columns.family):
            raise ValueError(f"columns: a {columns.family} block, the state counts "
                             f"{state.counted_family}'s failures (one family per counted "
                             f"State; merge reports of families apart)")
        state.counted_family = columns.family
    a = answer_arrays(columns, answers)
    n = len(columns)
    if not n:
        return state
    precision, o = columns.precision, columns.outcomes
    status, rank = graded(columns, a)
    valid = np.empty(n, dtype=np.int64)
    starts = np.flatnonzero(o["rank"] == 0)
    valid[o["case"][starts]] = starts
    m = _measures(columns, a, valid, precision)
    state.telling += int(m.telling.sum())
    state.binary32 += int(m.binary32.sum())
    uncertain = (columns.flags & _UNCERTAIN_BITS) != 0
    uncertain[o["case"][(o["flags"] & _UNCERTAIN_BITS) != 0]] = True
    failing = status == FAILED
    if state.max_ulps is not None:     # a pass past --max-ulps is a failure: the runner says why
        failing |= ~uncertain & (m.ulps > state.max_ulps)
    ok = ~failing
    passed, accepted = ok & (status == PASSED), ok & (status == ACCEPTED)
    measured = ok & ~np.isnan(m.ulps)
    errors = m.ulps[measured]
    multiples = m.multiple[ok & ~np.isnan(m.multiple)]
    matched_rows = valid[accepted] + rank[accepted]
    allowed = {}
    for bit, name in enumerate(_FLAG_NAMES):
        k = int(np.count_nonzero(o["flags"][matched_rows] & (1 << bit)))
        if k:
            allowed[name] = k
    matched = {int(i): int(k) for i, k in enumerate(np.bincount(rank[ok])) if k}
    state.report.add_counts(columns.family, int(passed.sum()), int(accepted.sum()),
                            float(multiples.max()) if len(multiples) else 0.0, matched, allowed)
    every, unflagged = state.report.error_spreads(columns.family)
    for target in every:
        add_errors(target, errors)
    for target in unflagged:
        add_errors(target, m.ulps[measured & ~uncertain])
    serials = columns.serials
    first = int(serials.min())
    state.first = first if state.first is None else min(state.first, first)
    if counted:
        _count_failures(state, columns, a, np.flatnonzero(failing), status, m, uncertain, valid)
        return state
    case_of = case_of or fresh_case(columns)
    for row in np.flatnonzero(failing):
        serial = int(serials[row])
        case = case_of(serial)
        if answer_of is None:
            text = answer_text(columns.operation, case.id, a, row)
            answer = _parse(case.operation, text, serial)
            number = serial
        else:       # the answer as its line was read (its text and line number)
            answer = answer_of(row)
            text, number = answer.text, answer.line_number
        verdict = _verdict(case, answer, text, number, precision, state.max_ulps, state.output)
        if verdict.status == FAIL and explain is not None:
            explain(verdict, case, answer, row)
        state.report.add(verdict, serial)
    return state


def _verdict(case, answer, text, number, precision, max_ulps, output):
    """The runner's Verdict on one failure, its output's problems noted in `output`, and
    whether the binary32 diagnosis would explain it."""
    verdict = grade_one(case, answer, precision, max_ulps)
    if "malformed" in verdict.tags:
        output.malformed.note(f"{problems.line_example(number, text)}: {answer.problem}")
    if "nan" in verdict.tags:
        output.nan.note(case.id)
    if verdict.status == FAIL and diagnose.binary32_explains(
            case, answer, precision, diagnose.telling_binary32(case, answer, precision)):
        verdict.diagnosable.add(diagnose.BINARY32)
    return verdict


def _count_failures(state, columns, a, rows, status, m, uncertain, valid):
    """Fold failures `rows` in by what Report.add folds of their Verdicts' numbers (their
    count, those failing by --max-ulps alone, their errors in ulps) and by how they fail
    (failure_kinds), and keep the state's `keep` worst as candidates (fold's `counted`)."""
    if not len(rows):
        return
    for kind, n in zip(*np.unique(failure_kinds(columns, a, rows, status, valid),
                                  return_counts=True)):
        state.failed_as[str(kind)] = state.failed_as.get(str(kind), 0) + int(n)
    family, serials = columns.family, columns.serials
    state.report.add_counts(family, 0, 0, 0.0, {}, {}, failed=len(rows),
                            failed_max_ulps=int(np.count_nonzero(status[rows] != FAILED)))
    state.counted += len(rows)
    errors = m.ulps
    measured = rows[~np.isnan(errors[rows])]
    every, unflagged = state.report.error_spreads(family)
    for target in every:
        add_errors(target, errors[measured])
    for target in unflagged:
        add_errors(target, errors[measured[~uncertain[measured]]])
    severity = np.where(np.isnan(m.multiple[rows]), np.inf, m.multiple[rows])
    for i in np.lexsort((serials[rows], -severity))[:state.keep]:
        serial = int(serials[rows[i]])
        case_id = columns.ids_of(family, columns.seed, serial)
        state.candidates.append((-float(severity[i]), serial, case_id,
                                 answer_text(columns.operation, case_id, a, rows[i])))
    state.candidates = sorted(state.candidates)[:state.keep]


def failure_kinds(columns, a, rows, status, valid):
    """How each failure `rows` of answers `a` (answer_arrays') fails, as the first words of
    the runner's reason say it (grading._explain): 'expected error' (an error owed, another
    answer), 'refused valid input', 'malformed' (no answer of the form), for hits
    'count C, expected V' or 'a t' (the count right, a t outside its interval or out of
    order), for a scene 'object' (another object) or 't or normal'; 'ulps' for a failure by
    --max-ulps alone (`status`: graded's, `valid`: each case's valid outcome row)."""
    o, form = columns.outcomes, OPERATIONS[columns.operation].layout.form
    kind, owed = a["kind"][rows], o["error"][valid[rows]] != 0
    own = kind == ANSWER_KINDS.index(form.kind)
    if hits_form(form):
        count, expected = a["count"][rows], o["count"][valid[rows]]
        answered = np.where(count == expected, "a t", np.char.add(np.char.add(
            "count ", count.astype(str)), np.char.add(", expected ", expected.astype(str))))
    else:
        answered = np.where(a["index"][rows] == o["index"][valid[rows]], "t or normal", "object")
    if hits_form(form) and form.slots == 1:
        # a plane's line has no count: one its value contradicts is written as a count and
        # a value, which the runner reads as malformed (answer_text)
        own &= a["count"][rows] == (a["value0"][rows] != NO_HIT)
    out = np.where(own, answered, "malformed").astype(object)
    out[(kind == REFUSED_KIND) & ~owed] = "refused valid input"
    out[owed & (kind != REFUSED_KIND)] = "expected error"
    out[status[rows] != FAILED] = "ulps"
    return out


def _parse(operation, text, number):
    from ..runner.answers import parse
    return parse(operation, text.split()[1:], number, text)


def add_errors(spread_, errors):
    """Fold an array of errors in ulps into `spread_` (ulps.Spread): the Spread that adding
    them one by one gives, binned on arrays once it holds more than ulps.EXACT_UP_TO."""
    if not len(errors):
        return
    largest = float(errors.max())
    spread_.max = largest if spread_.max is None else max(spread_.max, largest)
    spread_.answers += len(errors)
    if spread_.bins is None and spread_.answers <= ulps.EXACT_UP_TO:
        spread_.values += errors.tolist()
        return
    if spread_.bins is None:
        spread_.bins, spread_.values = _counts(bins(np.asarray(spread_.values, dtype=np.float64))), []
    for k, n in _counts(bins(errors)).items():
        spread_.bins[k] = spread_.bins.get(k, 0) + n


def _counts(keys):
    found, counts = np.unique(keys, return_counts=True)
    return {int(k): int(n) for k, n in zip(found, counts)}


def spread(errors):
    """The ulps.Spread of an array of errors in ulps (the same as adding them one by one)."""
    out = ulps.Spread()
    add_errors(out, errors)
    return out


def bins(errors):
    """ulps.bin_of of each error, on arrays: log2 and its bin, and ulps.bin_of itself for
    the errors near a bin's edge, where the last bits of log2 decide."""
    b = ulps.BINS_PER_OCTAVE
    with np.errstate(divide="ignore", invalid="ignore"):
        mantissa, exponent = np.frexp(errors)
        position = (np.log2(mantissa) + 1) * b
        k = (exponent.astype(np.int64) - 1) * b + np.minimum(b - 1, position.astype(np.int64))
        near = np.abs(position - np.rint(position)) < 1e-6
    k = np.where(errors == 0, ulps.ZERO_BIN, np.where(np.isinf(errors), ulps.INFINITE_BIN, k))
    rows = np.flatnonzero(near & (errors != 0) & np.isfinite(errors))
    if len(rows):       # errors repeat (1, 2, 1/2 ulp ... sit on edges): each value once
        values, where = np.unique(errors[rows], return_inverse=True)
        k[rows] = np.array([ulps.bin_of(float(v)) for v in values], dtype=np.int64)[where]
    return k


def grade(columns, answers, case_of=None, max_ulps=None, keep=None, source="", reproduce=None):
    """The runner's Report on `answers` (a dict of answer columns) to the cases of `columns`:
    its text (`render`), its JSON (`as_dict`) and its JUnit form (runner/junit.py) are the
    runner's on the same cases and answers (`keep`: the failures kept per family, None every
    one; `reproduce(id)`: the command that runs one case again, for the `again:` lines)."""
    state = fold(columns, answers, case_of=case_of, max_ulps=max_ulps, keep=keep)
    return state.render(source, reproduce)
