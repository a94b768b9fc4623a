"""The report a person reads: counts per family, the worst cases, and where the spec explains them."""
import math
import shlex
from collections import Counter, defaultdict
from dataclasses import dataclass, field
from pathlib import PurePosixPath

from ..operations import OPERATIONS, scene_interval
from ..suite import ACCEPTABLE, FAIL, PASS
from . import hints, ulps
from ..precision import is_binary32
from .numbers import show

STDERR_LINES = 8       # the command's standard error shown: its last lines,
LINE_WIDTH = 120       # each cut to this many characters
FAMILIES_NAMED = 5     # a list of families in a line of the report names this many, then counts the rest


def spec_command(section):
    """The arguments of `spec` that print a Section: its chapter, and its heading quoted for
    a shell (in double quotes where that needs nothing escaped)."""
    chapter = PurePosixPath(section.file).stem
    if not section.heading:
        return chapter
    heading = section.heading
    quoted = f'"{heading}"' if not set(heading) & set('"$`\\!') else shlex.quote(heading)
    return f"{chapter} {quoted}"


@dataclass
class Report:
    precision: str
    source: str                                      # what was graded
    verdicts: list
    run_problems: list = field(default_factory=list)     # what went wrong with the run, one line each
    output_problems: list = field(default_factory=list)  # what is wrong with the output, one line each
    started: bool = True        # False: the command could not be started, nothing was run
    stderr: str = ""            # the tail of the command's standard error
    stderr_bytes: int = 0       # how many bytes it wrote there, the tail's included
    generator_version: str = "?"
    suite_version: str = "?"
    vectors_digest: str = ""     # suite.vectors_digest of the files graded against
    printing: object = None      # digits.Printing when the answers carry too few digits
    max_ulps: float = None       # --max-ulps: the strict grade's bound, or None

    @property
    def failed(self):
        return [v for v in self.verdicts if v.status == FAIL]

    @property
    def problems(self):
        """Every problem with the run or the output, the run's first."""
        return self.run_problems + self.output_problems

    @property
    def ok(self):
        return not self.failed and not self.problems

    def rows(self):
        """group -> {'cases', 'pass', 'acceptable', 'fail', 'unanswered', 'worst', 'ulps',
        'ulps_unflagged', 'failed_max_ulps'}: 'ulps' summarizes (ulps.summary) the errors
        of the answers measured, 'ulps_unflagged' those of the unflagged cases among them
        (what --max-ulps grades), 'failed_max_ulps' counts the failures by --max-ulps alone."""
        rows = defaultdict(lambda: {"cases": 0, PASS: 0, ACCEPTABLE: 0, FAIL: 0,
                                    "unanswered": 0, "worst": 0.0, "ulps": [], "ulps_unflagged": [],
                                    "failed_max_ulps": 0})
        for v in self.verdicts:
            row = rows[v.case.group]
            row["cases"] += 1
            row[v.status] += 1
            if "unanswered" in v.tags:
                row["unanswered"] += 1
            if v.status != FAIL and v.multiple is not None:
                row["worst"] = max(row["worst"], v.multiple)
            if v.ulps is not None:
                row["ulps"].append(v.ulps)
                if v.unflagged:
                    row["ulps_unflagged"].append(v.ulps)
            if "ulps" in v.tags:
                row["failed_max_ulps"] += 1
        for row in rows.values():
            row["ulps"], row["ulps_unflagged"] = ulps.summary(row["ulps"]), ulps.summary(row["ulps_unflagged"])
        return dict(sorted(rows.items()))

    def ulps_total(self, unflagged=False):
        """ulps.summary of every measured answer's error (of the unflagged cases' alone)."""
        return ulps.summary([v.ulps for v in self.verdicts
                             if v.ulps is not None and (v.unflagged or not unflagged)])

    def as_dict(self):
        """The report as plain data (for --json)."""
        return {
            "precision": self.precision, "source": self.source, "ok": self.ok,
            "run_problems": self.run_problems,
            "stderr": {"bytes": self.stderr_bytes, "tail": self.stderr},
            "suite_version": self.suite_version, "vectors_digest": self.vectors_digest,
            "generator_version": self.generator_version,
            "max_ulps": self.max_ulps,
            "families": {group: {**row, "ulps": ulps.as_json(row["ulps"]),
                                 "ulps_unflagged": ulps.as_json(row["ulps_unflagged"])}
                         for group, row in self.rows().items()},
            "ulps": ulps.as_json(self.ulps_total()),
            "ulps_unflagged": ulps.as_json(self.ulps_total(unflagged=True)),
            "output_problems": self.output_problems,
            "digits": self.printing.as_dict() if self.printing else None,
            "failures": [{"id": v.case.id, "family": v.case.group, "reason": v.reason,
                          "multiple": v.multiple if v.multiple is None or math.isfinite(v.multiple) else "inf",
                          "ulps": v.ulps if v.ulps is None or math.isfinite(v.ulps) else "inf",
                          "answer": v.answer.text if v.answer else None, "tags": sorted(v.tags),
                          "input": v.case.input, "line": v.case.line,
                          "outcomes": v.case.results[self.precision]}
                         for v in self.failed],
        }

    def render(self, worst=3, prog=None):
        """The text report; with `prog` (the command as the user typed it) it ends by saying
        how to print a section it cites (`PROG spec CHAPTER HEADING`)."""
        strict = f", --max-ulps {self.max_ulps:g}" if self.max_ulps is not None else ""
        out = [f"scenery conformance at {self.precision}{strict}: {len(self.verdicts)} cases "
               f"(suite {self.suite_version}, vectors sha256 {self.vectors_digest[:16]}, "
               f"generator {self.generator_version}), {self.source}"]
        out += [f"  ! {p}" for p in self.run_problems]     # first: what makes the rest moot
        out += self._stderr_tail()
        if not self.started:
            return "\n".join(out + ["", self._verdict()]) + "\n"
        out += [""] + self._table()
        if self.printing:
            p = self.printing
            out += ["", f"Digits: {p.message}",
                    f"  {p.explained} of the {p.failures} failures are within the rounding of "
                    f"{p.carried} printed digits; their other hints are left out below"]
        if self.output_problems:
            out += ["", "Problems with the implementation's output:"]
            out += [f"  ! {p}" for p in self.output_problems]
        failures, cited = self._failures(worst)
        out += failures
        if prog and cited:
            out += ["", f"The spec travels with the checker: {prog} spec {spec_command(cited)} "
                        "prints the first section cited above (any CHAPTER HEADING likewise)"]
        out += ["", self._verdict()]
        return "\n".join(out) + "\n"

    def _stderr_tail(self):
        return stderr_tail(self.stderr, self.stderr_bytes)

    def _table(self):
        rows = self.rows()
        width = max([len(g) for g in rows] + [len("family")])
        head = (f"{'family':<{width}}  {'cases':>6} {'pass':>6} {'accept':>6} {'fail':>6}  worst pass  "
                f"{'ulps max':>8} {'p99':>6} {'median':>6}")
        out = [head, "-" * len(head)]
        total = defaultdict(int)

        def spread(s):
            return f"{ulps.compact(s['max']):>8} {ulps.compact(s['p99']):>6} {ulps.compact(s['median']):>6}"

        for group, row in rows.items():
            mark = "  <-- FAIL" if row[FAIL] else ""
            unanswered = f" ({row['unanswered']} unanswered)" if row["unanswered"] else ""
            # no answer passed: no worst pass to show
            worst = f"{row['worst']:>6.2f} × tol" if row[PASS] + row[ACCEPTABLE] else f"{'-':>6}      "
            out.append(f"{group:<{width}}  {row['cases']:>6} {row[PASS]:>6} {row[ACCEPTABLE]:>6} "
                       f"{row[FAIL]:>6}  {worst}  {spread(row['ulps'])}{mark}{unanswered}")
            for key in ("cases", PASS, ACCEPTABLE, FAIL):
                total[key] += row[key]
        out.append("-" * len(head))
        out.append(f"{'total':<{width}}  {total['cases']:>6} {total[PASS]:>6} {total[ACCEPTABLE]:>6} "
                   f"{total[FAIL]:>6}  {'':>10}  {spread(self.ulps_total())}")
        out.append("('worst pass': the largest |error|/tolerance among the answers that passed; "
                   "1 is the edge of the tolerance)")
        unflagged = self.ulps_total(unflagged=True)
        out.append(f"('ulps max p99 median': each answer's error in ulps of the exact value, over the "
                   f"{self.ulps_total()['answers']} answers measured;")
        out.append(f" over the {unflagged['answers']} of unflagged cases, which --max-ulps grades: "
                   f"max {ulps.compact(unflagged['max'])}, p99 {ulps.compact(unflagged['p99'])}, "
                   f"median {ulps.compact(unflagged['median'])})")
        allowed = Counter(flag for v in self.verdicts if v.status == ACCEPTABLE for flag in v.tags)
        if allowed:
            out.append("acceptable answers, by the flag that allows them: "
                       + ", ".join(f"{flag} {n}" for flag, n in sorted(allowed.items(), key=lambda x: -x[1])))
        return out

    def _failures(self, worst):
        """Each failing family's hints and worst cases.  An unanswered case has nothing to show
        but its id (the problems above list them), so a family's examples are its answered
        failures, and the families that failed by unanswered cases alone share one line: a
        program that answered nothing gets that line, not a page per family.  The lines, and
        the first Section a hint cites (None: none)."""
        by_group, unanswered = defaultdict(list), Counter()
        for v in self.failed:
            if "unanswered" in v.tags:
                unanswered[v.case.group] += 1
            else:
                by_group[v.case.group].append(v)
        out, cited = [], None
        only_unanswered = sorted(set(unanswered) - set(by_group))
        if only_unanswered:
            out += ["", f"{len(only_unanswered)} families failed only by cases left unanswered: "
                        f"{name_some(only_unanswered)}"]
        for group, failures in sorted(by_group.items()):
            left = f", and {unanswered[group]} unanswered" if unanswered[group] else ""
            out += ["", f"{group}: {len(failures)} failed{left}"]
            for hint, count in hints.for_family(group, failures):
                share = f" [{count} of {len(failures)}]" if count is not None else ""
                out.append(f"  hint{share}: {hint.text}")
                out.append(f"        see {hint.where}")
                cited = cited or hint.sections[0]
            ranked = sorted(failures, key=_severity, reverse=True)
            for v in ranked[:worst]:
                out += _case_lines(v, self.precision)
            if len(failures) > worst:
                out.append(f"  ... and {len(failures) - worst} more (--worst N shows more; --json FILE lists all)")
        return out, cited

    def _verdict(self):
        rows = self.rows()
        failing = [g for g, r in rows.items() if r[FAIL]]
        counts = (f"{sum(r[PASS] for r in rows.values())} passed, "
                  f"{sum(r[ACCEPTABLE] for r in rows.values())} acceptable, "
                  f"{sum(r[FAIL] for r in rows.values())} failed")
        strict = sum(r["failed_max_ulps"] for r in rows.values())
        if strict:
            counts += f" ({strict} of them within the tolerance, by --max-ulps {self.max_ulps:g})"
        if self.ok:
            return f"PASS: {counts}."
        if not self.started:
            return "FAIL: the command could not be started; no case was run."
        where = f" in {len(failing)} families ({name_some(failing)})" if failing else ""
        problems = f"; {len(self.problems)} problems with the run or its output" if self.problems else ""
        return f"FAIL: {counts}{where}{problems}."


