# fwd_modes.py: an independent check that problems/fwd-pendulum.problem's analysis modes follow
# the contract's rule for dynamic rates at an operating point, k*(f) = k_t g(f) (part three):
# k_t from results.json's tangent_stiffness at each analysis' own operating point (the modes'
# at modes_operating_point, each sweep's at its own: contract 11.1), the mounts' positions
# and orientations from its design block, the body and the dynamic forms as the
# problem file writes them (below); pure Python (Cholesky, Jacobi), each mode iterated to its
# own frequency. usage: python3 tests/tools/fwd_modes.py results.json (exit 1 on a mismatch)
# The torque rod is a link (contract 10.5): its body (1.3 kg, COG at the midpoint of the
# ends the file writes, inertia m L^2 / 12 across and m r^2 / 2, r = 10 mm, about the rod)
# is rebuilt here from the file's numbers as I_t (1 - e e^T) + I_r e e^T; its bushings'
# rotational rates (results.json design.mounts[].rotational_stiffness) act on the rotation
# difference of their ends, at no dynamic form (contract 10.4).
import json, math, sys
r = json.load(open(sys.argv[1]))
I = [[13.2, 0.82, -1.9], [0.82, 8.1, 0.61], [-1.9, 0.61, 12.4]]
# products of inertia in CAD convention (Ixy = integral of x y dm): tensor has -Ixy off-diagonal
J = [[I[0][0], -I[0][1], -I[0][2]], [-I[1][0], I[1][1], -I[1][2]], [-I[2][0], -I[2][1], I[2][2]]]
ends = [[-0.330, 0.060, -0.270], [-0.510, 0.060, -0.290]]   # the link's from and to
mr = 1.3
L = math.sqrt(sum((ends[1][i] - ends[0][i]) ** 2 for i in range(3)))
e = [(ends[1][i] - ends[0][i]) / L for i in range(3)]
It, Ir = mr * L * L / 12, mr * 0.01 ** 2 / 2
Jr = [[It * ((i == j) - e[i] * e[j]) + Ir * e[i] * e[j] for j in range(3)] for i in range(3)]
bodies = {"powertrain": (0, 168.0, J, [0.012, -0.035, 0.028]),
          "torque-rod": (1, mr, Jr, [(ends[0][i] + ends[1][i]) / 2 for i in range(3)])}
n = 6 * len(bodies)
names = ["engine-hydromount", "transmission-mount", "torque-rod.from", "torque-rod.to"]
dm = {d["name"]: d for d in r["design"]["mounts"]}
assert [d["name"] for d in r["design"]["mounts"]] == names, list(dm)
# g(f): the hydromount's w one-pole form (11 Hz, 40 deg), its u v ratio 1.3; the
# transmission mount 1.25, the rod's bushings 1.4 (storage ratios; the loss does not move
# modes)
t = math.tan(40 * math.pi / 180); s = t + math.sqrt(t * t + 1); rh, fch = s * s, 11 * s
def g(mi, a, f):
    if mi == 0:
        if a == 2:
            x = f / fch; return (1 + rh * x * x) / (1 + x * x)
        return 1.3
    return 1.25 if mi == 1 else 1.4
def tangents(load):
    st = next(c for c in r["static"] if c["load"] == load)
    return [next(x for x in st["mounts"] if x["name"] == nm)["tangent_stiffness"] for nm in names]
kr = [dm[nm].get("rotational_stiffness", [0, 0, 0]) for nm in names]
assert kr[2][0] > 0 and kr[0] == [0, 0, 0], kr
def rot(a, b, c):
    ca, sa, cb, sb, cc, sc = math.cos(a), math.sin(a), math.cos(b), math.sin(b), math.cos(c), math.sin(c)
    Rx = [[1, 0, 0], [0, ca, -sa], [0, sa, ca]]; Ry = [[cb, 0, sb], [0, 1, 0], [-sb, 0, cb]]
    Rz = [[cc, -sc, 0], [sc, cc, 0], [0, 0, 1]]
    mm = lambda A, B: [[sum(A[i][k] * B[k][j] for k in range(3)) for j in range(3)] for i in range(3)]
    return mm(Rz, mm(Ry, Rx))
def rows(nm):
    """The mount's local translational and rotational rows over all n DOFs."""
    d = dm[nm]; T = rot(*d["orientation"]); pos = d["position"]
    tr = [[0.0] * n for _ in range(3)]; ro = [[0.0] * n for _ in range(3)]
    for end, sign in ((d["body"], 1.0), (d["to"], -1.0)):
        if end == "ground":
            continue
        bi, _, _, cog = bodies[end]; rr = [pos[i] - cog[i] for i in range(3)]
        # global displacement at the mount: x + theta x r = A q, A = [I | -[r]x]
        A = [[1, 0, 0, 0, rr[2], -rr[1]], [0, 1, 0, -rr[2], 0, rr[0]], [0, 0, 1, rr[1], -rr[0], 0]]
        for a in range(3):
            for j in range(6):
                tr[a][6 * bi + j] += sign * sum(T[k][a] * A[k][j] for k in range(3))  # T^T A
            for j in range(3):
                ro[a][6 * bi + 3 + j] += sign * T[j][a]                               # T^T E_r
    return tr, ro
