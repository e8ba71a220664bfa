#!/usr/bin/env python3
"""A greedy auction allocator for coba's external-allocator protocol.

    greedy_auction.py [INSTANCE [OUTPUT]]

Reads a `coba-instance 1` document (INSTANCE, or standard input when it is
absent or `-`) and writes a `coba-allocation 1` document (OUTPUT, or standard
output). Written from the documented formats alone (docs/instance-format.md,
docs/allocation-format.md, docs/cost-model.md, docs/external-allocators.md):
Python 3 standard library, no coba code.

How it allocates:
  1. The bids. The instance's `bids` table, or, when it has none, the direct
     bids of the cost model (eq. 1's c^val on leaves, and c^dec on inner nodes
     from the robots' own decompositions when `cost_model.inner_bids` is off);
     likewise the reserve. Indirect bids are never used. A bid on a leaf by a
     robot of a type the leaf does not list is ignored.
  2. The cut. Each node's cover cost (its cheapest bid, or its children's:
     all of an AND's, the cheapest of an OR's) ranks the cuts; the cheapest
     few dozen are tried in that order.
  3. The winners, greedily: the cheapest (award, bidder) pair first, each
     robot at most once, the auctioneer's reserve for as many leaves as it
     likes; an award left without a robot gets one by an augmenting path.
     Two more orders are tried when scheduling fails (earliest finish first;
     robots before the reserve).
  4. The schedule: a bounded depth-first search. It keeps the earliest
     solution of difference constraints (durations, earliest starts, windows,
     AND nodes containing their children) and branches on the first constraint
     that solution violates: on the basic relations of an Allen or
     interval-point constraint, the two orders of two reserve awards, or which
     child opens or closes an AND node's hull; each choice is propagated, and
     refuted by a positive cycle.
  5. The check. Every rule `coba verify` checks is checked again on the
     numbers, with tighter tolerances, before anything is written: an
     allocation that fails is never printed.

Refusals (exit 1, the reason on the last line of stderr):
  candidate-absent  no cut of the tree can be covered by usable bids/reserves
  robot-conflict    cuts can be covered, but none of those tried can be staffed
                    with each robot used at most once
  temporal          staffed cuts were found, but no schedule was (or the
                    search's budget ran out)
Exit 2 (reason on stderr) when the input cannot be read as an instance.

Deterministic: the same instance gives the same output; no clock, no randomness
(except that the search stops early when COBA_TIME_LIMIT is nearly used up).
"""

import collections
import json
import math
import os
import sys
import threading
import time

METHOD = "greedy_auction.py 1"
STRICT_GAP = 1e-3      # the gap used for a strict inequality when scheduling
CHECK_EQ = 1e-7        # own check: a = b when |a - b| <= CHECK_EQ (coba verify: 1e-6)
CHECK_LT = 1e-5        # own check: a < b when a < b - CHECK_LT (coba verify: 1e-6)
MAX_CUTS = 48          # cuts tried
MAX_SCHEDULES = 120    # schedule searches, over all cuts and winner orders
MAX_STEPS = 1500       # decisions per schedule search
TOTAL_STEPS = 20000    # decisions of all the schedule searches of one run
SLACK = 1e-8           # a variable is looser than its node's hull by more than this
TINY = 1e-12           # propagation: a bound moves only by more than TINY * (1 + |bound|)

ALLEN = ["<", ">", "m", "mi", "o", "oi", "s", "si", "d", "di", "f", "fi", "="]
ALLEN_ALIAS = {"b": "<", "bi": ">"}
POINT = [">", "si", "di", "fi", "<"]


class Refusal(Exception):
    """No allocation: the reason is one of candidate-absent, robot-conflict, temporal."""


class OutOfTime(Exception):
    pass


# --------------------------------------------------------------------------- the instance

def num(x, default=None):
    if x is None:
        return default
    return float(x)


