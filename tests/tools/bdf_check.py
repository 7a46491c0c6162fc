#!/usr/bin/env python3
"""bdf_check.py MODEL.bdf RESULTS.json: read vibopt's large-field Nastran deck card by card
(8-character name field ending in '*', 16-character fields, 72 columns, continuation lines
opening with '*'), check the CORD2R axes and PBUSH rates against results.json (the mounts'
orientation and, at the operating point, their tangent rates), assemble M (CONM2, Nastran's
sign convention of the products) and K (CBUSH through RBE2, SPC1 ground points) and compare
the eigenvalues (pure-python Cholesky + Jacobi) with vibopt's modes to 1e-6. Exit 1 on a
mismatch, naming it."""
import json, math, sys

def fail(msg):
    print("bdf_check: " + msg); sys.exit(1)

def read_cards(path):
    cards, cur, bulk = [], None, False
    for n, line in enumerate(open(path), 1):
        line = line.rstrip("\n")
        if line.startswith("$"):
            continue
        if not bulk:
            bulk = line.strip() == "BEGIN BULK"
            continue
        if line == "ENDDATA":
            break
        if len(line) > 72:
            fail("line %d longer than 72 columns" % n)
        head = line[:8]
        fields = [line[8 + 16 * i: 24 + 16 * i].strip() for i in range(4)]
        if head.strip() == "*":
            if cur is None:
                fail("line %d: a continuation without a card" % n)
            cur[1].extend(fields)
        else:
            if not head.strip().endswith("*"):
                fail("line %d: not a large-field card: %r" % (n, head))
            cur = (head.strip()[:-1], fields)
            cards.append(cur)
    return cards

def num(s):
    return float(s) if s else 0.0

def rot(abc):
    a, b, c = abc
    ca, sa, cb, sb, cc, sc = math.cos(a), math.sin(a), math.cos(b), math.sin(b), math.cos(c), math.sin(c)
    return [[cc * cb, cc * sb * sa - sc * ca, cc * sb * ca + sc * sa],
            [sc * cb, sc * sb * sa + cc * ca, sc * sb * ca - cc * sa],
            [-sb, cb * sa, cb * ca]]

def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]

def unit(v):
    n = math.sqrt(sum(x * x for x in v)); return [x / n for x in v]

def geneig(K, M):
    n = len(M)
    L = [[0.0] * n for _ in range(n)]
    for i in range(n):
        for j in range(i + 1):
            s = M[i][j] - sum(L[i][k] * L[j][k] for k in range(j))
            L[i][j] = math.sqrt(s) if i == j else s / L[j][j]
    def solveL(b):
        y = [0.0] * n
        for i in range(n):
            y[i] = (b[i] - sum(L[i][k] * y[k] for k in range(i))) / L[i][i]
        return y
    X = [solveL([K[r][c] for r in range(n)]) for c in range(n)]      # columns of L^-1 K
    A = [solveL([X[c][r] for c in range(n)]) for r in range(n)]      # L^-1 (L^-1 K)^T
    for sweep in range(100):
        off = sum(A[i][j] ** 2 for i in range(n) for j in range(n) if i != j)
        if off < 1e-30 * sum(A[i][i] ** 2 for i in range(n)):
            break
        for p in range(n):
            for q in range(p + 1, n):
                if abs(A[p][q]) < 1e-300:
                    continue
                th = (A[q][q] - A[p][p]) / (2 * A[p][q])
                t = (1 if th >= 0 else -1) / (abs(th) + math.sqrt(th * th + 1))
                c = 1 / math.sqrt(t * t + 1); s = t * c
                for k in range(n):
                    akp, akq = A[k][p], A[k][q]
                    A[k][p], A[k][q] = c * akp - s * akq, s * akp + c * akq
                for k in range(n):
                    apk, aqk = A[p][k], A[q][k]
                    A[p][k], A[q][k] = c * apk - s * aqk, s * apk + c * aqk
    return sorted(A[i][i] for i in range(n))

