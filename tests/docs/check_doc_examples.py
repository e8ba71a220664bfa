#!/usr/bin/python3
"""Every JSON example in docs/ is checked, so that what a newcomer copies works.

A JSON example is a ```json block, or any fenced block that starts with { or [.
Each must be preceded by a comment saying what it is:
  <!-- example: instance ... -->             `coba check` must accept it (exit 0)
  <!-- example: allocation of FILE.md ... --> `coba verify` must accept it for
                                               the first instance example of FILE.md
  <!-- example: fragment ... -->             a piece of a document: JSON without
                                               repeated keys
An example without such a comment fails the test.

usage: check_doc_examples.py DOCS_DIR COBA_EXE SCRATCH_DIR
"""
import json
import os
import re
import subprocess
import sys

FENCE = re.compile(r"^```(\w*)\s*$")
NOTE = re.compile(r"^<!--\s*example:\s*(instance|fragment|allocation of (\S+))\b.*-->\s*$")


def no_repeated_keys(pairs):
    seen = set()
    for key, _ in pairs:
        if key in seen:
            raise ValueError(f'the key "{key}" appears twice in one object')
        seen.add(key)
    return dict(pairs)


def examples(path):
    """(line, kind, allocation_of, text) for each JSON example of one file."""
    lines = open(path, encoding="utf-8").read().split("\n")
    out = []
    k = 0
    while k < len(lines):
        m = FENCE.match(lines[k])
        if not m:
            k += 1
            continue
        lang, start = m.group(1), k
        k += 1
        body = []
        while k < len(lines) and not lines[k].startswith("```"):
            body.append(lines[k])
            k += 1
        k += 1
        text = "\n".join(body)
        if lang != "json" and not text.lstrip().startswith(("{", "[")):
            continue
        before = start - 1
        while before >= 0 and not lines[before].strip():
            before -= 1
        note = NOTE.match(lines[before]) if before >= 0 else None
        kind = None if note is None else note.group(1).split()[0]
        out.append((start + 1, kind, note.group(2) if note else None, text))
    return out


def main():
    docs, coba, scratch = sys.argv[1], sys.argv[2], sys.argv[3]
    os.makedirs(scratch, exist_ok=True)
    found = {}
    for name in sorted(os.listdir(docs)):
        if name.endswith(".md"):
            found[name] = examples(os.path.join(docs, name))
    failures = []
    checked = 0

    def run(args, where):
        r = subprocess.run([coba] + args, capture_output=True, text=True)
        if r.returncode != 0:
            failures.append(f"{where}: `coba {' '.join(args)}` exited {r.returncode}:\n{r.stdout}{r.stderr}")

    def write(text, tag):
        path = os.path.join(scratch, tag + ".json")
        with open(path, "w", encoding="utf-8") as f:
            f.write(text)
        return path

    for name, blocks in found.items():
        for line, kind, of, text in blocks:
            where = f"docs/{name}:{line}"
            try:
                json.loads(text, object_pairs_hook=no_repeated_keys)
            except ValueError as e:
                failures.append(f"{where}: not valid JSON: {e}")
                continue
            tag = f"{name[:-3]}-{line}"
            if kind is None:
                failures.append(f"{where}: a JSON example without an <!-- example: ... --> comment saying how to check it")
            elif kind == "instance":
                run(["check", write(text, tag)], where)
            elif kind == "allocation":
                instances = [t for (_, k, _, t) in found.get(of, []) if k == "instance"]
                if not instances:
                    failures.append(f"{where}: docs/{of} has no instance example to verify this allocation against")
                    continue
                run(["verify", write(instances[0], tag + "-instance"), write(text, tag)], where)
            checked += 1
    if checked == 0:
        failures.append("no JSON example found under " + docs)
    for f in failures:
        print("FAIL " + f)
    print(f"{checked} JSON examples checked, {len(failures)} failures")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
