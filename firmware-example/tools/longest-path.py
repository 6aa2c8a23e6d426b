#!/usr/bin/env python3
"""Longest path, in Thumb-2 instructions, through a function of an ELF.

Usage: longest-path.py ELF SYMBOL [SYMBOL...] [--via HEXADDR] [--edge HEXFROM:HEXTO]
                       [--objdump PROG] [--nm PROG]

SYMBOL is a substring of the demangled name (the first symbol containing
it is used). The function's address range comes from the symbol table
(llvm-nm -S), its instructions from llvm-objdump. A control-flow graph is
built with one node per instruction:

* conditional branches (b<cc>, cbz, cbnz, and branches inside IT blocks)
  have two successors, unconditional ones one, returns (bx lr, pop {.., pc})
  none; tbb/tbh jump tables are decoded from the bytes that follow them;
* instructions predicated by an IT block are counted like any other (they
  are issued whether or not their condition holds);
* back edges (loops) are removed, so that each loop body is counted once.

The longest path from the entry to a return is reported twice: within the
function alone (each call, bl/blx, counts as one instruction), and with the
longest path of each called function added at its call site (recursively,
loops once there too). A third figure is the longest path that makes no call at all: in rttf-core
the calls left out of line are the `#[cold]` ones (event start and end,
the clearance-crossing solve), so this is the steady per-sample path. With
`--via ADDR` the longest call-free path through that instruction is given
too, and for each jump table (a `match` compiled to tbb/tbh, such as the
evaluator's phase dispatch, arms in the enum's order) the longest call-free
path through each arm. With `--edge FROM:TO` the longest call-free path
that takes the branch at FROM to TO is given (such as the evaluator's
step with no occupant: the branch of its `Option` test past the inlined
occupant's step). The called functions are listed with their own figures.
"""

import re
import subprocess
import sys

LINE = re.compile(r"^\s*([0-9a-f]+):\s*((?:[0-9a-f]{2}[ \t])+)\s*(\.?[a-z][\w.]*)\s*(.*)$")
TARGET = re.compile(r"0x([0-9a-f]+)")
CALLEE = re.compile(r"<([^>]+)>")
CONDS = {"eq", "ne", "cs", "hs", "cc", "lo", "mi", "pl", "vs", "vc", "hi", "ls", "ge", "lt", "gt", "le"}


def run(cmd):
    return subprocess.run(cmd, check=True, capture_output=True, text=True).stdout


class Elf:
    def __init__(self, path, objdump, nm):
        self.path, self.objdump = path, objdump
        self.symbols = []  # (addr, size, name)
        for line in run([nm, "-S", "--demangle", "--defined-only", path]).splitlines():
            parts = line.split(None, 3)
            if len(parts) == 4 and parts[2] in "tTwW":
                addr, size = int(parts[0], 16) & ~1, int(parts[1], 16)
                if size:
                    self.symbols.append((addr, size, parts[3]))
        self.cache = {}

    def find(self, needle):
        hits = [s for s in self.symbols if needle in s[2]]
        if not hits:
            sys.exit(f"no function matching {needle!r}")
        return min(hits, key=lambda s: len(s[2]))

    def by_addr(self, addr):
        for s in self.symbols:
            if s[0] == addr:
                return s
        return None

    def disassemble(self, addr, size):
        # Raw bytes are shown by default (needed for jump tables).
        out = run([self.objdump, "-d", "-C",
                   f"--start-address={addr:#x}", f"--stop-address={addr + size:#x}", self.path])
        insns, data = [], {}
        for line in out.splitlines():
            m = LINE.match(line)
            if not m:
                continue
            a = int(m.group(1), 16)
            raw = bytes.fromhex(m.group(2).replace(" ", ""))
            mnem, ops = m.group(3), m.group(4).split("@")[0].strip()
            if mnem.startswith("."):
                # Data (a jump table); objdump shows .short/.word in
                # little-endian halfword order as raw bytes.
                for i, b in enumerate(raw):
                    data[a + i] = b
                continue
            insns.append((a, len(raw), mnem, ops))
        return insns, data