def main():
    cards = read_cards(sys.argv[1])
    res = json.load(open(sys.argv[2]))
    grids, conm2, cord, pbush, cbush, rbe2, spc = {}, [], {}, {}, [], [], set()
    for name, f in cards:
        if name == "GRID":
            grids[int(f[0])] = [num(f[2]), num(f[3]), num(f[4])]
        elif name == "CONM2":
            conm2.append((int(f[1]), num(f[3]), [num(x) for x in f[8:14]]))
        elif name == "CORD2R":
            A, B, C = [num(x) for x in f[2:5]], [num(x) for x in f[5:8]], [num(x) for x in f[8:11]]
            z = unit([B[i] - A[i] for i in range(3)])
            y = unit(cross(z, [C[i] - A[i] for i in range(3)]))
            cord[int(f[0])] = (A, [cross(y, z), y, z])
        elif name == "PBUSH":
            if f[1] != "K" or f[8] != "B":
                fail("PBUSH %s: K in field 3 and B opening the continuation expected" % f[0])
            pbush[int(f[0])] = [num(x) for x in f[2:8]]
        elif name == "CBUSH":
            cbush.append((int(f[1]), int(f[2]), int(f[3]), int(f[7])))
        elif name == "RBE2":
            if f[2] != "123456":
                fail("RBE2 %s: CM %s, not 123456" % (f[0], f[2]))
            rbe2.append((int(f[1]), [int(x) for x in f[3:] if x]))
        elif name == "SPC1":
            spc.update(int(x) for x in f[2:] if x)
    mounts = res["design"]["mounts"]
    # the deck is the modes' state (contract 11.1: modes.operating_point, else the top level)
    op = res.get("modes_operating_point", res.get("operating_point"))
    rates = None
    if op is not None:
        st = [s for s in res["static"] if s["load"] == op][0]
        rates = [m["tangent_stiffness"] for m in st["mounts"]]
    if len(cbush) != len(mounts):
        fail("%d CBUSH cards for %d mounts" % (len(cbush), len(mounts)))
    for i, (pid, ga, gb, cid) in enumerate(cbush):
        m = mounts[i]
        A, axes = cord[cid]
        T = rot(m["orientation"])
        for a in range(3):
            if abs(A[a] - m["position"][a]) > 1e-9:
                fail("CORD2R %d origin %s, mount %s at %s" % (cid, A, m["name"], m["position"]))
            for k in range(3):
                if abs(axes[a][k] - T[k][a]) > 1e-9:
                    fail("CORD2R %d axis %d %s, mount %s's %s" % (cid, a, axes[a], m["name"], [T[j][a] for j in range(3)]))
        want = rates[i] if rates else m["stiffness"]
        if "attachment" in m and not rates:   # the series pair's (an operating point's
            kb = m["attachment"]["stiffness"]   # tangent_stiffness is the pair's already)
            want = [k * b / (k + b) for k, b in zip(want, kb)]
        for a in range(3):
            if abs(pbush[pid][a] - want[a]) > 1e-9 * abs(want[a]):
                fail("PBUSH %d K%d %r, mount %s's rate %r" % (pid, a + 1, pbush[pid][a], m["name"], want[a]))
    # assembly on the COG grids' DOFs
    cogs = [g for g, _, _ in conm2]
    col = {g: 6 * i for i, g in enumerate(cogs)}
    n = 6 * len(cogs)
    E = {}
    for g in cogs:
        E[g] = [[1.0 if c == col[g] + r else 0.0 for c in range(n)] for r in range(6)]
    for gn, deps in rbe2:
        for g in deps:
            r = [grids[g][i] - grids[gn][i] for i in range(3)]
            e = [[0.0] * n for _ in range(6)]
            for i in range(6):
                e[i][col[gn] + i] = 1.0
            # u + theta x r: (theta x r)_i = eps_ijk theta_j r_k
            for i in range(3):
                j, k = (i + 1) % 3, (i + 2) % 3
                e[i][col[gn] + 3 + j] += r[k]
                e[i][col[gn] + 3 + k] -= r[j]
            E[g] = e
    for g in spc:
        E[g] = [[0.0] * n for _ in range(6)]
    K = [[0.0] * n for _ in range(n)]
    for pid, ga, gb, cid in cbush:
        axes = cord[cid][1]
        D = [[E[ga][r][c] - E[gb][r][c] for c in range(n)] for r in range(6)]
        for a in range(6):
            v = [sum(axes[a % 3][k] * D[3 * (a // 3) + k][c] for k in range(3)) for c in range(n)]
            ka = pbush[pid][a]
            for r in range(n):
                if v[r]:
                    for c in range(n):
                        K[r][c] += ka * v[r] * v[c]
    M = [[0.0] * n for _ in range(n)]
    for g, m, I in conm2:
        o = col[g]
        for i in range(3):
            M[o + i][o + i] = m
        I11, I21, I22, I31, I32, I33 = I
        J = [[I11, -I21, -I31], [-I21, I22, -I32], [-I31, -I32, I33]]
        for i in range(3):
            for j in range(3):
                M[o + 3 + i][o + 3 + j] = J[i][j]
    lam = geneig(K, M)
    got = [math.sqrt(max(l, 0)) / (2 * math.pi) for l in lam]
    want = [md.get("static_rate_frequency_hz") or md["frequency_hz"] for md in res["modes"]]
    for i, (a, b) in enumerate(zip(got, want)):
        if abs(a - b) > 1e-6 * b:
            fail("mode %d: %.10g Hz from the BDF, %.10g Hz from vibopt" % (i + 1, a, b))
    print("bdf_check: %d cards, %d modes agree to 1e-6" % (len(cards), len(got)))

main()
