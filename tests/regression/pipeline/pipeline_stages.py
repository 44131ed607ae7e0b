"""What the end-to-end pipeline tests share (run_pipeline.py, run_vajont.py): their command
line, a fresh variant of a shipped case in the work folder, and a stage that must succeed.

    ARGS: --slidewave EXE --repo SOURCE_DIR --work SCRATCH_DIR
"""
import argparse
import os
import shutil
import subprocess
import sys


def arguments():
    p = argparse.ArgumentParser()
    p.add_argument("--slidewave", required=True)
    p.add_argument("--repo", required=True)
    p.add_argument("--work", required=True)
    return p.parse_args()


def fresh_variant(a, case_name, overrides):
    """An empty work folder holding cases/CASE_NAME/case.toml with `overrides` (case_variant.py)."""
    shutil.rmtree(a.work, ignore_errors=True)
    os.makedirs(a.work)
    case = os.path.join(a.work, "case.toml")
    subprocess.run([sys.executable, os.path.join(a.repo, "scripts", "case_variant.py"),
                    os.path.join(a.repo, "cases", case_name, "case.toml"), case, *overrides], check=True)
    return case


def stage(exe, name, case, extra=()):
    """`slidewave NAME CASE`, ending the test with its output when it fails."""
    command = [exe, name, "--progress=never", "--overwrite", *extra, case]
    result = subprocess.run(command, capture_output=True, text=True)
    if result.returncode != 0:
        sys.exit(f"FAIL: {' '.join(command)} exited {result.returncode}\n{result.stdout}\n{result.stderr}")