class Instance:
    def __init__(self, doc):
        if not isinstance(doc, dict):
            raise ValueError("the instance is not a JSON object")
        self.types = {}
        for t in doc["types"]:
            self.types[t["id"]] = (num(t.get("speed"), 1.0), num(t.get("work_factor"), 1.0))
        self.robots = {}
        self.robot_order = []
        for r in doc["robots"]:
            rid = r["id"]
            tspeed, twf = self.types[r["type"]]
            pos = r.get("position", [0, 0])
            self.robots[rid] = {
                "id": rid, "type": r["type"], "pos": (float(pos[0]), float(pos[1])),
                "speed": num(r.get("speed"), tspeed), "wf": twf,
                "subnet": r.get("subnetwork", "N1"),
                "decompositions": r.get("decompositions", []),
            }
            self.robot_order.append(rid)
        tree = doc["tree"]
        self.root = tree["root"]
        self.nodes = {}
        self.node_order = []
        for n in tree["nodes"]:
            kind = n["kind"].upper()
            w = n.get("window") or {}
            node = {
                "id": n["id"], "kind": kind, "children": list(n.get("children", [])),
                "release": num(w.get("release")), "deadline": num(w.get("deadline")),
                "parent": None,
            }
            if kind == "LEAF":
                loc = n["location"]
                node["loc"] = (float(loc[0]), float(loc[1]))
                node["capable"] = set(n["capable"])
                node["duration"] = float(n["duration"])
            node["milestones"] = [(m["id"], num(m.get("at"))) for m in n.get("milestones", [])]
            node["constraints"] = [
                (c["first"], c["second"], [ALLEN_ALIAS.get(x, x) for x in c["relation"]])
                for c in n.get("constraints", [])]
            node["points"] = [
                (p["node"], ("m", p["milestone"]) if "milestone" in p else ("t", float(p["time"])),
                 list(p["relation"]))
                for p in n.get("point_constraints", [])]
            self.nodes[n["id"]] = node
            self.node_order.append(n["id"])
        self.rank = {nid: k for k, nid in enumerate(self.node_order)}
        for nid in self.node_order:
            for c in self.nodes[nid]["children"]:
                self.nodes[c]["parent"] = nid
        auction = doc["auction"]
        self.auctioneer = auction["auctioneer"]
        self.subnet = self.robots[self.auctioneer]["subnet"]
        cost_model = doc.get("cost_model") or {}
        self.bids = {nid: [] for nid in self.node_order}      # node -> [(cost, robot, duration, es)]
        if "bids" in doc:
            for b in doc["bids"]:
                if "executor" in b:
                    continue  # indirect: never used
                self.add_bid(b["robot"], b["node"], float(b["cost"]), float(b["duration"]),
                             num(b.get("earliest_start"), 0.0))
        else:
            self.model_bids(bool(cost_model.get("inner_bids", False)))
        self.reserve = {}                                     # leaf -> (cost, duration, es)
        a = self.robots[self.auctioneer]
        if "reserve" in auction:
            for r in auction["reserve"]:
                leaf = self.nodes[r["node"]]
                if leaf["kind"] != "LEAF" or a["type"] not in leaf["capable"]:
                    continue
                self.reserve[r["node"]] = (float(r["cost"]), num(r.get("duration"), leaf["duration"]),
                                           num(r.get("earliest_start"), 0.0))
        else:
            for nid in self.node_order:
                leaf = self.nodes[nid]
                if leaf["kind"] == "LEAF" and a["type"] in leaf["capable"]:
                    travel = dist(a["pos"], leaf["loc"]) / a["speed"]
                    execute = leaf["duration"] * a["wf"]
                    self.reserve[nid] = (travel + execute, execute, travel)
        for nid in self.bids:
            self.bids[nid].sort(key=lambda b: (b[0], b[1]))

    def bidder_ok(self, rid):
        r = self.robots.get(rid)
        return r is not None and rid != self.auctioneer and r["subnet"] == self.subnet

    def add_bid(self, rid, nid, cost, duration, es):
        node = self.nodes[nid]
        if not self.bidder_ok(rid):
            return
        if node["kind"] == "LEAF" and self.robots[rid]["type"] not in node["capable"]:
            return  # wrong-type: no clearing may use it
        if not (math.isfinite(cost) and math.isfinite(duration) and duration > 0):
            return
        self.bids[nid].append((cost, rid, duration, es))

    def model_bids(self, inner_bids):
        """docs/cost-model.md: direct bids on leaves (c^val), and c^dec on inner nodes.
        With `inner_bids` on, an inner bid is min(c^val, c^dec), which this allocator
        does not compute: it then uses no inner-node bids at all."""
        for rid in self.robot_order:
            if not self.bidder_ok(rid):
                continue
            r = self.robots[rid]
            for nid in self.node_order:
                leaf = self.nodes[nid]
                if leaf["kind"] == "LEAF" and r["type"] in leaf["capable"]:
                    travel = dist(r["pos"], leaf["loc"]) / r["speed"]
                    execute = leaf["duration"] * r["wf"]
                    self.bids[nid].append((travel + execute, rid, execute, travel))
            if inner_bids:
                continue
            usable = {}   # node -> [(cost, duration, first)]
            doubtful = set()
            for dec in r["decompositions"]:
                nid = dec["node"]
                if nid not in self.nodes or self.nodes[nid]["kind"] == "LEAF" or not dec["leaves"]:
                    continue
                first = None
                cost = 0.0
                prev = r["pos"]
                for k, lf in enumerate(dec["leaves"]):
                    loc = (float(lf["location"][0]), float(lf["location"][1]))
                    step = dist(prev, loc) / r["speed"]
                    if k == 0:
                        first = step
                    cost += step
                    cost += float(lf["duration"]) * r["wf"]
                    prev = loc
                duration = cost - first
                # usable only if, started as early as allowed, it meets the windows
                release, deadline = 0.0, math.inf
                a = nid
                while a is not None:
                    n = self.nodes[a]
                    if n["release"] is not None:
                        release = max(release, n["release"])
                    if n["deadline"] is not None:
                        deadline = min(deadline, n["deadline"])
                    a = n["parent"]
                end = max(first, release) + duration
                if math.isfinite(deadline) and abs(end - deadline) <= 1e-6 * max(1.0, abs(deadline)):
                    doubtful.add(nid)   # too close to call whether the cost model keeps it
                elif end < deadline:
                    usable.setdefault(nid, []).append((cost, duration, first))
            # The bid is the cheapest usable decomposition. Where that is in doubt (a
            # decomposition at the window's edge, or a tie between different plans), the
            # bid this allocator would compute might not be the one coba computes: no bid.
            for nid in sorted(usable, key=self.rank.get):
                if nid in doubtful:
                    continue
                plans = sorted(usable[nid])
                cost, duration, first = plans[0]
                if any(abs(p[0] - cost) <= 1e-9 * max(1.0, abs(cost)) and p != plans[0] for p in plans[1:]):
                    continue
                if duration > 0:
                    self.bids[nid].append((cost, rid, duration, first))