def base_and_cond(mnem):
    m = mnem.split(".")[0]
    for c in CONDS:
        if m.endswith(c) and len(m) > len(c):
            return m[: -len(c)], c
    return m, None


def analyse(elf, start, size, depth=0, stack=(), via=None, edge=None):
    key = start
    if key in elf.cache:
        return elf.cache[key]
    insns, data = elf.disassemble(start, size)
    index = {a: i for i, (a, _, _, _) in enumerate(insns)}
    succ = [[] for _ in insns]
    calls = {}
    tables = []
    it_left = 0
    for i, (a, n, mnem, ops) in enumerate(insns):
        nxt = i + 1 if i + 1 < len(insns) else None
        in_it = it_left > 0
        if it_left:
            it_left -= 1
        base, cond = base_and_cond(mnem)
        conditional = cond is not None or in_it
        if base.startswith("it") and set(base[2:]) <= {"t", "e"} and cond is None:
            it_left = len(base) - 1
            succ[i] = [nxt]
            continue
        ret = (base == "bx" and "lr" in ops) or (base in ("pop", "ldm", "ldmia") and "pc" in ops) \
            or (base in ("ldr", "mov") and ops.startswith("pc"))
        if ret:
            succ[i] = [None] + ([nxt] if conditional else [])
        elif base in ("b", "cbz", "cbnz"):
            t = TARGET.search(ops)
            ti = index.get(int(t.group(1), 16)) if t else None
            succ[i] = [ti if ti is not None else None]
            if conditional or base in ("cbz", "cbnz"):
                succ[i].append(nxt)
        elif base in ("bl", "blx"):
            t = TARGET.search(ops)
            if t:
                calls[i] = int(t.group(1), 16) & ~1
            succ[i] = [nxt]
        elif base in ("tbb", "tbh"):
            width = 2 if base == "tbh" else 1
            table, targets, k = a + 4, [], 0
            while True:
                lo = data.get(table + k * width)
                if lo is None:
                    break
                v = lo | (data.get(table + k * width + 1, 0) << 8) if width == 2 else lo
                dest = table + 2 * v
                if dest not in index:
                    break
                targets.append(index[dest])
                k += 1
            succ[i] = targets or [None]
            tables.append((a, [insns[t][0] for t in targets]))
        elif base in ("udf", "bkpt"):
            succ[i] = [None]
        else:
            succ[i] = [nxt]
    # Remove back edges (iterative DFS from the entry).
    colour = [0] * len(insns)
    dag = [[] for _ in insns]
    todo = [(0, iter(succ[0]))] if insns else []
    colour[0] = 1
    while todo:
        node, it = todo[-1]
        for s in it:
            if s is None:
                dag[node].append(None)
            elif colour[s] == 1:
                pass  # back edge: a loop, counted once
            else:
                dag[node].append(s)
                if colour[s] == 0:
                    colour[s] = 1
                    todo.append((s, iter(succ[s])))
                    break
        else:
            colour[node] = 2
            todo.pop()
    # Callees.
    callee_len = {}
    callees = []
    for i, target in calls.items():
        sym = elf.by_addr(target)
        if sym is None or target in stack or depth > 8:
            callee_len[i] = 0
            continue
        r = analyse(elf, sym[0], sym[1], depth + 1, stack + (start,))
        callee_len[i] = r["with_calls"]
        callees.append((sym[2], r["alone"], r["with_calls"]))
    # Longest paths on the DAG, in reverse topological order.
    order, seen = [], [False] * len(insns)
    for root in range(len(insns)):
        if seen[root] or colour[root] == 0:
            continue
        st = [(root, False)]
        while st:
            n, done = st.pop()
            if done:
                order.append(n)
                continue
            if seen[n]:
                continue
            seen[n] = True
            st.append((n, True))
            for s in dag[n]:
                if s is not None and not seen[s]:
                    st.append((s, False))
    alone = [0] * len(insns)
    full = [0] * len(insns)
    nocall = [0] * len(insns)
    NEG = -(10**9)
    for n in order:
        best_a = max([0] + [alone[s] for s in dag[n] if s is not None])
        best_f = max([0] + [full[s] for s in dag[n] if s is not None])
        nexts = [nocall[s] if s is not None else 0 for s in dag[n]] or [0]
        alone[n] = 1 + best_a
        full[n] = 1 + callee_len.get(n, 0) + best_f
        nocall[n] = NEG if n in calls else 1 + max(nexts)
    def reach_to(v):
        reach = [NEG] * len(insns)
        reach[0] = 1 if 0 not in calls else NEG
        for n in reversed(order):
            if reach[n] <= 0:
                continue
            for s in dag[n]:
                if s is not None and s not in calls:
                    reach[s] = max(reach[s], reach[n] + 1)
        return reach[v]

    def through(addr):
        """Longest call-free path from the entry through `addr` to a return."""
        if addr not in index:
            return None
        v = index[addr]
        r = reach_to(v)
        return r - 1 + nocall[v] if r > 0 and nocall[v] > 0 else None

    def arm(table, target):
        """Longest call-free path taking one arm of a jump table."""
        r, t = reach_to(index[table]), index[target]
        return r + nocall[t] if r > 0 and nocall[t] > 0 else None

    def taking(frm, to):
        """Longest call-free path taking the branch at `frm` to `to`."""
        if frm not in index or to not in index or index[to] not in dag[index[frm]]:
            return None
        r, t = reach_to(index[frm]), index[to]
        return r + nocall[t] if r > 0 and nocall[t] > 0 else None

    via_len = through(via) if via is not None else None
    edge_len = taking(*edge) if edge is not None else None
    arms = [(a, [(t, arm(a, t)) for t in ts]) for a, ts in tables]
    r = {
        "via": via_len,
        "edge": edge_len,
        "arms": arms,
        "insns": len(insns),
        "alone": alone[0] if insns else 0,
        "with_calls": full[0] if insns else 0,
        "no_calls": max(nocall[0], 0) if insns else 0,
        "callees": callees,
        "size": size,
    }
    if via is None and edge is None:
        elf.cache[key] = r
    return r


