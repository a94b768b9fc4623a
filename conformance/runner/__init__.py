"""The language-neutral runner: feed the flat cases to an implementation, grade its answers.

`python -m conformance run --precision binary32 -- CMD ...` and
`python -m conformance grade --precision binary32 RESULTS` (spec/11).
"""