def dist(p, q):
    return math.hypot(p[0] - q[0], p[1] - q[1])


# --------------------------------------------------------------------------- cuts

def cover_costs(inst):
    """node -> cheapest cover ignoring robots (inf when none), children first."""
    cov = {}

    def visit(nid):
        node = inst.nodes[nid]
        own = min([b[0] for b in inst.bids[nid]] + ([inst.reserve[nid][0]] if nid in inst.reserve else []),
                  default=math.inf)
        if node["kind"] == "LEAF":
            cov[nid] = own
            return
        for c in node["children"]:
            visit(c)
        if node["kind"] == "AND":
            below = sum(cov[c] for c in node["children"])
        else:
            below = min(cov[c] for c in node["children"])
        cov[nid] = min(own, below)

    visit_iter(inst, visit)
    return cov


def visit_iter(inst, visit):
    # deep trees: main() runs the allocator in a thread with a large stack, and the
    # recursion limit follows the tree's size
    sys.setrecursionlimit(max(1000, 4 * len(inst.nodes) + 100))
    visit(inst.root)


def preorder(inst):
    out, stack = [], [inst.root]
    while stack:
        nid = stack.pop()
        out.append(nid)
        stack.extend(reversed(inst.nodes[nid]["children"]))
    return out


def best_cuts(inst, k):
    """The k cheapest cuts by cover estimate: [(estimate, (awarded..), {or: child})]."""
    memo = {}

    def alts(nid):
        if nid in memo:
            return memo[nid]
        node = inst.nodes[nid]
        out = []
        own = min([b[0] for b in inst.bids[nid]] + ([inst.reserve[nid][0]] if nid in inst.reserve else []),
                  default=math.inf)
        if math.isfinite(own):
            out.append((own, (nid,), ()))
        if node["kind"] == "AND":
            combo = [(0.0, (), ())]
            for c in node["children"]:
                ca = alts(c)
                if not ca:
                    combo = []
                    break
                merged = [(x[0] + y[0], x[1] + y[1], x[2] + y[2]) for x in combo for y in ca]
                merged.sort(key=lambda a: a[0])
                combo = merged[:k]
            out.extend(combo)
        elif node["kind"] == "OR":
            for c in node["children"]:
                for a in alts(c):
                    out.append((a[0], a[1], ((nid, c),) + a[2]))
        out.sort(key=lambda a: a[0])
        memo[nid] = out[:k]
        return memo[nid]

    result = []
    visit_iter(inst, lambda nid: result.extend(alts(nid)))
    return [(est, awarded, dict(choices)) for est, awarded, choices in result if math.isfinite(est)]


# --------------------------------------------------------------------------- winners

def assign(inst, awarded, order):
    """Winners for the awarded nodes: {node: ("robot", rid, cost, d, es) | ("reserve", None, cost, d, es)},
    or None when some award gets no robot."""
    pairs = []
    for nid in awarded:
        for cost, rid, d, es in inst.bids[nid]:
            pairs.append((cost, rid, d, es, nid))
        if nid in inst.reserve:
            cost, d, es = inst.reserve[nid]
            pairs.append((cost, None, d, es, nid))
    if order == "cost":
        key = lambda p: (p[0], p[4], p[1] or "")
    elif order == "finish":
        key = lambda p: (p[3] + p[2], p[0], p[4], p[1] or "")
    else:  # "robots": the reserve last
        key = lambda p: (p[1] is None, p[0], p[4], p[1] or "")
    pairs.sort(key=key)
    win, holder = {}, {}
    for cost, rid, d, es, nid in pairs:
        if nid in win or (rid is not None and rid in holder):
            continue
        win[nid] = ("reserve", None, cost, d, es) if rid is None else ("robot", rid, cost, d, es)
        if rid is not None:
            holder[rid] = nid
    for nid in awarded:
        if nid in win:
            continue
        if not augment(inst, nid, win, holder, set()):
            return None
    return win


