"""`python -m analysis.observables`: the splash definitions block of docs/guide/splash_definitions.md, as `make docs` splices it."""

from . import definitions_markdown

print(definitions_markdown(), end="")
