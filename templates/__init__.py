"""The deck and job templates, installed as the package data `campaign.templates`.

This folder stays at the top of the checkout, where users edit the decks; pyproject.toml maps it into the
package (`[tool.setuptools.package-dir]`), so a wheel carries it as campaign/templates/ and an editable
install finds it here. The file exists so that both are a regular package importlib.resources can read.
"""