def stderr_tail(text, size):
    """The report's lines for the last lines of the command's standard error `text` (the
    tail kept of the `size` bytes it wrote), each cut to a line's width."""
    lines = [line for line in text.splitlines() if line.strip()][-STDERR_LINES:]
    if not lines:
        return []
    shown = [shorten("".join(c if c.isprintable() else "?" for c in line.expandtabs()), LINE_WIDTH)
             for line in lines]
    last = f"the last {len(lines)} lines" if len(lines) > 1 else "the last line"
    return ([f"  its standard error ({size} bytes, not graded), {last}:"]
            + [f"    | {line}" for line in shown])


def shorten(text, limit=60):
    """`text`, cut to `limit` characters with '...' if it is longer."""
    return text if len(text) <= limit else text[:limit - 3] + "..."


def name_some(names):
    """The first FAMILIES_NAMED of `names`, then how many more."""
    more = len(names) - FAMILIES_NAMED
    return ", ".join(names[:FAMILIES_NAMED]) + (f" and {more} more" if more > 0 else "")


def _severity(v):
    return math.inf if v.multiple is None else v.multiple


def _case_lines(v, precision):
    case = v.case
    lines = [f"  {case.id}: {v.reason}"]
    if case.comment:
        lines.append(f"      case:     {case.comment}")
    first, *more = show_input(case.input, precision)
    lines.append(f"      input:    {first}")
    lines += [f"                {line}" for line in more]
    lines.append(f"      expected: {show_expected(case, precision)}")
    others = case.results[precision][1:]
    if others:
        lines.append("      or:       " + "; ".join(
            f"{show_outcome(o, case, precision)} ({', '.join(o.get('flags', [])) or 'acceptable'})"
            for o in others))
    lines.append(f"      answer:   {v.answer.text if v.answer else '(none)'}")
    if case.flags:
        lines.append(f"      flags:    {', '.join(case.flags)}")
    return lines


