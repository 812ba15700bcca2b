"""campaign/provenance.py: the tool's commit, the dependencies' versions, the binary's bytes; null, never
an error, where one cannot be read."""

from __future__ import annotations

import hashlib
import re
import shutil
import subprocess

import pytest

from campaign import provenance as P

from ..conftest import ROOT


@pytest.mark.skipif(shutil.which("git") is None or not (ROOT / ".git").exists(), reason="not a git checkout")
def test_a_checkout_records_its_commit_and_whether_it_is_dirty():
    rec = P.tool_commit()
    head = subprocess.run(["git", "rev-parse", "HEAD"], cwd=ROOT, capture_output=True, text=True).stdout.strip()
    assert rec["campaign_commit"] == head and isinstance(rec["campaign_dirty"], bool)


def test_a_folder_git_does_not_track_records_no_commit(tmp_path):
    (tmp_path / "__init__.py").write_text("")
    assert P.tool_commit(tmp_path) == {"campaign_commit": None, "campaign_dirty": None}


def test_without_git_the_commit_is_null(monkeypatch):
    monkeypatch.setenv("PATH", "/nonexistent")
    assert P.tool_commit() == {"campaign_commit": None, "campaign_dirty": None}


def test_dependency_versions_name_each_and_null_the_absent():
    versions = P.dependency_versions((*P.DEPENDENCIES, "no-such-distribution-here"))
    assert set(P.DEPENDENCIES) <= set(versions) and versions["no-such-distribution-here"] is None
    assert all(re.match(r"\d+\.", versions[name]) for name in P.DEPENDENCIES)


def test_the_binary_record_hashes_the_resolved_file(tmp_path):
    real = tmp_path / "real"
    real.write_bytes(b"not really liggghts")
    (tmp_path / "link").symlink_to(real)
    rec = P.binary_record(str(tmp_path / "link"))
    assert rec["binary_path"] == str(real) and rec["binary_sha256"] == hashlib.sha256(b"not really liggghts").hexdigest()
    assert P.sha256_of(tmp_path / "missing") is None


def test_the_package_version_is_nulled_where_dpkg_cannot_tell(monkeypatch):
    monkeypatch.setattr(P, "DEBIAN_PACKAGE", "no-such-package-here")
    assert P.binary_record("/bin/sh")["binary_package_version"] is None
