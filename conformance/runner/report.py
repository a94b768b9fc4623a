"""The report a person reads: counts per family, the worst cases, and where the spec explains them."""
import heapq
import math
import shlex
from collections import Counter, defaultdict
from pathlib import PurePosixPath

from ..operations import describe_exact, describe_outcome, exact_shown, same_answer
from ..suite import ACCEPTABLE, FAIL, PASS
from . import diagnose, hints, ulps
from ..precision import is_binary32
from .numbers import show
from .text import escape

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


REPORT_FORMAT = 1
"""The version of the JSON report (`--json`, spec/09 'The JSON report'): the same for run,
grade and run --soak; a reader checks `report_format` before anything else."""


class Family:
    """One row of the report, folded from its verdicts one at a time (nothing of a verdict is
    kept but what the row says, and the failures the report keeps)."""

    def __init__(self):
        self.cases = self.passed = self.acceptable = self.failed = self.unanswered = 0
        self.worst = 0.0                 # the largest |error|/tolerance of an answer that passed
        self.failed_max_ulps = 0         # failures by --max-ulps alone
        self.ulps, self.ulps_unflagged = ulps.Spread(), ulps.Spread()
        self.answered_failures = 0
        self.kept = []                   # failures kept: (severity, -order, serial, verdict)
        self.levels = {}                 # (digits explaining (or -1), the diagnoses that would explain)
        #                                  -> [failures, tag counts, unexplained]
        self.flags = set()               # the flags of the answered failures
        self.operation = None            # the operation of the first
        self.matched = Counter()         # outcome index -> answers that matched it (pass, acceptable)
        self.closest = Counter()         # outcome index -> failures that came closest to it

    def row(self):
        return {"cases": self.cases, PASS: self.passed, ACCEPTABLE: self.acceptable, FAIL: self.failed,
                "unanswered": self.unanswered, "worst": self.worst, "ulps": self.ulps.summary(),
                "ulps_unflagged": self.ulps_unflagged.summary(), "failed_max_ulps": self.failed_max_ulps}

    def merge(self, other):
        """Fold in the row of `other` (the same family, later cases): counts summed, the
        largest kept, the errors' spreads merged (the failures kept are the Report's)."""
        for name in ("cases", "passed", "acceptable", "failed", "unanswered", "failed_max_ulps",
                     "answered_failures"):
            setattr(self, name, getattr(self, name) + getattr(other, name))
        self.worst = max(self.worst, other.worst)
        self.ulps.merge(other.ulps)
        self.ulps_unflagged.merge(other.ulps_unflagged)
        for key, (n, tags, lost) in other.levels.items():
            mine = self.levels.get(key, (0, Counter(), 0))
            self.levels[key] = (mine[0] + n, mine[1] + tags, mine[2] + lost)
        self.flags |= other.flags
        self.operation = self.operation or other.operation
        self.matched.update(other.matched)
        self.closest.update(other.closest)

    def ranked(self):
        """The failures kept, worst first (the first asked first among equals)."""
        return [v for *_, v in sorted(self.kept, key=lambda k: (-k[0], -k[1]))]

    def hint_counts(self, carried, diagnosed=()):
        """(count per tag, failures no tag's hint explains) of the answered failures (for
        hints.for_counts), a failure that a diagnosis explains counting for it alone: the
        first of diagnose.DIAGNOSES among those `diagnosed` in the run (the ray's range is in
        the case), or `carried` printed digits."""
        counts, unexplained = Counter(), 0
        for (level, could), (n, tags, lost) in self.levels.items():
            winner = next((d for d in diagnose.DIAGNOSES if d in could and
                           (d in diagnosed or d == diagnose.RAY_RANGE)
                           or d == diagnose.DIGITS and carried is not None and level >= carried), None)
            if winner:
                counts[winner] += n
            else:
                counts.update(tags)
                unexplained += lost
        return counts, unexplained