def show_input(inputs, precision):
    """A case's inputs, whole, as lines: one, or a scene's ray and then its objects one per line."""
    scene = inputs.get("scene")
    if not isinstance(scene, dict):
        return [show_tree(inputs, precision)]
    rest = {k: v for k, v in inputs.items() if k != "scene"}
    lines = [show_tree(rest, precision)] if rest else []
    for i, obj in enumerate(scene.get("objects", [])):
        lines.append(f"object {i}: {show_tree(obj, precision)}")
    for i, light in enumerate(scene.get("lights", [])):
        lines.append(f"light {i}: {show_tree(light, precision)}")
    return lines or ["(none)"]


def _input_number(x, precision):
    """An input as given: at binary32 a number that is no binary32 number (a binary64-range
    case's, or a mistake) in binary64's digits, so that it is not shown rounded."""
    return show(x, precision if is_binary32(x) else "binary64")


def show_tree(tree, precision="binary64"):
    """A dict of inputs as one line: 'ray origin=(0, 0, 0) ...; sphere center=(...) radius=1'."""
    if isinstance(tree, dict):
        parts = []
        for key, value in tree.items():
            if isinstance(value, dict):
                parts.append(f"{key} {show_tree(value, precision)}")
            else:
                parts.append(f"{key}={show_tree(value, precision)}")
        return "; ".join(parts) if all(isinstance(v, dict) for v in tree.values()) else " ".join(parts)
    if isinstance(tree, list):
        if all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in tree):
            return "(" + ", ".join(_input_number(x, precision) for x in tree) + ")"
        return "[" + " | ".join(show_tree(x, precision) for x in tree) + "]"
    if isinstance(tree, bool):
        return "true" if tree else "false"
    if isinstance(tree, float):
        return _input_number(tree, precision)
    return str(tree)


