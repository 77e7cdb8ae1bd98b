"""tests/check_no_history.py on a constructed repository: it finds commit
hashes, dates and clock times in reference text, and leaves results/,
hexadecimal constants, checksums and plain numbers alone."""
import importlib.util
import os
import subprocess

HERE = os.path.dirname(os.path.abspath(__file__))
spec = importlib.util.spec_from_file_location("check_no_history", os.path.join(HERE, "..", "check_no_history.py"))
check = importlib.util.module_from_spec(spec)
spec.loader.exec_module(check)

# built from pieces, so that this file itself holds no record for the check to find
RECORD = "run on commit " + "1eff" + "ab1 at " + "04:07" + "-05:56 on " + "2026-" + "12-14, and at " + "08:11" + " UTC\n"
CLEAN = ("mask 0x1f2e3d4c5b; sha256 " + "3671165bd52fad36734e0a9136c5bc5ecb225e03988f8c89aa13366a8b53b1c7"
         + "; 20250204; 1234567; deadline; E 5e7; ratio 1.5-3:2\n")


def make_repo(tmp_path):
    root = tmp_path / "repo"
    (root / "doc").mkdir(parents=True)
    (root / "results").mkdir()
    (root / "doc" / "page.md").write_text(CLEAN + RECORD)
    (root / "results" / "PROVENANCE.md").write_text(RECORD)
    subprocess.run(["git", "init", "-q", str(root)], check=True)
    subprocess.run(["git", "-C", str(root), "add", "."], check=True)
    return root


def test_finds_each_kind_once_in_reference_text_only(tmp_path):
    found = check.findings(str(make_repo(tmp_path)))
    # one line of record: each of the three kinds found on it, nothing on the clean line
    assert [f.split(":")[0] for f in found] == ["doc/page.md"] * 3
    assert all(f.split(":")[1] == "2" for f in found)
    kinds = sorted(f.split(": ")[1].split(" '")[0] for f in found)
    assert kinds == ["clock time", "commit hash", "date"]


def test_repository_itself_is_clean():
    assert check.findings(os.path.join(HERE, "..", "..")) == []
