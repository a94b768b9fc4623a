"""conformance/progress.py: a progress line on a terminal, nothing anywhere else."""
import io

from conformance.progress import progress


class Terminal(io.StringIO):
    def isatty(self):
        return True


def test_a_count_is_drawn_on_a_terminal_and_erased_at_the_end():
    screen = Terminal()
    with progress(3, "vectors", "case", stream=screen) as bar:
        bar.update(1)
        bar.update(2)
    drawn = screen.getvalue()
    assert "\r1/3 cases  33%, " in drawn and "cases/s  vectors " in drawn
    assert drawn.endswith("\r") and drawn.split("\r")[-2].strip() == ""     # the last drawing is blank


def test_an_iterable_is_iterated_whole_and_counted():
    screen = Terminal()
    assert list(progress(range(4), "soak", "case", stream=screen)) == [0, 1, 2, 3]
    assert "\r1/4 cases" in screen.getvalue() and "  soak " in screen.getvalue() and screen.getvalue().split("\r")[-2].strip() == ""


def test_nothing_is_written_to_a_pipe_or_when_disabled():
    for stream, enabled in ((io.StringIO(), True), (Terminal(), False)):
        with progress(2, "vectors", stream=stream, enabled=enabled) as bar:
            bar.update(2)
        assert list(progress(iter("ab"), stream=stream, enabled=enabled)) == ["a", "b"]
        assert stream.getvalue() == ""


class AsciiTerminal(Terminal):
    encoding = "ascii"          # a stream under LC_ALL=C without Python's UTF-8 mode


def drawings(screen):
    return [d for d in screen.getvalue().split("\r") if d.strip()]


def test_the_count_leads_and_a_long_label_is_cut_in_its_middle_to_fit(monkeypatch):
    """At 40 columns and a label of 200 characters the line still shows the count first, its
    label's start and end (the driver's name), and never reaches the last column."""
    label = "/home/user/" + "deep/" * 36 + "build/Release/driver"
    assert len(label) >= 200
    for columns in (40, 80, 120):
        monkeypatch.setenv("COLUMNS", str(columns))
        screen = Terminal()
        with progress(12, label, "answer", stream=screen) as bar:
            bar.update(3)
        line = drawings(screen)[0]
        assert len(line) == columns - 1 and line.startswith("3/12 answers  25%, ")
        if columns == 40:       # the rate (of a test: millions a second) may leave no room
            continue
        shown = line.split("answers/s", 1)[1].strip()
        assert "..." in shown and label.endswith(shown.split("...")[1])
        assert label.startswith(shown.split("...")[0])
        assert shown.split("...")[1].endswith("Release/driver")
    monkeypatch.setenv("COLUMNS", "300")
    screen = Terminal()
    with progress(12, label, "answer", stream=screen) as bar:
        bar.update(3)
    assert drawings(screen)[0].rstrip().endswith("answers/s  " + label)     # wide: whole


def test_a_terminal_too_narrow_for_a_label_still_gets_the_count(monkeypatch):
    monkeypatch.setenv("COLUMNS", "20")
    screen = Terminal()
    with progress(12, "./driver", "answer", stream=screen) as bar:
        bar.update(3)
    assert drawings(screen)[0] == "3/12 answers  25%, "[:19]


def test_a_label_the_locale_cannot_encode_is_measured_as_written(monkeypatch):
    """Under LC_ALL=C a character the stream cannot encode is drawn as '?', one column, so the
    line is as wide as it was measured; under UTF-8 it is drawn as it is."""
    monkeypatch.setenv("COLUMNS", "60")
    for screen, shown in ((AsciiTerminal(), "./d?riv?r"),
                          (Terminal(), "./d\u00e9riv\u00e9r")):
        with progress(5, "./d\u00e9riv\u00e9r", "case", stream=screen) as bar:
            bar.update(1)
        line = drawings(screen)[0]
        line.encode(getattr(screen, "encoding", None) or "utf-8")
        assert len(line) == 59 and line.rstrip().endswith("cases/s  " + shown)
