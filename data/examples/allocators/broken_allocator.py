#!/usr/bin/env python3
"""A deliberately broken allocator, for testing `coba gap --method NAME=cmd:...`.

    broken_allocator.py [INSTANCE [OUTPUT]]     (the arguments of greedy_auction.py)

It is greedy_auction.py (imported from this folder), except that it misbehaves
on instances with certain *structural* features, never on the seed. The
features are looked for in the instance document as given, in this order, and
the first one present decides:

  1. hang       an Allen constraint whose relation set has at least 10 distinct
                basic relations: sleeps forever              (coba gap: timeout)
  2. crash      at least 2 interval-point constraints in the tree: kills itself
                with SIGSEGV                                 (crash, SIGSEGV)
  3. memory     at least 3 entries in auction.reserve: allocates 64 MiB blocks,
                up to 4 GiB                                  (oom, under --method-memory)
  4. malformed  an interval-point constraint on an absolute `time`: writes the
                first half of the greedy's allocation (or of a stub when the
                greedy refuses) and exits 0                  (malformed)
  5. invalid    an Allen constraint whose relation set contains "=", and the
                greedy allocates: its allocation with the awards under one
                constrained node moved so that `coba verify` rejects it (invalid)
  otherwise     the greedy's answer                          (valid, or a refusal)

Each feature is the presence of something that shrinking (deleting subtrees,
robots, constraints, milestones, windows, bids, reserves) can remove but never
create: a misbehaviour persists while what triggers it is kept, and a smaller
instance never turns into one of the behaviours listed before it.

Behaviour 3 without an address-space limit stops at 4 GiB (really allocated)
and exits 1 with "out of memory: ..." on stderr. Behaviour 5 moves every award
under the first child of the first Allen constraint above the cut that a move
can break by at least one time unit (before, after, during, contains, overlaps,
overlapped-by: whichever the set excludes); when none can be, it moves the first
award 10 before its earliest start instead. Either way `coba verify` says INVALID.
Behaviour 2 sets RLIMIT_CORE to 0 first (no core files in coba's folder).

/bin/sh (dash) does not exec a lone command: run it as
`--method broken=cmd:'exec python3 data/examples/allocators/broken_allocator.py {instance} {output}'`
so that the SIGSEGV reaches coba as a signal (without `exec`, dash reports it as
exit status 139 and prints "Segmentation fault" on stderr).

Seeds, with `coba gen --seed S` and the default generator options (no option
but --seed; measured with this file's greedy_auction.py), seeds 1..40:

  outcome            seeds 1..30 (`coba gap --count 30 --seed 1`)   31..40
  timeout (hang)     7, 25                                          32
  crash (SIGSEGV)    2, 8                                           -
  oom                9, 19, 30                                      39
  malformed          4, 10, 13, 18                                  31, 33, 40
  invalid            3, 5, 6, 12, 14, 29                            36
  valid              16, 20, 22, 28                                 35, 37, 38
  refused            1, 11, 15, 17, 21, 23, 24, 26, 27              34 (robot-conflict)
                     (all candidate-absent)

So `coba gap --count 20 --seed 1` already meets every behaviour (timeout 7;
crash 2, 8; oom 9, 19; malformed 4, 10, 13, 18; invalid 3, 5, 6, 12, 14;
valid 16, 20). oom needs --method-memory (512M was used); without it seeds 9,
19, 30, 39 really allocate 4 GiB and end as a refusal ("out of memory: ...").
"""

import json
import os
import resource
import signal
import sys
import time

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import greedy_auction as greedy  # noqa: E402

ALIAS = {"b": "<", "bi": ">"}


def constraints(doc):
    for node in doc["tree"]["nodes"]:
        for c in node.get("constraints", []):
            yield node, c


def points(doc):
    for node in doc["tree"]["nodes"]:
        for p in node.get("point_constraints", []):
            yield node, p


def trigger(doc):
    """The misbehaviour this instance calls for, or None."""
    if any(len({ALIAS.get(r, r) for r in c["relation"]}) >= 10 for _, c in constraints(doc)):
        return "hang"
    if sum(1 for _ in points(doc)) >= 2:
        return "crash"
    if len(doc.get("auction", {}).get("reserve", [])) >= 3:
        return "oom"
    if any("time" in p for _, p in points(doc)):
        return "malformed"
    if any("=" in c["relation"] for _, c in constraints(doc)):
        return "invalid"
    return None


def write(args, text):
    if len(args) == 2:
        with open(args[1], "w", encoding="utf-8") as f:
            f.write(text)
    else:
        sys.stdout.write(text)
        sys.stdout.flush()


# --------------------------------------------------------------------------- behaviour 5