class Report:
    """The report of one grading session: counts, errors in ulps and kept failures per family,
    folded verdict by verdict (`add`), so that its memory does not grow with the cases.

    `keep`: the failures kept per family, the worst (None: all); `keep_verdicts`: also
    keep every verdict (`verdicts`), for a caller that grades a list of cases in memory;
    `reproduce(case_id)`: the command that runs one case again (None: no command ran)."""

    def __init__(self, precision, source="", max_ulps=None, keep=None, keep_verdicts=False,
                 suite_version="?", generator_version="?", vectors_digest="", reproduce=None):
        self.precision, self.source, self.max_ulps = precision, source, max_ulps
        self.keep, self.reproduce = keep, reproduce
        self.suite_version, self.generator_version = suite_version, generator_version
        self.vectors_digest = vectors_digest
        self.kept_verdicts = [] if keep_verdicts else None    # (order, Verdict)
        self.families = {}
        self.ulps_all, self.ulps_unflagged = ulps.Spread(), ulps.Spread()
        self.allowed = Counter()         # acceptable answers by the flag that allows them
        self.run_problems = []           # what went wrong with the run, one line each
        self.output_problems = []        # what is wrong with the output, one line each
        self.notes = []                  # what the title leaves unsaid (a soak's skipped cases)
        self.started = True              # False: the command could not be started, nothing was run
        self.interrupted = False         # True: Ctrl-C stopped the run; what was graded is here
        self.stderr, self.stderr_bytes = "", 0      # the tail of its standard error; its bytes
        self.printing = None             # digits.Printing when too few digits explain failures
        self.diagnoses = []              # diagnose.Diagnosis: what the answers as a whole show
        self.carried = None              # the digits that explain failures, when printing says so
        self.skipped = 0                 # fresh cases not given (binary64 inputs at binary32)
        self.fresh = None                # a soak's draw: {'cases', 'seed', 'families', 'regenerated'}
        self.left_out = None             # selection.LeftOut: what the options left out, if anything
        self.folded = 0

    # -- folding --------------------------------------------------------------

    def family(self, group):
        if group not in self.families:
            self.families[group] = Family()
        return self.families[group]

    def add(self, verdict, order=0):
        """Fold one Verdict in (`order`: its case's place among those asked, for ties)."""
        row = self.family(verdict.case.group)
        row.cases += 1
        if self.kept_verdicts is not None:
            self.kept_verdicts.append((order, verdict))
        if verdict.outcome is not None:
            (row.closest if verdict.status == FAIL else row.matched)[verdict.outcome] += 1
        if verdict.status == PASS:
            row.passed += 1
        elif verdict.status == ACCEPTABLE:
            row.acceptable += 1
            self.allowed.update(verdict.tags)
        else:
            row.failed += 1
        if verdict.status != FAIL and verdict.multiple is not None:
            row.worst = max(row.worst, verdict.multiple)
        if verdict.ulps is not None:
            row.ulps.add(verdict.ulps)
            self.ulps_all.add(verdict.ulps)
            if verdict.unflagged:
                row.ulps_unflagged.add(verdict.ulps)
                self.ulps_unflagged.add(verdict.ulps)
        if "ulps" in verdict.tags:
            row.failed_max_ulps += 1
        if verdict.status == FAIL and "unanswered" in verdict.tags:
            row.unanswered += 1
        elif verdict.status == FAIL:
            self._keep(row, verdict, order)

    def _keep(self, row, verdict, order):
        row.answered_failures += 1
        row.operation = row.operation or verdict.case.operation
        row.flags.update(verdict.case.flags)
        level = -1 if verdict.explained_digits is None else verdict.explained_digits
        could = frozenset(verdict.diagnosable | (verdict.tags & {diagnose.RAY_RANGE}))
        n, tags, lost = row.levels.get((level, could), (0, Counter(), 0))
        tags.update(verdict.tags)
        lost += not any(f"tag:{t}" in hints.BY_KEY for t in verdict.tags)
        row.levels[(level, could)] = (n + 1, tags, lost)
        self.folded += 1        # last in the entry: no two compare equal before the verdict
        self._keep_entry(row, (_severity(verdict), -order, self.folded, verdict))

    def _keep_entry(self, row, entry):
        """Keep a failure's entry (severity, -order, fold count, Verdict) among the family's
        worst `keep` (a heap; every one without `keep`)."""
        if self.keep is None:
            row.kept.append(entry)
        elif len(row.kept) < self.keep:
            heapq.heappush(row.kept, entry)
        else:
            heapq.heappushpop(row.kept, entry)

    def add_counts(self, group, passed, acceptable, worst, matched, allowed, failed=0,
                   failed_max_ulps=0):
        """Fold in cases of `group` graded elsewhere (a bulk grader's, on arrays) that passed
        or were acceptable, by what `add` folds of their Verdicts: how many passed and were
        acceptable, the largest multiple of the tolerance among them (`worst`, 0 if none),
        the outcomes they matched (index -> answers) and the flags that allowed the acceptable
        ones (flag -> answers).  Their errors in ulps go into the Spreads `error_spreads`
        names; the failures are added one by one (`add`), or counted alone (`failed`, of them
        `failed_max_ulps` by --max-ulps alone: a bulk count that grades only the worst)."""
        row = self.family(group)
        row.cases += passed + acceptable + failed
        row.passed += passed
        row.acceptable += acceptable
        row.failed += failed
        row.failed_max_ulps += failed_max_ulps
        row.worst = max(row.worst, worst)
        row.matched.update(matched)
        self.allowed.update(allowed)

    def add_kept(self, verdict, order=0):
        """Keep and explain a failure counted by add_counts' `failed` (a bulk count that grades
        only the worst): what `add` folds of a failed Verdict but its count and errors."""
        row = self.family(verdict.case.group)
        if verdict.outcome is not None:
            row.closest[verdict.outcome] += 1
        self._keep(row, verdict, order)

    def error_spreads(self, group):
        """(the ulps.Spreads every measured error of `group` goes into, those an unflagged
        case's error also goes into): the family's and the whole report's, for a caller that
        folds the errors of many answers at once."""
        row = self.family(group)
        return (row.ulps, self.ulps_all), (row.ulps_unflagged, self.ulps_unflagged)

    def merge(self, other):
        """Fold in the Report of later cases graded the same way (a shard of a soak): the
        Report that adding all their verdicts to this one would give, the failures kept being
        the worst `keep` of both.  Only what the answers fold is merged: the title's fields,
        the problems, the diagnoses and the digits are the caller's, once the merge is done."""
        for group, theirs in other.families.items():
            row = self.family(group)
            row.merge(theirs)
            for severity, order, _, verdict in theirs.kept:
                self.folded += 1
                self._keep_entry(row, (severity, order, self.folded, verdict))
        if self.kept_verdicts is not None:
            self.kept_verdicts += other.kept_verdicts or []
        self.ulps_all.merge(other.ulps_all)
        self.ulps_unflagged.merge(other.ulps_unflagged)
        self.allowed.update(other.allowed)
        self.skipped += other.skipped

    def add_unanswered(self, group, count):
        """Count `count` cases of `group` asked and never answered (failures without a Verdict)."""
        row = self.family(group)
        row.cases += count
        row.failed += count
        row.unanswered += count

    def diagnose(self, found):
        """The diagnoses of the answers as a whole that the run shows (`found`, each a
        diagnose.Diagnosis), with the ray's range if some failure meets it: keep those that
        explain a failure, count what each explains, and tag the kept failures it explains."""
        found = list(found)
        if any(diagnose.RAY_RANGE in could for row in self.families.values() for _, could in row.levels):
            found.append(diagnose.Diagnosis(
                diagnose.RAY_RANGE, f"some rays have normalize=1 and D·D past the range of "
                f"{self.precision} (it overflows, or is subnormal): D/√(D·D) as written is no unit "
                f"vector there, whatever the object; scale D by a power of two first "
                f"(spec/02-ray.md, 'Normalizing')"))
        for d in found:
            d.explained = sum(n for row in self.families.values()
                              for (_, could), (n, *_) in row.levels.items() if d.tag in could)
            d.failures = self.failures
        self.diagnoses = sorted((d for d in found if d.explained),
                                key=lambda d: diagnose.DIAGNOSES.index(d.tag))
        tags = {d.tag for d in self.diagnoses}
        for row in self.families.values():
            for *_, v in row.kept:
                for tag in diagnose.DIAGNOSES:
                    if tag in tags and tag in v.diagnosable:
                        v.tags.add(tag)
                        if "tangent-twice" in v.tags:   # two roots that printed alike: no tie to blame
                            v.reason = v.reason.split(":")[0] + ": two different roots printed alike"
                        v.reason += f" ({_EXPLAINED[tag]})"
                        break

    @property
    def diagnosed(self):
        """The tags of the diagnoses the run shows."""
        return {d.tag for d in self.diagnoses}

    def explain_by_digits(self, printing):
        """The printing (digits.Printing) explains the failures at its digits or fewer: say so,
        and tag the kept ones."""
        self.printing, self.carried = printing, printing.carried
        for row in self.families.values():
            for *_, v in row.kept:
                if v.explained_digits is not None and v.explained_digits >= printing.carried:
                    v.tags.add("digits")
                    v.reason += f" (within the rounding of {printing.carried} printed digits)"

    # -- what it says ---------------------------------------------------------

    @property
    def failed(self):
        """The failed Verdicts: every one if the verdicts were kept (in the order asked), else
        those kept, in the report's order (by_weight, the worst first in each family)."""
        if self.kept_verdicts is not None:
            return [v for v in self.verdicts if v.status == FAIL]
        return [v for _, row in self.by_weight() for v in row.ranked()]

    @property
    def verdicts(self):
        """Every Verdict, in the order the cases were asked (None unless keep_verdicts)."""
        if self.kept_verdicts is None:
            return None
        return [v for _, v in sorted(self.kept_verdicts, key=lambda x: x[0])]

    @property
    def failures(self):
        return sum(row.failed for row in self.families.values())

    @property
    def cases(self):
        return sum(row.cases for row in self.families.values())

    @property
    def problems(self):
        """Every problem with the run or the output, the run's first."""
        return self.run_problems + self.output_problems

    @property
    def ok(self):
        return not self.failures and not self.problems

    def rows(self):
        """group -> {'cases', 'pass', 'acceptable', 'fail', 'unanswered', 'worst', 'ulps',
        'ulps_unflagged', 'failed_max_ulps'}: 'ulps' summarizes (ulps.Spread) the errors
        of the answers measured, 'ulps_unflagged' those of the unflagged cases among them
        (what --max-ulps grades), 'failed_max_ulps' counts the failures by --max-ulps alone."""
        return {group: row.row() for group, row in sorted(self.families.items())}

    def ulps_total(self, unflagged=False):
        """The summary of every measured answer's error (of the unflagged cases' alone)."""
        return (self.ulps_unflagged if unflagged else self.ulps_all).summary()

    def as_dict(self):
        """The report as plain data (--json; spec/09, 'The JSON report')."""
        return {
            "report_format": REPORT_FORMAT,
            "precision": self.precision, "source": self.source, "ok": self.ok,
            "run_problems": self.run_problems, "interrupted": self.interrupted,
            "stderr": {"bytes": self.stderr_bytes, "tail": self.stderr},
            "suite_version": self.suite_version, "vectors_digest": self.vectors_digest,
            "generator_version": self.generator_version,
            "max_ulps": self.max_ulps,
            "fresh": self.fresh,
            "cases": self.cases, "skipped": self.skipped,
            "left_out": self.left_out.as_dict() if self.left_out else None,
            "families": {group: {**row, "ulps": ulps.as_json(row["ulps"]),
                                 "ulps_unflagged": ulps.as_json(row["ulps_unflagged"]),
                                 "matched_outcomes": _by_index(self.families[group].matched),
                                 "closest_outcomes": _by_index(self.families[group].closest)}
                         for group, row in self.rows().items()},
            "ulps": ulps.as_json(self.ulps_total()),
            "ulps_unflagged": ulps.as_json(self.ulps_total(unflagged=True)),
            "ulps_exact_up_to": ulps.EXACT_UP_TO,
            "output_problems": self.output_problems,
            "digits": self.printing.as_dict() if self.printing else None,
            "diagnoses": [d.as_dict() for d in self.diagnoses],
            "failed": self.failures,
            "failures_kept": self.keep,
            "failures": [{"id": v.case.id, "family": v.case.group, "reason": v.reason,
                          "multiple": _finite(v.multiple), "ulps": _finite(v.ulps),
                          "answer": v.answer.text if v.answer else None, "tags": sorted(v.tags),
                          "input": v.case.input, "line": v.case.line,
                          "outcomes": v.case.results[self.precision],
                          "closest_outcome": _outcome_of(v, self.precision),
                          "reproduce": self.reproduce(v.case.id) if self.reproduce else None}
                         for v in self.failed if v.answer is not None],
        }

    def render(self, worst=3, prog=None):
        """The text report; with `prog` (the command as the user typed it) it ends by saying
        how to print a section it cites (`PROG spec CHAPTER HEADING`)."""
        strict = f", --max-ulps {self.max_ulps:g}" if self.max_ulps is not None else ""
        out = [f"scenery conformance at {self.precision}{strict}: {self.cases} cases "
               f"(suite {self.suite_version}, vectors sha256 {self.vectors_digest[:16]}, "
               f"generator {self.generator_version}), {self.source}"]
        out += [f"  ! {p}" for p in self.run_problems]     # first: what makes the rest moot
        out += stderr_tail(self.stderr, self.stderr_bytes)
        if not self.started:
            return "\n".join(out + ["", self._verdict()]) + "\n"
        out += [f"  {note}" for note in self.notes]
        out += [""] + self._table()
        for d in self.diagnoses:
            out += ["", f"Diagnosis: {d.message}",
                    f"  {d.explained} of the {d.failures} failures are explained by it; their other "
                    f"hints are left out below"]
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
        if not self.ulps_all.exact:
            out.append(f"(past {ulps.EXACT_UP_TO} answers in a row, p99 and median are the upper edges "
                       f"of bins {ulps.BINS_PER_OCTAVE} an octave: at most 1.1 % above the true value)")
        if self.allowed:
            out.append("acceptable answers, by the flag that allows them: "
                       + ", ".join(f"{flag} {n}" for flag, n in
                                   sorted(self.allowed.items(), key=lambda x: (-x[1], x[0]))))
        return out

    def _failures(self, worst):
        """Each failing family's hints and worst cases, by weight (by_weight).  An unanswered
        case has nothing to show but its id (the problems above list them), so a family's
        examples are its answered failures, and the families that failed by unanswered cases
        alone share one line: a program that answered nothing gets that line, not a page per
        family.  The lines, and the first Section a hint cites (None: none)."""
        out, cited = [], None
        only_unanswered = [g for g, row in self.by_weight() if not row.answered_failures]
        if only_unanswered:
            out += ["", f"{len(only_unanswered)} families failed only by cases left unanswered: "
                        f"{name_some(only_unanswered)}"]
        for group, row in self.by_weight():
            if not row.answered_failures:
                continue
            left = f", and {row.unanswered} unanswered" if row.unanswered else ""
            counted = row.failed - row.unanswered       # more than graded: a bulk count's
            if counted > row.answered_failures:
                left += f", the worst of {counted} counted"
            out += ["", f"{group}: {row.answered_failures} failed{left}"]
            counts, unexplained = row.hint_counts(self.carried, self.diagnosed)
            for hint, count in hints.for_counts(group, counts, unexplained, row.answered_failures,
                                                row.flags, row.operation):
                share = f" [{count} of {row.answered_failures}]" if count is not None else ""
                out.append(f"  hint{share}: {hint.text}")
                out.append(f"        see {hint.where}")
                cited = cited or hint.sections[0]
            for v in row.ranked()[:worst]:
                out += case_lines(v, self.precision)
                if self.reproduce:
                    out.append(f"      again:    {self.reproduce(v.case.id)}")
            if row.answered_failures > worst:
                listed = ("lists all" if len(row.kept) == row.answered_failures
                          else f"lists the worst {len(row.kept)}")
                out.append(f"  ... and {row.answered_failures - worst} more (--worst N shows more; "
                           f"--json FILE {listed})")
        return out, cited

    def by_weight(self):
        """[(group, Family)] of the failing families, the most failures first (then by name):
        the order the report shows them in, so that the largest are read first."""
        return sorted(((g, row) for g, row in self.families.items() if row.failed),
                      key=lambda item: (-item[1].failed, item[0]))

    def _verdict(self):
        rows = self.rows()
        failing = [g for g, _ in self.by_weight()]
        counts = (f"{sum(r[PASS] for r in rows.values())} passed, "
                  f"{sum(r[ACCEPTABLE] for r in rows.values())} acceptable, "
                  f"{sum(r[FAIL] for r in rows.values())} failed")
        strict = sum(r["failed_max_ulps"] for r in rows.values())
        if strict:
            counts += f" ({strict} of them within the tolerance, by --max-ulps {self.max_ulps:g})"
        left = f"; {self.left_out.summary()}" if self.left_out else ""
        if self.ok:     # a run narrowed by its options never passes the suite
            return f"PASS on the selected cases: {counts}{left}." if left else f"PASS: {counts}."
        if not self.started:
            return "FAIL: the command could not be started; no case was run."
        if self.interrupted:
            return f"INTERRUPTED: {counts} of the cases answered before Ctrl-C."
        where = f" in {len(failing)} families ({name_some(failing)})" if failing else ""
        problems = f"; {len(self.problems)} problems with the run or its output" if self.problems else ""
        return f"FAIL: {counts}{where}{problems}."