def augment(inst, nid, win, holder, seen):
    """Kuhn's augmenting path: give nid a robot, moving others to free robots or the reserve."""
    for cost, rid, d, es in inst.bids[nid]:
        if rid in seen:
            continue
        seen.add(rid)
        other = holder.get(rid)
        if other is not None:
            moved = False
            if other in inst.reserve:
                c2, d2, e2 = inst.reserve[other]
                win[other] = ("reserve", None, c2, d2, e2)
                moved = True
            elif augment(inst, other, win, holder, seen):
                moved = True
            if not moved:
                continue
        win[nid] = ("robot", rid, cost, d, es)
        holder[rid] = nid
        return True
    return False


def active_nodes(inst, awarded, choices):
    """Nodes on or above the cut, root first."""
    aw = set(awarded)
    out = []
    stack = [inst.root]
    while stack:
        nid = stack.pop()
        out.append(nid)
        if nid in aw:
            continue
        node = inst.nodes[nid]
        if node["kind"] == "AND":
            stack.extend(reversed(node["children"]))
        elif node["kind"] == "OR":
            stack.append(choices[nid])
    return out


# --------------------------------------------------------------------------- schedule

def allen_conditions(r, x, y):
    """Endpoint conditions of basic relation r between intervals x = (xs, xe), y = (ys, ye):
    [(op, a, b)], op "<" or "="."""
    xs, xe = x
    ys, ye = y
    return {
        "<": [("<", xe, ys)], ">": [("<", ye, xs)],
        "m": [("=", xe, ys)], "mi": [("=", ye, xs)],
        "o": [("<", xs, ys), ("<", ys, xe), ("<", xe, ye)],
        "oi": [("<", ys, xs), ("<", xs, ye), ("<", ye, xe)],
        "s": [("=", xs, ys), ("<", xe, ye)], "si": [("=", xs, ys), ("<", ye, xe)],
        "d": [("<", ys, xs), ("<", xe, ye)], "di": [("<", xs, ys), ("<", ye, xe)],
        "f": [("=", xe, ye), ("<", ys, xs)], "fi": [("=", xe, ye), ("<", xs, ys)],
        "=": [("=", xs, ys), ("=", xe, ye)],
    }[r]


def point_conditions(r, x, p):
    """Endpoint conditions of the interval x = (xs, xe) being `r` of the point p."""
    xs, xe = x
    return {
        ">": [("<", p, xs)], "si": [("=", p, xs)], "di": [("<", xs, p), ("<", p, xe)],
        "fi": [("=", p, xe)], "<": [("<", xe, p)],
    }[r]


class STN:
    """Difference constraints x[v] - x[u] <= w, kept as the earliest solution (the least
    x >= 0 meeting them, x[0] = 0 is the origin), with undo. A positive cycle is a refutation."""

    def __init__(self, n):
        self.n = n
        self.x = [0.0] * n
        self.into = [[] for _ in range(n)]   # v -> [(u, w)]: x[u] >= x[v] - w
        self.trail = []

    def mark(self):
        return len(self.trail)

    def undo(self, mark):
        while len(self.trail) > mark:
            item = self.trail.pop()
            if item[0] == "x":
                self.x[item[1]] = item[2]
            else:
                self.into[item[1]].pop()

    def add(self, u, v, w):
        """x[v] - x[u] <= w; False (and nothing to undo beyond the mark) when inconsistent."""
        self.into[v].append((u, w))
        self.trail.append(("e", v))
        return self.propagate(v)

    def propagate(self, start):
        # FIFO label-correcting from the head of the new edge. The network was consistent
        # before it, so a positive cycle runs through it: raising `start` itself refutes.
        # `length` (edges of the path that gave a bound) past n refutes too (a safety net).
        length = {start: 0}
        queue = collections.deque([start])
        x = self.x
        while queue:
            v = queue.popleft()
            for u, w in self.into[v]:
                need = x[v] - w
                if need > x[u] + TINY * (1.0 + abs(need)):
                    if u == 0 or u == start:
                        return False  # the origin stays at 0; or a positive cycle
                    self.trail.append(("x", u, x[u]))
                    x[u] = need
                    length[u] = length[v] + 1
                    if length[u] > self.n:
                        return False
                    queue.append(u)
        return True


