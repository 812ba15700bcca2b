"""`python -m analysis.observables`: the README's splash definitions block, as `make docs` splices it."""

from . import definitions_markdown

print(definitions_markdown(), end="")
