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
    assert "\rvectors: 1/3 cases  33%, " in drawn
    assert drawn.endswith("\r") and drawn.split("\r")[-2].strip() == ""     # the last drawing is blank


def test_an_iterable_is_iterated_whole_and_counted():
    screen = Terminal()
    assert list(progress(range(4), "soak", "case", stream=screen)) == [0, 1, 2, 3]
    assert "soak: 1/4 cases" in screen.getvalue() and screen.getvalue().split("\r")[-2].strip() == ""


def test_nothing_is_written_to_a_pipe_or_when_disabled():
    for stream, enabled in ((io.StringIO(), True), (Terminal(), False)):
        with progress(2, "vectors", stream=stream, enabled=enabled) as bar:
            bar.update(2)
        assert list(progress(iter("ab"), stream=stream, enabled=enabled)) == ["a", "b"]
        assert stream.getvalue() == ""