class Scheduler:
    """Start times for one cut and its winners.

    Variables: the start and end of every node on or above the cut, and the free
    milestones of the AND nodes above it. Always posted: durations, earliest starts,
    windows, an AND node's interval containing its children's, an OR node's equal to
    its chosen child's, milestones inside their node. The search then looks at the
    earliest solution, with each AND node's interval taken as the hull of its
    children's (what coba verify computes), and branches on the first constraint it
    violates: on the basic relations of an Allen or interval-point constraint, the two
    orders of a pair of reserve awards, or, when a constraint already decided is
    violated only because an AND node's variables are looser than its hull, on which
    child opens (or closes) that node. Every choice is posted as difference
    constraints, so a branch ends as soon as it has no solution."""

    def __init__(self, inst, awarded, choices, win, budget, deadline):
        self.inst = inst
        self.win = win
        self.budget = budget          # [steps left], shared by the searches of one run
        self.deadline = deadline
        self.active = active_nodes(inst, awarded, choices)
        self.awarded = set(awarded)
        self.choices = choices
        self.var = {}
        n = 1
        for nid in self.active:
            self.var[nid] = (n, n + 1)
            n += 2
        self.mvar = {}                # milestone -> (variable, owner, fixed time or None)
        for nid in self.active:
            node = inst.nodes[nid]
            if node["kind"] == "AND" and nid not in self.awarded:
                for mid, at in node["milestones"]:
                    self.mvar[mid] = (n, nid, at)
                    n += 1
        self.stn = STN(n)
        self.constraints = []         # (kind, data), in a fixed order
        for nid in self.active:
            node = inst.nodes[nid]
            if node["kind"] != "AND" or nid in self.awarded:
                continue
            for first, second, rel in node["constraints"]:
                self.constraints.append(("allen", (first, second, rel)))
            for child, point, rel in node["points"]:
                self.constraints.append(("point", (child, point, rel)))
        res = sorted((nid for nid in self.active if nid in self.awarded and self.win[nid][0] == "reserve"),
                     key=inst.rank.get)
        speed = inst.robots[inst.auctioneer]["speed"]
        for i in range(len(res)):
            for j in range(i + 1, len(res)):
                gap = dist(inst.nodes[res[i]]["loc"], inst.nodes[res[j]]["loc"]) / speed
                self.constraints.append(("reserve", (res[i], res[j], gap)))
        self.options = [self.conditions(kind, data) for kind, data in self.constraints]
        self.decided = set()          # indices into self.constraints, and ("first"|"last", node)

    # -- posting
    def leq(self, a, b, w):
        """a - b <= w; a, b variable indices or ("c", constant)."""
        if isinstance(a, tuple) and isinstance(b, tuple):
            return a[1] - b[1] <= w + TINY
        if isinstance(a, tuple):      # const - x_b <= w  <=>  x_0 - x_b <= w - const
            return self.stn.add(b, 0, w - a[1])
        if isinstance(b, tuple):      # x_a - const <= w  <=>  x_a - x_0 <= w + const
            return self.stn.add(0, a, w + b[1])
        return self.stn.add(b, a, w)

    def post(self, cond):
        """("<", a, b): a < b (by STRICT_GAP); ("=", a, b); ("gap", a, b, g): a + g <= b."""
        op, a, b = cond[0], cond[1], cond[2]
        if op == "<":
            return self.leq(a, b, -STRICT_GAP)
        if op == "=":
            return self.leq(a, b, 0.0) and self.leq(b, a, 0.0)
        return self.leq(a, b, -cond[3])

    def base(self):
        inst = self.inst
        posts = []
        for nid in self.active:
            s, e = self.var[nid]
            node = inst.nodes[nid]
            if nid in self.awarded:
                kind, rid, cost, d, es = self.win[nid]
                posts += [("gap", s, e, d), ("gap", e, s, -d), ("gap", ("c", es), s, 0.0)]
            else:
                posts.append(("<", s, e))
                if node["kind"] == "AND":
                    for c in node["children"]:
                        cs, ce = self.var[c]
                        posts += [("gap", s, cs, 0.0), ("gap", ce, e, 0.0)]
                    if len(node["children"]) == 1:
                        self.decided.update({("first", nid), ("last", nid)})
                        posts += [("=", s, cs), ("=", e, ce)]
                else:
                    self.decided.update({("first", nid), ("last", nid)})
                    cs, ce = self.var[self.choices[nid]]
                    posts += [("=", s, cs), ("=", e, ce)]
            if node["release"] is not None:
                posts.append(("gap", ("c", node["release"]), s, 0.0))
            if node["deadline"] is not None:
                posts.append(("gap", e, ("c", node["deadline"]), 0.0))
        for mid, (m, owner, at) in self.mvar.items():
            s, e = self.var[owner]
            posts += [("gap", s, m, 0.0), ("gap", m, e, 0.0)]
            if at is not None:
                posts.append(("=", m, ("c", at)))
        return all(self.post(p) for p in posts)

    # -- the actual intervals of the current earliest solution
    def actual(self):
        x = self.stn.x
        iv = {}
        for nid in reversed(self.active):
            node = self.inst.nodes[nid]
            s, e = self.var[nid]
            if nid in self.awarded:
                iv[nid] = (x[s], x[s] + self.win[nid][3])
            elif node["kind"] == "AND":
                iv[nid] = (min(iv[c][0] for c in node["children"]), max(iv[c][1] for c in node["children"]))
            else:
                iv[nid] = iv[self.choices[nid]]
        return iv

    def conditions(self, kind, data):
        """The options of a constraint, each a list of conditions on variables."""
        if kind == "allen":
            first, second, rel = data
            return [allen_conditions(r, self.var[first], self.var[second]) for r in ALLEN if r in rel]
        if kind == "point":
            child, point, rel = data
            p = ("c", point[1]) if point[0] == "t" else self.mvar[point[1]][0]
            return [point_conditions(r, self.var[child], p) for r in POINT if r in rel]
        i, j, gap = data
        (si, ei), (sj, ej) = self.var[i], self.var[j]
        return [[("gap", ei, sj, gap)], [("gap", ej, si, gap)]]

    def holds(self, options, value):
        for conds in options:
            ok = True
            for cond in conds:
                a, b = value(cond[1]), value(cond[2])
                if cond[0] == "<":
                    ok = a < b - CHECK_LT
                elif cond[0] == "=":
                    ok = abs(a - b) <= CHECK_EQ
                else:
                    ok = a + cond[3] <= b + CHECK_EQ
                if not ok:
                    break
            if ok:
                return True
        return False

    def violation(self):
        """None when the earliest solution, with actual hulls, meets every constraint;
        else the decision to branch on: ("constraint", k) or ("first"|"last", node)."""
        iv = self.actual()
        x = self.stn.x
        var_of = {}
        for nid, (s, e) in self.var.items():
            var_of[s] = (nid, 0)
            var_of[e] = (nid, 1)

        def value(v):
            if isinstance(v, tuple):
                return v[1]
            if v in var_of:
                nid, end = var_of[v]
                return iv[nid][end]
            return x[v]

        for k, options in enumerate(self.options):
            if self.holds(options, value):
                continue
            if k not in self.decided:
                return ("constraint", k)
            return self.loose([v for conds in options for c in conds for v in c[1:3]], iv)
        for mid, (m, owner, at) in self.mvar.items():
            if not (iv[owner][0] <= x[m] + CHECK_EQ and x[m] <= iv[owner][1] + CHECK_EQ):
                return self.loose([self.var[owner][0], self.var[owner][1]], iv)
        return None

    def loose(self, variables, iv):
        """A hull decision that would tie down a variable looser than its node's hull."""
        x = self.stn.x
        for v in variables:
            for nid, (s, e) in self.var.items():
                if v == s and abs(x[s] - iv[nid][0]) > SLACK:
                    return self.descend(nid, 0, iv)
                if v == e and abs(x[e] - iv[nid][1]) > SLACK:
                    return self.descend(nid, 1, iv)
        return ("stuck",)   # only rounding can get here: give the branch up

    def descend(self, nid, end, iv):
        x = self.stn.x
        while True:
            key = ("first" if end == 0 else "last", nid)
            if key not in self.decided:
                return key
            node = self.inst.nodes[nid]
            kids = node["children"] if node["kind"] == "AND" else [self.choices[nid]]
            here = x[self.var[nid][end]]
            nxt = [c for c in kids if abs(x[self.var[c][end]] - here) <= SLACK
                   and abs(x[self.var[c][end]] - iv[c][end]) > SLACK]
            if not nxt:
                return ("stuck",)
            nid = nxt[0]

    def branches(self, decision):
        if decision[0] == "constraint":
            return self.options[decision[1]]
        which, nid = decision
        end = 0 if which == "first" else 1
        here = self.var[nid][end]
        return [[("=", here, self.var[c][end])] for c in self.inst.nodes[nid]["children"]]

    def solve(self):
        if not self.base():
            return None
        if not self.search():
            return None
        x = self.stn.x
        iv = self.actual()
        starts = {nid: iv[nid][0] for nid in self.awarded}
        miles = {mid: x[m] for mid, (m, owner, at) in self.mvar.items() if at is None}
        return starts, miles

    def search(self):
        if self.budget[0] <= 0:
            return False
        self.budget[0] -= 1
        if self.deadline is not None and self.budget[0] % 64 == 0 and time.monotonic() > self.deadline:
            raise OutOfTime()
        decision = self.violation()
        if decision is None:
            return True
        if decision[0] == "stuck":
            return False
        key = decision[1] if decision[0] == "constraint" else decision
        # each branch, least moved first: the sum of the times it pushes later
        tried = []
        for order, conds in enumerate(self.branches(decision)):
            mark = self.stn.mark()
            before = sum(self.stn.x)
            if all(self.post(c) for c in conds):
                tried.append((sum(self.stn.x) - before, order, conds))
            self.stn.undo(mark)
        tried.sort(key=lambda t: (t[0], t[1]))
        self.decided.add(key)
        for _, _, conds in tried:
            mark = self.stn.mark()
            if all(self.post(c) for c in conds) and self.search():
                return True
            self.stn.undo(mark)
        self.decided.discard(key)
        return False