def main(argv):
    objdump, nm, args, via, edge = "llvm-objdump", "llvm-nm", [], None, None
    it = iter(argv)
    for a in it:
        if a == "--via":
            via = int(next(it), 16)
        elif a == "--edge":
            edge = tuple(int(x, 16) for x in next(it).split(":"))
        elif a == "--objdump":
            objdump = next(it)
        elif a == "--nm":
            nm = next(it)
        else:
            args.append(a)
    if len(args) < 2:
        sys.exit(__doc__)
    elf = Elf(args[0], objdump, nm)
    for needle in args[1:]:
        addr, size, name = elf.find(needle)
        inside = lambda x: x is not None and addr <= x < addr + size
        r = analyse(elf, addr, size, via=via if inside(via) else None,
                    edge=edge if edge is not None and inside(edge[0]) else None)
        print(f"{name}: {size} bytes, {r['insns']} instructions in the body")
        print(f"  longest path, calls as one instruction: {r['alone']}")
        print(f"  longest path, callees included:         {r['with_calls']}")
        print(f"  longest path that makes no call:        {r['no_calls']}")
        if r["via"] is not None:
            print(f"  longest call-free path through {via:#x}:  {r['via']}")
        if r["edge"] is not None:
            print(f"  longest call-free path taking {edge[0]:#x} to {edge[1]:#x}:  {r['edge']}")
        for a, arms in r["arms"]:
            print(f"  jump table at {a:#x}: longest call-free path through each arm:")
            for k, (t, n) in enumerate(arms):
                print(f"    arm {k} at {t:#x}: {n if n is not None else 'calls out (cold)'}")
        for cname, ca, cf in dict.fromkeys(r["callees"]):
            print(f"    calls {cname}: longest path {ca} alone, {cf} with its callees")


if __name__ == "__main__":
    main(sys.argv[1:])
