"""Reading and grading the vector files: load them, the Case type, and `grade` — the one
definition of pass, acceptable and fail.

The JSON files (spec/09, "The JSON form") say what is expected; cases.txt
("The flat form") is what the implementation under test reads.  A case is
joined across the two by its id.  An answer passes if it matches the case's
first, `valid`, outcome; it is acceptable if it matches a later one;
otherwise it fails.  The runner, the calibration, the benchmark and the
tests all grade through `grade`.  Standard library only.
"""
import hashlib
import json
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path, PurePosixPath

from .operations import OPERATIONS

FORMAT = "scenery-vectors"
FORMAT_VERSION = 2
FLAT_HEADER = "# scenery-cases 2"
VERSIONS_LINE = "# suite {suite} (CHANGELOG.md), generator {generator}"
"""cases.txt's second line: the versions its header records, so that they can be read
without parsing any JSON."""
BINARY64_ONLY = "# binary64 only"
"""cases.txt's marker line (spec/09, "The flat form"): every case line after the line that
begins with it is graded at binary64 alone; every line before it applies at both precisions."""
DEFAULT_DIR = resources.files(__package__) / "vectors"
"""The vectors this package carries: a directory in the repository or an
installed wheel, a folder inside the archive when run as a zipapp (so it is
read through importlib.resources, never as a plain path)."""
PASS, ACCEPTABLE, FAIL = "pass", "acceptable", "fail"


def matches(outcome, answer, case):
    """Whether `answer` (operations.Answer) matches one `outcome` of `case`: its record's
    `matches` (an error outcome by an error answer alone, any other by the operation's rule)."""
    return OPERATIONS[case.operation].matches(outcome, answer, case)


def grade(answer, outcomes, case, match=matches):
    """(PASS, ACCEPTABLE or FAIL, the outcome matched or None) of `answer`.

    `match(outcome, answer, case)` says whether one outcome is matched; the
    default is the runner's rule for a whole answer line.  The benchmark,
    which grades the closest hit alone, passes its own.
    """
    if match(outcomes[0], answer, case):
        return PASS, outcomes[0]
    for outcome in outcomes[1:]:
        if match(outcome, answer, case):
            return ACCEPTABLE, outcome
    return FAIL, None


class VectorError(Exception):
    """The vector files are missing or do not have the documented form."""


@dataclass
class Case:
    id: str
    file: str              # the JSON file's operation ("errors" for errors.json)
    operation: str         # the flat line's first word: sphere, plane, point_at, scene
    family: str
    flags: list
    comment: str
    input: dict
    expected: dict
    results: dict          # precision -> list of outcomes, the valid one first
    line: str = ""         # the case's line in cases.txt
    model: dict = field(default=None, compare=False, repr=False)
    """Its file's header's tolerance_model: the grade takes its constants (K, u) from it,
    never from the code that grades (a pinned older suite keeps its own)."""

    @classmethod
    def from_document(cls, raw, file, model=None):
        """The Case of one JSON case `raw` of the file of operation `file`, whose header's
        tolerance model is `model`."""
        return cls(id=raw["id"], file=file, operation=raw.get("operation", file),
                   family=raw["family"], flags=list(raw.get("flags", [])),
                   comment=raw.get("comment", ""), input=raw["input"],
                   expected=raw["expected"], results=raw["results"], model=model)

    @property
    def group(self):
        """The row of the report this case is counted in: 'file/family'."""
        return f"{self.file}/{self.family}"


@dataclass
class Suite:
    directory: Path
    cases: dict = field(default_factory=dict)        # id -> Case, in file order
    headers: dict = field(default_factory=dict)      # file operation -> header
    generator_version: str = "?"
    suite_version: str = "?"
    digest: str = ""       # sha256 of the files' sha256sum listing (vectors_digest)

    def flag_meaning(self, flag):
        """The header's description of `flag` (a record: description, effect, section)."""
        for header in self.headers.values():
            if flag in header.get("flags", {}):
                return header["flags"][flag]["description"]
        return None

    def select(self, precision, families=(), flags=()):
        """The cases that apply at `precision`, narrowed to `families` / `flags` if given.

        A family may be named alone ('far-sphere') or with its file
        ('sphere/far-sphere').  Several --family or --flag options widen the
        selection; giving both keeps the cases that match each.
        """
        chosen = []
        for case in self.cases.values():
            if precision not in case.results:
                continue
            if families and case.family not in families and case.group not in families:
                continue
            if flags and not set(case.flags) & set(flags):
                continue
            chosen.append(case)
        return chosen

    def known_families(self):
        return sorted({c.group for c in self.cases.values()})

    def known_flags(self):
        return sorted({f for c in self.cases.values() for f in c.flags})


