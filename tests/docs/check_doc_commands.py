#!/usr/bin/env python3
"""Runs the commands of a docs page as written, and checks what they print.

    check_doc_commands.py PAGE.md BIN_DIR SOURCE_DIR SCRATCH

In every ```console block of PAGE, a line starting with "$ " is a command
(a trailing backslash continues it); the lines after it, up to the next
command, are its expected output. Each command runs with bash in SCRATCH
(one folder for the whole page, so files carry over from command to
command; `data` there links to SOURCE_DIR/data), with BIN_DIR first on PATH
and /usr/bin next. A command must exit 0 unless it ends with "# exit N".
Its expected lines must appear, in order, among the lines it printed
(standard output and error together), after white space is collapsed and
numbers with exactly three decimals (the table's millisecond columns) are
masked; a line "…" stands for lines the page leaves out. ```text blocks are
shown, not checked (output that depends on timing).

On failure: the page, the command's line in it, what was expected and what
came, and the command to rerun.
"""
import os
import re
import shutil
import subprocess
import sys

MILLIS = re.compile(r"(?<![\d.])\d+\.\d{3}(?![\d.])")
EXIT = re.compile(r"\s+# exit (\d+)\s*$")


def normal(line):
    return MILLIS.sub("#", " ".join(line.split()))


def commands_of(page):
    """[(line number, command, expected exit, [expected lines])]"""
    out = []
    in_console = False
    pending = None
    lines = open(page, encoding="utf-8").read().splitlines()
    k = 0
    while k < len(lines):
        line = lines[k]
        k += 1
        if line.startswith("```"):
            if in_console:
                in_console = False
                if pending:
                    out.append(pending)
                pending = None
            else:
                in_console = line.strip() == "```console"
            continue
        if not in_console:
            continue
        if line.startswith("$ "):
            if pending:
                out.append(pending)
            number = k
            command = line[2:]
            while command.endswith("\\") and k < len(lines):
                command = command + "\n" + lines[k]  # bash reads the backslash-newline as one line
                k += 1
            code = 0
            m = EXIT.search(command)
            if m:
                code = int(m.group(1))
                command = command[: m.start()]
            pending = (number, command, code, [])
        elif pending is not None:
            pending[3].append(line)
    return out


def main():
    page, bin_dir, source_dir, scratch = (os.path.abspath(a) for a in sys.argv[1:5])
    shutil.rmtree(scratch, ignore_errors=True)
    os.makedirs(scratch)
    os.symlink(os.path.join(source_dir, "data"), os.path.join(scratch, "data"))
    env = dict(os.environ)
    env["PATH"] = bin_dir + ":/usr/bin:" + env.get("PATH", "")
    env.pop("COBA", None)
    commands = commands_of(page)
    if not commands:
        print(f"{page}: no ```console command found")
        return 1
    failures = 0
    for number, command, code, expected in commands:
        run = subprocess.run(["bash", "-c", command], cwd=scratch, env=env, stdout=subprocess.PIPE,
                             stderr=subprocess.STDOUT, text=True, timeout=600)
        got = [normal(l) for l in run.stdout.splitlines()]
        problems = []
        if run.returncode != code:
            problems.append(f"exit {run.returncode}, expected {code}")
        at = 0
        for want in expected:
            if want.strip() in ("…", ""):
                continue
            w = normal(want)
            while at < len(got) and got[at] != w:
                at += 1
            if at == len(got):
                problems.append(f"expected the line\n    {want}\n  (in order) in the output")
                break
            at += 1
        if problems:
            failures += 1
            print(f"{page}:{number}: $ {command}")
            for p in problems:
                print("  " + p)
            print("  output was:\n" + "\n".join("    " + l for l in run.stdout.splitlines()))
    print(f"{page}: {len(commands)} commands, {failures} failed")
    if failures:
        print(f"rerun: /usr/bin/python3 {' '.join(sys.argv)}")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