_EXPLAINED = {diagnose.BINARY32: "a binary32 number", diagnose.FIXED_DECIMALS:
              "within the rounding of the decimals printed"}
"""What a failure's reason adds when a diagnosis of the answers as a whole explains it."""


def _by_index(counter):
    """{outcome index as a string (JSON's keys): count}, in index order."""
    return {str(i): n for i, n in sorted(counter.items())}


def _outcome_of(verdict, precision):
    """A failure's closest outcome for JSON: its index in `outcomes`, its result and flags
    (None: the answer is comparable with no outcome — another count or object than all)."""
    if verdict.outcome is None:
        return None
    outcome = verdict.case.results[precision][verdict.outcome]
    return {"index": verdict.outcome, "result": outcome.get("result"), "flags": outcome.get("flags", [])}


def _finite(x):
    """A number for JSON, which has no infinity: 'inf' for one."""
    return x if x is None or math.isfinite(x) else "inf"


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


def case_lines(v, precision):
    """The lines that show one failure: its id and reason, inputs, expected outcome, answer."""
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
    lines.append(f"      answer:   {escape(v.answer.text) if v.answer else '(none)'}")
    if case.flags:
        lines.append(f"      flags:    {', '.join(case.flags)}")
    return lines


def show_input(inputs, precision):
    """A case's inputs, whole, as lines: one, or a scene's ray and then its objects one per line."""
    scene = inputs.get("scene")
    if not isinstance(scene, dict):
        return [show_tree(inputs, precision)]
    rest = {k: v for k, v in inputs.items() if v is not scene}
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
    """One outcome as the report prints it, with the exact values beside the intervals if given
    (its operation's record says how: operations.describe_outcome)."""
    return describe_outcome(case, outcome, lambda e, iv: _within(e, iv, precision), exact)


def show_expected(case, precision):
    """The valid outcome at `precision` — what the reason line compares with — and the exact
    values beside it; the exact answer apart when it differs (two roots merged at the precision)."""
    e = case.expected
    if "error" in e:
        return f"error ({e.get('error')}, argument '{e.get('argument', '?')}')"
    valid = case.results[precision][0]
    if same_answer(case, valid):
        return show_outcome(valid, case, precision, exact_shown(case))
    apart = describe_exact(case, lambda x: show(x, precision))
    return f"{show_outcome(valid, case, precision)} (the exact answer: {apart})"