def vectors_digest(files):
    """The digest of a vector set, {file name: bytes}: the sha256 of the listing
    `sha256sum` prints for the files in name order, so that

        cd DIR && sha256sum $(ls | LC_ALL=C sort) | sha256sum

    recomputes it with standard tools."""
    listing = "".join(f"{hashlib.sha256(files[name]).hexdigest()}  {name}\n" for name in sorted(files))
    return hashlib.sha256(listing.encode()).hexdigest()


def vector_files(directory):
    """{name: bytes} of the vector files in `directory`: every .json and cases.txt."""
    if isinstance(directory, str):
        directory = Path(directory)
    if not directory.is_dir():
        if isinstance(directory, Path) and directory.exists():
            raise VectorError(f"{directory} is not a directory: --vectors takes the directory "
                              f"that holds the vector files")
        raise VectorError(f"no vector directory {directory} (pass --vectors DIR)")
    files = {}
    for entry in sorted(directory.iterdir(), key=lambda e: e.name):
        if entry.name.endswith(".json") or entry.name == "cases.txt":
            try:
                files[entry.name] = entry.read_bytes()
            except OSError as exc:
                raise VectorError(f"cannot read {entry}: {exc}") from None
    if "cases.txt" not in files:
        raise VectorError(f"{directory} has no cases.txt, the flat form of its cases")
    return files


def identify(directory=DEFAULT_DIR):
    """(suite version, generator version, number of cases, digest) of the vectors in
    `directory`, from cases.txt's header and the files' bytes alone: quick, for --version."""
    files = vector_files(directory)
    lines = files["cases.txt"].decode("utf-8", "replace").splitlines()
    versions = dict.fromkeys(("suite", "generator"), "?")
    if len(lines) > 1:
        words = lines[1].replace(",", "").split()
        versions.update({key: words[words.index(key) + 1] for key in versions
                         if key in words[:-1]})
    count = sum(1 for line in lines if line.strip() and not line.startswith("#"))
    return versions["suite"], versions["generator"], count, vectors_digest(files)


def load(directory=DEFAULT_DIR):
    """The suite in `directory` (a path, or an importlib.resources folder): every
    scenery-vectors JSON file and cases.txt."""
    if isinstance(directory, str):
        directory = Path(directory)
    files = vector_files(directory)
    suite = Suite(directory)
    for name, data in files.items():
        if not name.endswith(".json"):
            continue
        path = directory / name
        try:
            document = json.loads(data)
        except ValueError as exc:
            raise VectorError(f"{path}: cannot read it as JSON: {exc}") from None
        if not isinstance(document, dict) or document.get("format") != FORMAT:
            continue  # the schema, or some other file: not vectors
        if document.get("format_version") != FORMAT_VERSION:
            raise VectorError(f"{path}: format_version {document.get('format_version')!r}; "
                              f"this runner reads version {FORMAT_VERSION}")
        _add_file(suite, path, document)
    if not suite.cases:
        raise VectorError(f"{directory} holds no {FORMAT} JSON files")
    _attach_lines(suite, directory / "cases.txt", files["cases.txt"].decode("utf-8", "replace"))
    suite.digest = vectors_digest(files)
    return suite


def _add_file(suite, path, document):
    # the name's stem, not path.stem: a zipfile.Path (the zipapp's vectors) has none before 3.11
    operation = document.get("operation", PurePosixPath(path.name).stem)
    suite.headers[operation] = document
    suite.generator_version = document.get("generator_version", suite.generator_version)
    suite.suite_version = document.get("suite_version", suite.suite_version)
    model = document.get("tolerance_model")
    if not (isinstance(model, dict) and isinstance(model.get("K"), (int, float))
            and isinstance(model.get("u"), dict)):
        raise VectorError(f"{path}: its header's tolerance_model has no K and u: the grade "
                          f"takes its constants from the header")
    for raw in document.get("cases", []):
        try:
            case = Case.from_document(raw, operation, model)
        except (KeyError, TypeError) as exc:
            raise VectorError(f"{path}: a case lacks {exc}") from None
        if case.id in suite.cases:
            raise VectorError(f"{path}: id {case.id} appears twice")
        suite.cases[case.id] = case


def _attach_lines(suite, path, text):
    lines = text.splitlines()
    if not lines or not lines[0].startswith(FLAT_HEADER):
        raise VectorError(f"{path}: the first line must be '{FLAT_HEADER}'")
    for number, line in enumerate(lines, 1):
        if not line.strip() or line.startswith("#"):
            continue
        words = line.split()
        if len(words) < 2 or words[1] not in suite.cases:
            raise VectorError(f"{path}:{number}: no JSON case for this line: {line[:80]}")
        case = suite.cases[words[1]]
        case.operation, case.line = words[0], line
    missing = [c.id for c in suite.cases.values() if not c.line]
    if missing:
        raise VectorError(f"{path}: no flat line for {len(missing)} cases, e.g. {missing[0]}")