# --------------------------------------------------------------------------- the check

def check(inst, awards, miles):
    """Every rule of docs/allocation-format.md, on the numbers; [] when it all holds."""
    problems = []
    by_node = {}
    for a in awards:
        if a["node"] in by_node:
            problems.append("duplicate-award " + a["node"])
        by_node[a["node"]] = a
    lt = lambda a, b: a < b - CHECK_LT
    le = lambda a, b: a <= b + CHECK_EQ
    eq = lambda a, b: abs(a - b) <= CHECK_EQ
    # the cut, and the intervals
    interval = {}
    used = {}
    reserves = []

    def walk(nid, above):
        node = inst.nodes[nid]
        if nid in by_node:
            if not above:
                problems.append("cut-two-awards-on-path " + nid)
            a = by_node[nid]
            if a.get("reserve"):
                if nid not in inst.reserve:
                    problems.append("no-such-bid reserve " + nid)
                    return None
                cost, d, es = inst.reserve[nid]
                reserves.append(nid)
            else:
                rid = a["robot"]
                match = [b for b in inst.bids[nid] if b[1] == rid]
                if not match or "executor" in a:
                    problems.append("no-such-bid " + nid)
                    return None
                cost, _, d, es = match[0]
                used[rid] = used.get(rid, 0) + 1
                if node["kind"] == "LEAF" and inst.robots[rid]["type"] not in node["capable"]:
                    problems.append("wrong-type " + nid)
            s = a["start"]
            if not math.isfinite(s):
                problems.append("malformed-award " + nid)
                return None
            if not le(es, s):
                problems.append("early-start " + nid)
            iv = (s, s + d)
            for sub in node["children"]:
                walk_below(sub)
        elif node["kind"] == "LEAF":
            problems.append("cut-uncovered " + nid)
            return None
        elif node["kind"] == "AND":
            ivs = [walk(c, True) for c in node["children"]]
            if any(v is None for v in ivs):
                return None
            iv = (min(v[0] for v in ivs), max(v[1] for v in ivs))
        else:
            live = [c for c in node["children"] if has_award[c]]
            if len(live) != 1:
                problems.append("cut-or " + nid)
                return None
            iv = walk(live[0], True)
            if iv is None:
                return None
        interval[nid] = iv
        if node["release"] is not None and not le(node["release"], iv[0]):
            problems.append("window " + nid)
        if node["deadline"] is not None and not le(iv[1], node["deadline"]):
            problems.append("window " + nid)
        return iv

    has_award = {}
    for nid in reversed(preorder(inst)):
        has_award[nid] = nid in by_node or any(has_award[c] for c in inst.nodes[nid]["children"])

    def walk_below(nid):
        if nid in by_node:
            problems.append("cut-two-awards-on-path " + nid)
        for c in inst.nodes[nid]["children"]:
            walk_below(c)

    if walk(inst.root, True) is None and not problems:
        problems.append("cut")
    for rid, k in used.items():
        if k > 1 or rid == inst.auctioneer:
            problems.append("robot-used-twice " + rid)
    if problems:
        return problems

    def relation(x, y):
        """The basic Allen relation of x to y, or None when an endpoint pair is too close to call."""
        def cmp(a, b):
            if eq(a, b):
                return "="
            if lt(a, b):
                return "<"
            if lt(b, a):
                return ">"
            return None
        pairs = (cmp(x[0], y[0]), cmp(x[0], y[1]), cmp(x[1], y[0]), cmp(x[1], y[1]))
        if None in pairs:
            return None
        for r in ALLEN:
            if all(ok_cond(c) for c in allen_conditions(r, x, y)):
                return r
        return None

    def ok_cond(c):
        op, a, b = c
        return lt(a, b) if op == "<" else eq(a, b)

    for nid, iv in interval.items():
        node = inst.nodes[nid]
        if node["kind"] != "AND" or nid in by_node:
            continue
        for first, second, rel in node["constraints"]:
            r = relation(interval[first], interval[second])
            if r is None or r not in rel:
                problems.append("allen %s %s" % (first, second))
        mtime = {}
        for mid, at in node["milestones"]:
            t = at if at is not None else miles.get(mid)
            if t is None or not (le(iv[0], t) and le(t, iv[1])):
                problems.append("milestone " + mid)
            mtime[mid] = t
        for child, point, rel in node["points"]:
            p = point[1] if point[0] == "t" else mtime.get(point[1])
            if p is None:
                problems.append("interval-point " + child)
                continue
            civ = interval[child]
            if not any(all(ok_cond(c) for c in point_conditions(r, civ, p)) for r in rel):
                problems.append("interval-point " + child)
    for i in range(len(reserves)):
        for j in range(i + 1, len(reserves)):
            a, b = interval[reserves[i]], interval[reserves[j]]
            gap = dist(inst.nodes[reserves[i]]["loc"], inst.nodes[reserves[j]]["loc"]) / \
                inst.robots[inst.auctioneer]["speed"]
            if not (le(a[1] + gap, b[0]) or le(b[1] + gap, a[0])):
                problems.append("reserve-overlap %s %s" % (reserves[i], reserves[j]))
    for mid in miles:
        if not any(mid == m for nid in interval for m, _ in inst.nodes[nid]["milestones"]):
            problems.append("unknown-milestone " + mid)
    return problems