def _within(value, interval, precision):
    """'= v ∈ [lo, hi]' (the exact value and its tolerance), or '∈ [lo, hi]' alone."""
    lo, hi = (show(b, precision) for b in interval)
    return (f"= {show(value, precision)} " if value is not None else "") + f"∈ [{lo}, {hi}]"


def show_outcome(outcome, case, precision, exact=None):
    """One outcome as the report prints it, with the exact values beside the intervals if given."""
    if outcome.get("error"):
        return "error"
    kind = OPERATIONS[case.operation].kind
    exact = exact or {}
    if kind == "scene":
        if outcome.get("index", -1) == -1:
            return "no hit (index -1)"
        text = f"object {outcome['index']} at t {_within(exact.get('t'), scene_interval(outcome), precision)}"
        if "normal" in outcome:
            values = exact.get("normal") or [None] * 3
            text += ", normal " + ", ".join(f"{c} {_within(e, iv, precision)}"
                                            for c, e, iv in zip("xyz", values, outcome["normal"]))
        return text
    if kind in ("point", "normal"):
        key = "point" if kind == "point" else "normal"
        values = exact.get(key) or [None] * 3
        return f"{key} " + ", ".join(f"{c} {_within(e, iv, precision)}"
                                     for c, e, iv in zip("xyz", values, outcome.get(key, [])))
    ts, values = outcome.get("t", []), exact.get("t") or [None] * len(outcome.get("t", []))
    names = [f"t{i + 1}" if len(ts) > 1 else "t" for i in range(len(ts))]
    within = [f"{n} {_within(e, iv, precision)}" for n, e, iv in zip(names, values, ts)]
    if case.operation == "plane":       # a plane's answer is its t alone: no count
        return ", ".join(within) or "no hit (-1)"
    return ", ".join([f"count {outcome.get('count')}"] + within)


def show_expected(case, precision):
    """The valid outcome at `precision` — what the reason line compares with — and the exact
    values beside it; the exact answer apart when it differs (two roots merged at the precision)."""
    e = case.expected
    if "error" in e:
        return f"error ({e.get('error')}, argument '{e.get('argument', '?')}')"
    valid = case.results[precision][0]
    kind = OPERATIONS[case.operation].kind
    same = (valid.get("count") == e.get("count") if kind == "hits"
            else valid.get("index") == e.get("index") if kind == "scene" else True)
    if kind == "scene" and e.get("index", -1) >= 0:
        exact = {"t": e.get("t"), "normal": e.get("normal")}
    else:
        exact = e
    if same:
        return show_outcome(valid, case, precision, exact)
    if case.operation == "plane":
        apart = ", ".join(f"t = {show(t, precision)}" for t in e.get("t", [])) or "no hit"
    elif kind == "hits":
        apart = f"count {e.get('count')}" + "".join(f", {show(t, precision)}" for t in e.get("t", []))
    else:
        apart = f"object {e.get('index')}" + (f" at t = {show(e['t'], precision)}" if "t" in e else "")
    return f"{show_outcome(valid, case, precision)} (the exact answer: {apart})"
