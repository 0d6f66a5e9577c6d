"""The commands the documentation shows stay true: every `claydem run|check|calibrate|plot`
line of README.md and docs/*.md names files that exist (scenarios pass `claydem check`) and
options that the command accepts; every examples/ script it names exists; the Python module
names of docs/python.md's reference table exist."""
import glob
import os
import re
import subprocess

import claydem


def doc_files(src):
    return [os.path.join(src, "README.md")] + sorted(glob.glob(os.path.join(src, "docs", "*.md")))


COMMAND = re.compile(r"(?:\./build/)?claydem (run|check|calibrate|plot)((?: [^\s`|#]+)*)")


def test_documented_commands_are_valid(src):
    binary = os.path.join(src, "build", "claydem")
    if "CLAYDEM_BINARY" in os.environ:
        binary = os.environ["CLAYDEM_BINARY"]
    helps = {sub: subprocess.run([binary, sub, "--help"], capture_output=True, text=True).stdout
             for sub in ("run", "check", "calibrate", "plot")}
    checked_files, checked_options = set(), set()
    for doc in doc_files(src):
        with open(doc) as f:
            text = f.read()
        for sub, rest in COMMAND.findall(text):
            for tok in rest.split():
                if tok.startswith("--"):
                    assert tok in helps[sub], f"{doc}: 'claydem {sub} {rest}': {tok} is not an option"
                    checked_options.add(tok)
                elif tok.endswith(".toml") and "/" in tok and tok.upper() != tok:
                    path = os.path.join(src, tok)
                    if any(ch in tok for ch in "<>[]") or "RULE" in tok or tok.startswith("my_"):
                        continue
                    # no absolute machine path in the docs (a scratch file that a doc's
                    # command line writes first is named without a folder)
                    assert not os.path.isabs(tok), f"{doc}: 'claydem {sub} {rest}': absolute path {tok}"
                    assert os.path.exists(path), f"{doc}: {tok} does not exist"
                    checked_files.add(tok)
                    if sub in ("run", "check") and "calibration/" not in tok:
                        r = subprocess.run([binary, "check", path], capture_output=True, text=True)
                        assert r.returncode == 0, f"{doc}: {tok}: {r.stderr}"
    assert len(checked_files) >= 6 and len(checked_options) >= 6, (checked_files, checked_options)


def test_documented_examples_exist(src):
    for doc in doc_files(src):
        with open(doc) as f:
            for name in re.findall(r"examples/([a-z_]+\.py)", f.read()):
                assert os.path.exists(os.path.join(src, "examples", name)), f"{doc}: examples/{name}"


def test_python_reference_names_exist(src):
    with open(os.path.join(src, "docs", "python.md")) as f:
        text = f.read()
    for name in set(re.findall(r"`claydem\.([A-Za-z_]+)", text)):
        assert hasattr(claydem, name), f"claydem.{name} in docs/python.md"
    for name in set(re.findall(r"`Model\.([A-Za-z_]+)", text)) | set(re.findall(r"`\.([a-z_]+)`", text)):
        assert hasattr(claydem.Model, name), f"Model.{name} in docs/python.md"
