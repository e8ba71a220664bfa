#!/usr/bin/env python3
"""Runs docs/distributed.md's examples as written and checks what they make.

    check_distributed_doc.py PAGE.md BIN_DIR PYTHON_DIR SCRATCH

- "A Slurm job array": its first sh block is the script it names in its
  first comment line, its second is run by bash, with a stand-in sbatch
  (tests/docs/fake-slurm) that runs the array's tasks at once;
- "GNU parallel": its sh block is run by bash (GNU parallel from Debian);
- "Dask": its python block is the module it names, run by /usr/bin/python3
  with PYTHON_DIR (the build's python/) on PYTHONPATH.
Each in a fresh folder under SCRATCH, BIN_DIR (coba) first on PATH. Then
the merged CSV of each gap study must equal, but for the seconds column,
the CSV of the same study run at once by `coba gap`, and every file the
page says is written must exist. On failure: what ran, what it printed."""
import os
import pathlib
import re
import shutil
import subprocess
import sys

FAKE_SLURM = pathlib.Path(__file__).resolve().parent / "fake-slurm"


def sections(page):
    """{heading: [(language, text)]} of the page's level-2 sections."""
    out = {}
    heading = None
    block = None
    for line in page.read_text(encoding="utf-8").splitlines():
        if block is not None:
            if line.startswith("```"):
                out.setdefault(heading, []).append(tuple(block))
                block = None
            else:
                block[1] += line + "\n"
        elif line.startswith("```"):
            block = [line[3:].strip(), ""]
        elif line.startswith("## "):
            heading = line[3:].strip()
    return out


def run(command, cwd, env, what):
    done = subprocess.run(command, cwd=cwd, env=env, capture_output=True, text=True, check=False)
    if done.returncode != 0:
        sys.stderr.write(f"FAILED: {what} exited {done.returncode}\n--- stdout\n{done.stdout}\n--- stderr\n{done.stderr}\n")
        sys.exit(1)
    return done


def without_seconds(path):
    return [line.rsplit(",", 1)[0] for line in pathlib.Path(path).read_text().splitlines()]


def expect_files(folder, names, what):
    missing = [n for n in names if not (folder / n).exists()]
    if missing:
        sys.stderr.write(f"FAILED: {what}: not written: {', '.join(missing)}\n")
        sys.exit(1)


def same_as_one_run(folder, csv, count, env, what):
    single = folder / "single.csv"
    run(["coba", "gap", "--count", str(count), "--seed", "1", "--csv", str(single)], folder, env, f"{what}: coba gap")
    if without_seconds(folder / csv) != without_seconds(single):
        sys.stderr.write(f"FAILED: {what}: {csv} differs from the single run's CSV\n")
        sys.exit(1)


def main(page, bin_dir, python_dir, scratch):
    page, scratch = pathlib.Path(page), pathlib.Path(scratch)
    shutil.rmtree(scratch, ignore_errors=True)
    env = dict(os.environ, PATH=os.pathsep.join([bin_dir, str(FAKE_SLURM), "/usr/bin", "/bin"]),
               PYTHONPATH=python_dir)
    blocks = sections(page)

    slurm = scratch / "slurm"
    slurm.mkdir(parents=True)
    (script_lang, script), (_, submit) = blocks["A Slurm job array"][:2]
    name = re.match(r"#!/bin/sh\n# ([\w.-]+):", script).group(1)
    (slurm / name).write_text(script)
    run(["bash", "-e", "-c", submit], slurm, env, "the Slurm example")
    expect_files(slurm, ["gap.csv", "gap.svg", "gap.txt"] + [f"shards/gap-{k}.json" for k in range(1, 9)], "Slurm")
    same_as_one_run(slurm, "gap.csv", 20000, env, "Slurm")

    gnu = scratch / "parallel"
    gnu.mkdir()
    ((_, lines),) = [b for b in blocks["GNU parallel"] if b[0] == "sh"]
    run(["bash", "-e", "-c", lines], gnu, env, "the GNU parallel example")
    expect_files(gnu, ["gap.csv", "gap.svg", "sweep/fig6.csv", "sweep/fig6.gp"], "GNU parallel")
    same_as_one_run(gnu, "gap.csv", 10000, env, "GNU parallel")

    dask = scratch / "dask"
    dask.mkdir()
    ((_, module),) = [b for b in blocks["Dask"] if b[0] == "python"]
    name = re.match(r"# ([\w.-]+\.py):", module).group(1)
    (dask / name).write_text(module)
    printed = run(["/usr/bin/python3", name], dask, env, "the Dask example")
    expect_files(dask, ["gap.csv"], "Dask")
    rows = (dask / "gap.csv").read_text().splitlines()
    if len(rows) != 1 + 20000 * 3 or "mine" not in printed.stdout:
        sys.stderr.write(f"FAILED: Dask: {len(rows)} CSV lines, expected {1 + 20000 * 3}\n{printed.stdout}")
        sys.exit(1)
    print("docs/distributed.md: the Slurm, GNU parallel and Dask examples ran as written")


if __name__ == "__main__":
    if len(sys.argv) != 5:
        sys.exit(__doc__)
    main(*sys.argv[1:])