# --------------------------------------------------------------------------- the allocator

def allocate(inst, deadline=None):
    """A checked coba-allocation 1 document (a dict), or Refusal(reason)."""
    cov = cover_costs(inst)
    if not math.isfinite(cov[inst.root]):
        raise Refusal("candidate-absent")
    cuts = best_cuts(inst, MAX_CUTS)[:MAX_CUTS]
    staffed = False
    schedules = 0
    steps_left = [TOTAL_STEPS]
    for est, awarded, choices in cuts:
        seen = []
        for order in ("cost", "finish", "robots"):
            win = assign(inst, awarded, order)
            if win is None:
                break
            staffed = True
            if win in seen:
                continue
            seen.append(win)
            schedules += 1
            if schedules > MAX_SCHEDULES:
                raise Refusal("temporal")
            budget = [min(MAX_STEPS, steps_left[0])]
            found = Scheduler(inst, awarded, choices, win, budget, deadline).solve()
            steps_left[0] -= min(MAX_STEPS, steps_left[0]) - budget[0]
            if found is None:
                if steps_left[0] <= 0:
                    raise Refusal("temporal")
                continue
            starts, miles = found
            awards = []
            for nid in sorted(awarded, key=inst.rank.get):
                kind, rid, cost, d, es = win[nid]
                if kind == "reserve":
                    awards.append({"node": nid, "reserve": True, "start": starts[nid]})
                else:
                    awards.append({"node": nid, "robot": rid, "start": starts[nid]})
            problems = check(inst, awards, miles)
            if problems:  # never print what does not check
                if os.environ.get("GREEDY_AUCTION_DEBUG"):
                    sys.stderr.write("own check rejected a schedule: %s\n" % "; ".join(problems))
                continue
            doc = {"format": "coba-allocation 1", "method": METHOD, "awards": awards}
            if miles:
                doc["milestones"] = miles
            return doc
    raise Refusal("temporal" if staffed else "robot-conflict")