R = [rows(nm) for nm in names]
def K_at(f, kt, static=False):   # static: the tangent rates alone (g = 1)
    K = [[0.0] * n for _ in range(n)]
    for mi in range(len(names)):
        tr, ro = R[mi]
        for a in range(3):
            gf = 1.0 if static else g(mi, a, f)
            for G, k in ((tr[a], kt[mi][a] * gf), (ro[a], kr[mi][a])):
                if k == 0:
                    continue
                for i in range(n):
                    if G[i] == 0:
                        continue
                    for j in range(n):
                        K[i][j] += k * G[i] * G[j]
    return K
M = [[0.0] * n for _ in range(n)]
for bi, m, Jb, _ in bodies.values():
    for i in range(3):
        M[6 * bi + i][6 * bi + i] = m
        for j in range(3): M[6 * bi + 3 + i][6 * bi + 3 + j] = Jb[i][j]
def chol(A):
    n = len(A); L = [[0.0] * n for _ in range(n)]
    for i in range(n):
        for j in range(i + 1):
            s_ = A[i][j] - sum(L[i][k] * L[j][k] for k in range(j))
            L[i][j] = math.sqrt(s_) if i == j else s_ / L[j][j]
    return L
def inv_lower(L):
    n = len(L); X = [[0.0] * n for _ in range(n)]
    for c in range(n):
        for i in range(n):
            s_ = (1.0 if i == c else 0.0) - sum(L[i][k] * X[k][c] for k in range(i))
            X[i][c] = s_ / L[i][i]
    return X
Li = inv_lower(chol(M))
def eig(K):
    A = [[sum(Li[i][a] * K[a][b] * Li[j][b] for a in range(n) for b in range(n)) for j in range(n)] for i in range(n)]
    for sweep in range(100):
        off = sum(A[i][j] ** 2 for i in range(n) for j in range(n) if i != j)
        if off < 1e-30 * sum(A[i][i] ** 2 for i in range(n)): break
        for p in range(n):
            for q in range(p + 1, n):
                if A[p][q] == 0: continue
                th = 0.5 * math.atan2(2 * A[p][q], A[q][q] - A[p][p]); c, s_ = math.cos(th), math.sin(th)
                for k in range(n):
                    akp, akq = A[k][p], A[k][q]; A[k][p], A[k][q] = c * akp - s_ * akq, s_ * akp + c * akq
                for k in range(n):
                    apk, aqk = A[p][k], A[q][k]; A[p][k], A[q][k] = c * apk - s_ * aqk, s_ * apk + c * aqk
    return sorted(math.sqrt(max(A[i][i], 0)) / (2 * math.pi) for i in range(n))
def modes_at(load):   # each mode iterated to its own frequency at load's tangents
    kt, fs = tangents(load), []
    for rmode in range(n):
        f = eig(K_at(0, kt))[rmode]
        for it in range(200):
            fn = eig(K_at(f, kt))[rmode]
            if abs(fn - f) < 1e-12 * f: break
            f = fn
        fs.append(f)
    return fs
ok = True
fs = modes_at(r["modes_operating_point"])
for rmode in range(n):
    f = fs[rmode]
    got = r["modes"][rmode]["frequency_hz"]
    good = abs(got - f) <= 1e-7 * f   # results.json keeps 10 digits
    if not good:
        print("fwd_modes: mode %d: vibopt %.9f Hz, k_t g(f) gives %.9f Hz" % (rmode + 1, got, f))
    ok &= good
# the static-rate frequencies beside them (the tangents alone), as sets
st0 = eig(K_at(0, tangents(r["modes_operating_point"]), static=True))
got0 = sorted(m_["static_rate_frequency_hz"] for m_ in r["modes"])
for a_, b_ in zip(got0, st0):
    if not abs(a_ - b_) <= 1e-7 * b_:
        print("fwd_modes: static-rate frequency %.9f Hz, the tangents give %.9f Hz" % (a_, b_))
        ok = False
# the TRA block's roll mode (1-based in results.json) at the same rule
tra = r["tra"]
fr = fs[tra["roll_mode"] - 1]
if not abs(tra["roll_mode_frequency_hz"] - fr) <= 1e-7 * fr:
    print("fwd_modes: TRA roll mode %.9f Hz, k_t g(f) gives %.9f Hz" % (tra["roll_mode_frequency_hz"], fr))
    ok = False
# the natural frequencies a sweep puts on its grid: the modes at its own operating point
for h in r["harmonic"]:
    hs = modes_at(h["operating_point"])
    for v in h["natural_frequencies_hz"]:
        if not any(abs(v - x) <= 1e-7 * x for x in hs):
            print("fwd_modes: harmonic %s: natural frequency %.9f Hz is no k_t g(f) mode" % (h["name"], v))
            ok = False
sys.exit(0 if ok else 1)