def intervals(inst, awards):
    """node -> (start, end) for every node on or above the cut of `awards`."""
    by_node = {a["node"]: a for a in awards}
    out = {}

    def duration(a):
        if a.get("reserve"):
            return inst.reserve[a["node"]][1]
        return [b for b in inst.bids[a["node"]] if b[1] == a["robot"]][0][2]

    def visit(nid):
        node = inst.nodes[nid]
        if nid in by_node:
            a = by_node[nid]
            out[nid] = (a["start"], a["start"] + duration(a))
        elif node["kind"] == "AND":
            for c in node["children"]:
                visit(c)
            out[nid] = (min(out[c][0] for c in node["children"]), max(out[c][1] for c in node["children"]))
        else:
            live = [c for c in node["children"] if has_award(inst, c, by_node)]
            visit(live[0])
            out[nid] = out[live[0]]
        return out[nid]

    visit(inst.root)
    return out


def has_award(inst, nid, by_node):
    stack = [nid]
    while stack:
        n = stack.pop()
        if n in by_node:
            return True
        stack.extend(inst.nodes[n]["children"])
    return False


def strict_relation(x, y):
    """The basic relation of x to y when every endpoint pair is at least 0.5 apart, else None."""
    pts = [(x[0], y[0]), (x[0], y[1]), (x[1], y[0]), (x[1], y[1])]
    if any(abs(a - b) < 0.5 for a, b in pts):
        return None
    xs, xe = x
    ys, ye = y
    if xe < ys:
        return "<"
    if ye < xs:
        return ">"
    if ys < xs and xe < ye:
        return "d"
    if xs < ys and ye < xe:
        return "di"
    if xs < ys < xe < ye:
        return "o"
    if ys < xs < ye < xe:
        return "oi"
    return None


def break_times(inst, doc):
    """Move awards so that `coba verify` must reject the allocation."""
    awards = doc["awards"]
    by_node = {a["node"]: a for a in awards}
    iv = intervals(inst, awards)
    for nid in greedy.preorder(inst):
        node = inst.nodes[nid]
        if nid not in iv or nid in by_node or node["kind"] != "AND":
            continue
        for first, second, rel in node["constraints"]:
            (xs, xe), (ys, ye) = iv[first], iv[second]
            lx, ly = xe - xs, ye - ys
            for start in (ys - 1 - lx, ye + 1, ys + 1, ys - 1, ys - lx / 2, ye - lx / 2):
                r = strict_relation((start, start + lx), (ys, ye))
                if r is None or r in rel:
                    continue
                shift = start - xs
                for a in awards:
                    if a["node"] == first or is_under(inst, a["node"], first):
                        a["start"] += shift
                return doc
    awards[0]["start"] = -10.0 - max(0.0, awards[0]["start"])  # earliest starts are >= 0
    return doc


def is_under(inst, nid, ancestor):
    p = inst.nodes[nid]["parent"]
    while p is not None:
        if p == ancestor:
            return True
        p = inst.nodes[p]["parent"]
    return False


# --------------------------------------------------------------------------- main

def main(argv):
    args = argv[1:]
    try:
        if args and args[0] != "-":
            with open(args[0], encoding="utf-8") as f:
                doc = json.load(f)
        else:
            doc = json.load(sys.stdin)
        inst = greedy.Instance(doc)
        what = trigger(doc)
    except (OSError, ValueError, KeyError, TypeError, IndexError, AttributeError) as e:
        sys.stderr.write("not a readable coba-instance 1 document: %s: %s\n" % (type(e).__name__, e))
        return 2

    if what == "hang":
        while True:
            time.sleep(3600)
    if what == "crash":
        resource.setrlimit(resource.RLIMIT_CORE, (0, 0))
        sys.stdout.flush()
        sys.stderr.flush()
        os.kill(os.getpid(), signal.SIGSEGV)
        return 3  # not reached
    if what == "oom":
        blocks = []
        while len(blocks) < 64:            # 64 x 64 MiB = 4 GiB; MemoryError under a limit
            blocks.append(bytearray(64 << 20))
        sys.stderr.write("out of memory: 4 GiB allocated and no limit stopped it\n")
        return 1

    sys.setrecursionlimit(max(1000, 4 * len(inst.nodes) + 100))
    try:
        alloc = greedy.allocate(inst)
    except greedy.Refusal as r:
        if what == "malformed":
            write(args, '{"format": "coba-allocation 1", "awards": [{"node": ')
            return 0
        sys.stderr.write("%s\n" % r.args[0])
        return 1
    alloc["method"] = "broken_allocator.py 1"
    text = greedy.to_json(alloc)
    if what == "malformed":
        write(args, text[: len(text) // 2])
        return 0
    if what == "invalid":
        text = greedy.to_json(break_times(inst, alloc))
    write(args, text)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
