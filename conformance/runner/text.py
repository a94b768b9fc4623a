"""The implementation's output as text: its encoding told from its first bytes, and a line of
it shown so that what a terminal hides is seen.

The protocol's answers are ASCII (spec/09, "The answer protocol"), and UTF-8
is read.  Two other forms come from tools, not from a driver's author: a
UTF-8 byte-order mark (U+FEFF, which Windows editors and .NET's UTF-8
encoder put first) and UTF-16 (what PowerShell's `>` writes).  Either would
make the first id, or every line, look right on screen and match nothing.
Both are unambiguous, so they are decoded and the answers graded — the mark
left out, UTF-16 read as UTF-16 — and the report says what was found as a
problem with the output: the file still is not what the protocol asks for,
and another reader of it would fail.  Bytes that are no UTF-8 are kept as
`\\xNN` escapes, and any character a terminal would not show (a control, a
mark, a NUL) is shown escaped in the report's examples.
"""
import codecs

BOM_UTF8 = codecs.BOM_UTF8
HEAD = 64       # bytes looked at to tell UTF-16 without a byte-order mark

UTF8_BOM_FOUND = ("the output starts with a UTF-8 byte-order mark (U+FEFF; Windows tools add it): "
                  "it was left out and the answers after it graded; write the answers without it")
UTF16_FOUND = ("the output looks like UTF-16{how} (PowerShell's `>` writes it): it was read as "
               "UTF-16 and graded; write ASCII or UTF-8 instead (PowerShell: `| Out-File "
               "-Encoding ascii FILE`, or pipe the driver's output straight to the checker)")


def detect(head):
    """(codec, what was found or None) for output that begins with the bytes `head` (its
    first HEAD bytes, or all of it if shorter)."""
    if head.startswith(BOM_UTF8):
        return "utf-8-sig", UTF8_BOM_FOUND
    if head.startswith((codecs.BOM_UTF16_LE, codecs.BOM_UTF16_BE)):
        return "utf-16", UTF16_FOUND.format(how=" with a byte-order mark")
    pairs = len(head) // 2
    if pairs >= 2:      # ASCII in UTF-16: every other byte is 0, on the one side
        odd, even = head[1:2 * pairs:2], head[0:2 * pairs:2]
        if odd.count(0) == pairs and even.count(0) == 0:
            return "utf-16-le", UTF16_FOUND.format(how=" (little-endian, no byte-order mark)")
        if even.count(0) == pairs and odd.count(0) == 0:
            return "utf-16-be", UTF16_FOUND.format(how=" (big-endian, no byte-order mark)")
    return "utf-8", None


class Decoder:
    """Bytes in, text out, block by block: the codec told (detect) from the first HEAD bytes,
    held back until that many have come or the output ends.  `found`: what detect said."""

    def __init__(self):
        self.head, self.decoder, self.found = b"", None, None

    def decode(self, block, final=False):
        if self.decoder is None:
            self.head += block
            if len(self.head) < HEAD and not final:
                return ""
            codec, self.found = detect(self.head[:HEAD])
            self.decoder = codecs.getincrementaldecoder(codec)(errors="backslashreplace")
            block, self.head = self.head, b""
        return self.decoder.decode(block, final)


def decode(data):
    """(text, what was found or None) of a whole output `data` (a results file)."""
    decoder = Decoder()
    return decoder.decode(data, final=True), decoder.found


def escape(text):
    """`text` with each character a terminal would not show as itself (a control, U+FEFF, a
    NUL) as a Python escape: '\\ufeffsphere/x' is not mistaken for 'sphere/x'."""
    return "".join(c if c.isprintable() else c.encode("unicode_escape").decode("ascii")
                   for c in text)
