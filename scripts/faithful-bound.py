#!/usr/bin/env python3
"""The best "faithful" score any simple polygon can reach on a set with ground truth.

faithful (../shared/tools/faithful.py) asks that every point has two edges, each joining points at
most K places apart along the true curve; on noisy samples the true order itself crosses itself,
so a closed curve without crossings may not exist under that rule. This decides it exactly, as a
satisfiability problem over the edges that join points at most K places apart: every point on
two chosen edges, no two chosen edges crossing or overlapping; solutions of several cycles are cut
until one cycle is left. "unsat" means no set of disjoint simple polygons (let alone one) through
every point is faithful: no reconstruction can be. Needs Debian's python3-z3 and numpy.

usage: faithful-bound.py SET... (names in ../shared/data/eps-sampled, e.g. spiral_e0.2_n0.005)
       environment: CONNECT2D_DATA (default ../shared/data relative to the repository)
"""
import os
import sys
import time
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DATA = os.environ.get("CONNECT2D_DATA", os.path.join(ROOT, "..", "shared", "data"))
sys.path.insert(0, os.path.join(DATA, "..", "tools"))
from faithful import gt_orders
import numpy as np
import z3

def orient(a, b, c):
    v = (b[0]-a[0])*(c[1]-a[1]) - (b[1]-a[1])*(c[0]-a[0])
    return (v > 0) - (v < 0)

def on_seg(a, b, p):
    return min(a[0],b[0]) <= p[0] <= max(a[0],b[0]) and min(a[1],b[1]) <= p[1] <= max(a[1],b[1])

def conflict(P, e, f):
    a, b = e; c, d = f
    shared = {a, b} & {c, d}
    pa, pb, pc, pd = P[a], P[b], P[c], P[d]
    if shared:
        if len(shared) == 2: return False
        s = shared.pop(); u = a if b == s else b; w = c if d == s else d
        # overlap along the same ray from s
        if orient(P[s], P[u], P[w]) == 0:
            du = (P[u][0]-P[s][0], P[u][1]-P[s][1]); dw = (P[w][0]-P[s][0], P[w][1]-P[s][1])
            return du[0]*dw[0] + du[1]*dw[1] > 0
        return False
    o1, o2, o3, o4 = orient(pa,pb,pc), orient(pa,pb,pd), orient(pc,pd,pa), orient(pc,pd,pb)
    if o1*o2 < 0 and o3*o4 < 0: return True
    if o1 == 0 and on_seg(pa,pb,pc): return True
    if o2 == 0 and on_seg(pa,pb,pd): return True
    if o3 == 0 and on_seg(pc,pd,pa): return True
    if o4 == 0 and on_seg(pc,pd,pb): return True
    return False

def solve(xy, ply, K=3, single=True, timeout_s=600):
    P = [tuple(float(v) for v in p) for p in np.loadtxt(xy)]
    curves = gt_orders(ply)
    assert len(curves) == 1
    c = curves[0]; n = len(c)
    edges = []
    for k in range(n):
        for s in range(1, K+1):
            if s * 2 > n: continue
            a, b = c[k], c[(k+s) % n]
            edges.append((min(a,b), max(a,b)))
    edges = sorted(set(edges))
    x = {e: z3.Bool(f"e{e[0]}_{e[1]}") for e in edges}
    S = z3.Solver(); S.set("timeout", timeout_s*1000)
    inc = {}
    for e in edges:
        for v in e: inc.setdefault(v, []).append(e)
    for v in range(len(P)):
        S.add(z3.PbEq([(x[e], 1) for e in inc.get(v, [])], 2))
    # crossing pairs via a grid on bounding boxes
    cell = np.median([np.hypot(P[a][0]-P[b][0], P[a][1]-P[b][1]) for a, b in edges]) * 2
    grid = {}
    for i, (a, b) in enumerate(edges):
        x0, x1 = sorted((P[a][0], P[b][0])); y0, y1 = sorted((P[a][1], P[b][1]))
        for gx in range(int(x0//cell), int(x1//cell)+1):
            for gy in range(int(y0//cell), int(y1//cell)+1):
                grid.setdefault((gx, gy), []).append(i)
    pairs = set()
    for lst in grid.values():
        for ii in range(len(lst)):
            for jj in range(ii+1, len(lst)):
                i, j = lst[ii], lst[jj]
                if (i, j) in pairs: continue
                pairs.add((i, j))
    conflicts = 0
    for i, j in pairs:
        if conflict(P, edges[i], edges[j]):
            S.add(z3.Or(z3.Not(x[edges[i]]), z3.Not(x[edges[j]]))); conflicts += 1
    rounds = 0
    while True:
        r = S.check()
        if r != z3.sat:
            return str(r), rounds, len(edges), conflicts
        m = S.model()
        chosen = [e for e in edges if z3.is_true(m[x[e]])]
        adj = {}
        for a, b in chosen: adj.setdefault(a, []).append(b); adj.setdefault(b, []).append(a)
        seen = set(); cycles = []
        for s in adj:
            if s in seen: continue
            comp = []; stack = [s]; seen.add(s)
            while stack:
                u = stack.pop(); comp.append(u)
                for w in adj[u]:
                    if w not in seen: seen.add(w); stack.append(w)
            cycles.append(comp)
        if len(cycles) == 1 or not single:
            return "sat", rounds, len(edges), conflicts, len(cycles)
        rounds += 1
        for comp in cycles:
            cs = set(comp)
            cut = [e for e in edges if (e[0] in cs) != (e[1] in cs)]
            S.add(z3.PbGe([(x[e], 1) for e in cut], 2))

if __name__ == '__main__':
    for name in sys.argv[1:]:
        base = os.path.join(DATA, "eps-sampled", name)
        t0 = time.time()
        result = solve(base + '.xy', base + '.ply')
        print(f"{name}: {result[0]} ({result[2]} candidate edges, {result[3]} crossing pairs, "
              f"{result[1]} rounds of cuts, {time.time() - t0:.1f} s)", flush=True)