def to_json(doc):
    """One award a line."""
    lines = ['{"format": %s, "method": %s,' % (json.dumps(doc["format"]), json.dumps(doc["method"])),
             ' "awards": [']
    awards = [json.dumps(a, ensure_ascii=False) for a in doc["awards"]]
    lines += ["  " + a + ("," if k + 1 < len(awards) else "") for k, a in enumerate(awards)]
    tail = "]"
    if "milestones" in doc:
        tail += ',\n "milestones": ' + json.dumps(doc["milestones"], ensure_ascii=False)
    lines.append(" " + tail + "}")
    return "\n".join(lines) + "\n"


def main(argv):
    # A thread with a large stack, so that deep trees recurse safely; where none can be
    # started (a tight address-space limit), the main thread does the work.
    result = []
    try:
        threading.stack_size(64 << 20)
        worker = threading.Thread(target=lambda: result.append(run(argv)))
        worker.start()
    except (RuntimeError, ValueError, MemoryError):
        return run(argv)
    worker.join()
    return result[0] if result else 3


def run(argv):
    args = argv[1:]
    if len(args) > 2 or any(a in ("-h", "--help") for a in args):
        sys.stderr.write("usage: greedy_auction.py [INSTANCE|- [OUTPUT]]\n")
        return 2
    try:
        if args and args[0] != "-":
            with open(args[0], encoding="utf-8") as f:
                doc = json.load(f)
        else:
            doc = json.load(sys.stdin)
        inst = Instance(doc)
    except (OSError, ValueError, KeyError, TypeError, IndexError, AttributeError) as e:
        sys.stderr.write("not a readable coba-instance 1 document: %s: %s\n" % (type(e).__name__, e))
        return 2
    limit = float(os.environ.get("COBA_TIME_LIMIT", "0") or 0)
    deadline = time.monotonic() + 0.8 * limit if limit > 0 else None
    try:
        doc = allocate(inst, deadline)
    except Refusal as r:
        sys.stderr.write("%s\n" % r.args[0])
        return 1
    except OutOfTime:
        sys.stderr.write("temporal\n")
        return 1
    text = to_json(doc)
    if len(args) == 2:
        with open(args[1], "w", encoding="utf-8") as f:
            f.write(text)
    else:
        sys.stdout.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
