#!/usr/bin/env python3
"""Outside check of the state-space export (issue 10 item 3).

Runs `scole run SPEC --mat FILE` for a cantilever and for the lab, loads the .mat with SciPy's
loadmat (a reader independent of libmatio, which wrote it) and checks
  - eig(A) = +-i w of the modes (frequencies_hz in the file) in the undamped case, and the
    cantilever's x-z bending frequencies against a NumPy Euler-Bernoulli model built here,
  - the DC gain -C A^-1 B + D against a static solve of that NumPy stiffness matrix (and the
    closed forms L^3/(3 EI), L/EI, L^2/(2 EI)), with every mode in the model,
  - with damping: eig(A) = -zeta w +- i w sqrt(1 - zeta^2); with Eq. 19 actuators the poles a.
Usage: state_space_mat_check.py SCOLE_EXE WORK_DIR. Exit 77 (CTest: skipped) without SciPy.
"""
import json
import os
import subprocess
import sys

try:
    import numpy as np
    import scipy.io
    import scipy.linalg
except ImportError as e:  # an optional outside tool: skip with a message, never fail
    print(f"SKIP: SciPy/NumPy not available ({e}); install python3-scipy (scripts/test-packages.txt)")
    sys.exit(77)

SCOLE, WORK = sys.argv[1], sys.argv[2]
os.makedirs(WORK, exist_ok=True)
failures = []


def check(ok, what):
    print(("ok:   " if ok else "FAIL: ") + what)
    if not ok:
        failures.append(what)


def run(name, spec):
    spec_path = os.path.join(WORK, name + ".json")
    mat_path = os.path.join(WORK, name + ".mat")
    with open(spec_path, "w") as f:
        json.dump(spec, f)
    p = subprocess.run([SCOLE, "run", spec_path, "--mat", mat_path, "--compact"], capture_output=True, text=True)
    if p.returncode != 0:
        print(p.stderr)
        sys.exit(f"scole run {name} failed ({p.returncode})")
    return scipy.io.loadmat(mat_path), json.loads(p.stdout)


def names(cell):
    return [str(c[0][0]) if c[0].size else "" for c in cell]


def match_error(got, want, scale):
    """Largest distance from each wanted eigenvalue to its nearest computed one (each used once), / scale."""
    left = list(got)
    worst = 0.0
    for x in sorted(want, key=abs):
        i = int(np.argmin([abs(g - x) for g in left]))
        worst = max(worst, abs(left.pop(i) - x) / scale(x))
    return worst


def rel(a, b):
    return abs(a - b) / max(abs(b), 1e-300)


# ---- cantilever along x, clamped at node 0 (the SCOLE mast tube) -----------------------------
L, N = 10.0, 8
EI, GJ, EA, m, r2 = 1648.0, 1263.0, 3.9714e6, 0.01391, 8.302e-4
K_ALL = 6 * N  # every mode of the model: the modal DC gain is K^-1 exactly
cantilever = {
    "nodes": [[0, 0, 0], [L, 0, 0]],
    "node_names": {"root": 0, "tip": 1},
    "members": [{"from": "root", "to": "tip", "EI": EI, "GJ": GJ, "EA": EA, "mass_per_length": m, "Ixx_over_m": r2, "elements": N}],
    "supports": ["root"],
}
ports = {
    "inputs": [{"node": "tip", "kind": "force", "direction": "z"}, {"node": "tip", "kind": "moment", "direction": "y"}],
    "outputs": [{"node": "tip", "kind": "displacement", "direction": "z"}, {"node": "tip", "kind": "rotation", "direction": "y"},
                {"node": "tip", "kind": "velocity", "direction": "z"}],
}
mat, result = run("cantilever", {"kind": "state-space", "model": cantilever,
                                 "params": dict(ports, modes=K_ALL, damping=0.0, rigid_modes="drop")})
A, B, C, D = mat["A"], mat["B"], mat["C"], mat["D"]
f_hz = mat["frequencies_hz"].ravel()
check(A.shape == (2 * K_ALL, 2 * K_ALL) and B.shape == (2 * K_ALL, 2) and C.shape == (3, 2 * K_ALL) and D.shape == (3, 2),
      f"shapes A {A.shape}, B {B.shape}, C {C.shape}, D {D.shape}")
check(not D.any(), "D = 0")
check(names(mat["input_names"]) == ["force_z@tip", "moment_y@tip"], f"input_names {names(mat['input_names'])}")
check(names(mat["output_names"]) == ["displacement_z@tip", "rotation_y@tip", "velocity_z@tip"], f"output_names {names(mat['output_names'])}")
check(names(mat["state_names"])[:2] == ["q1", "q2"] and names(mat["state_names"])[K_ALL] == "q1_dot", "state_names q1.. q1_dot..")
check(np.array_equal(A, np.array(result["A"])), "the .mat A is the JSON A, bit for bit")

# eig(A) = +-i w
w = 2 * np.pi * f_hz
ev = np.linalg.eigvals(A)
expected = np.concatenate([1j * w, -1j * w])
err = match_error(ev, expected, abs)
check(err < 1e-8, f"eig(A) = +-i w of the {K_ALL} modes (max rel. error {err:.2e})")
check(np.max(np.abs(ev.real)) < 1e-8 * np.max(w), "undamped: eig(A) on the imaginary axis")

# An independent Euler-Bernoulli model of the x-z bending (DOFs per node: w = u_z, theta = dw/dx = -r_y).
h = L / N
ke = EI / h**3 * np.array([[12, 6 * h, -12, 6 * h], [6 * h, 4 * h * h, -6 * h, 2 * h * h],
                           [-12, -6 * h, 12, -6 * h], [6 * h, 2 * h * h, -6 * h, 4 * h * h]])
me = m * h / 420 * np.array([[156, 22 * h, 54, -13 * h], [22 * h, 4 * h * h, 13 * h, -3 * h * h],
                             [54, 13 * h, 156, -22 * h], [-13 * h, -3 * h * h, -22 * h, 4 * h * h]])
K = np.zeros((2 * N + 2, 2 * N + 2))
M = np.zeros_like(K)
for e in range(N):
    i = slice(2 * e, 2 * e + 4)
    K[i, i] += ke
    M[i, i] += me
K, M = K[2:, 2:], M[2:, 2:]  # clamped root
w_xz = np.sqrt(scipy.linalg.eigh(K, M, eigvals_only=True))
near = [np.min(np.abs(w - x)) / x for x in w_xz]
check(max(near) < 1e-7, f"every x-z bending frequency of the NumPy model is a mode of the file (max rel. {max(near):.1e})")
beta1 = 1.8751040687
w1_closed = beta1**2 * np.sqrt(EI / (m * L**4))
check(rel(w_xz[0], w1_closed) < 1e-5, f"first bending frequency {w_xz[0] / 2 / np.pi:.6f} Hz vs closed form {w1_closed / 2 / np.pi:.6f} Hz")

# DC gain -C A^-1 B + D against the NumPy static solve.
G = -C @ np.linalg.solve(A, B) + D
f_tip = np.zeros(2 * N)
f_tip[-2] = 1.0  # unit tip force along z
mom_tip = np.zeros(2 * N)
mom_tip[-1] = -1.0  # unit moment about +y = -1 on theta
u_f = np.linalg.solve(K, f_tip)
u_m = np.linalg.solve(K, mom_tip)
static = np.array([[u_f[-2], u_m[-2]], [-u_f[-1], -u_m[-1]]])  # rows: u_z, r_y = -theta
for (i, j), closed in {(0, 0): L**3 / (3 * EI), (1, 1): L / EI, (0, 1): -L**2 / (2 * EI), (1, 0): -L**2 / (2 * EI)}.items():
    check(rel(static[i, j], closed) < 1e-10, f"NumPy static [{i},{j}] {static[i, j]:.10g} = closed form {closed:.10g}")
    check(rel(G[i, j], static[i, j]) < 1e-8, f"DC gain [{i},{j}] {G[i, j]:.10g} = static solve {static[i, j]:.10g} (rel {rel(G[i, j], static[i, j]):.1e})")
check(np.max(np.abs(G[2])) < 1e-9 * L**3 / EI, "a velocity output has no static gain")

# Damped, with the first-order actuators of Eq. 19.
zeta, a, b = 0.02, -10.0, 1.0
mat, _ = run("cantilever-damped", {"kind": "state-space", "model": cantilever,
                                   "params": dict(ports, modes=6, damping=zeta, actuator_dynamics=True, actuator_a=a, actuator_b=b)})
w6 = 2 * np.pi * mat["frequencies_hz"].ravel()
want = np.concatenate([-zeta * w6 + 1j * w6 * np.sqrt(1 - zeta**2), -zeta * w6 - 1j * w6 * np.sqrt(1 - zeta**2), [a, a]])
err = match_error(np.linalg.eigvals(mat["A"]), want, abs)
check(mat["A"].shape == (14, 14) and err < 1e-8, f"damped + actuators: eig(A) = -zeta w +- i w sqrt(1 - zeta^2) and a twice (max rel. {err:.1e})")
check(names(mat["state_names"])[12:] == ["F:force_z@tip", "F:moment_y@tip"], "actuator states named")

# ---- the lab (defaults: thrusters at mast tip and hub, shuttle torquers; 10 modes) -----------
mat, result = run("lab", {"kind": "state-space"})
n = 20
check(mat["A"].shape == (n, n) and mat["B"].shape == (n, 7) and mat["C"].shape == (7, n), f"lab: A {mat['A'].shape}, B {mat['B'].shape}")
check(names(mat["input_names"])[0] == "force_x@mast_tip" and names(mat["output_names"])[-1] == "rotation_z@mast_base", "lab: default port names")
f_hz_lab = mat["frequencies_hz"].ravel()
w = 2 * np.pi * f_hz_lab
zeta = mat["damping"].ravel()
want = np.concatenate([-zeta * w + 1j * w * np.sqrt(1 - zeta**2), -zeta * w - 1j * w * np.sqrt(1 - zeta**2)])
# Mode 1 (yaw about the cable, 0 Hz) is a double integrator: a Jordan block, whose computed
# eigenvalues scatter by ~sqrt(eps |A|); so relative to the largest pole there.
err = match_error(np.linalg.eigvals(mat["A"]), want, lambda x: np.max(np.abs(want)))
check(f_hz_lab[0] == 0.0 and err < 1e-6, f"lab: eig(A) = the damped modal poles, mode 1 the yaw double integrator (max error / |pole|max {err:.1e})")
# Without it (rigid_modes = drop): every pole to 1e-8 of itself, and a DC gain that is symmetric
# (collocated ports: G = Phi_s W^-2 Phi_a^T with Phi_s = Phi_a) and positive semi-definite.
mat_d, result_d = run("lab-drop", {"kind": "state-space", "params": {"rigid_modes": "drop"}})
check(result_d["dropped_rigid_modes"] == [1], f"lab: dropped rigid modes {result_d['dropped_rigid_modes']}")
wd = 2 * np.pi * mat_d["frequencies_hz"].ravel()
zd = mat_d["damping"].ravel()
want = np.concatenate([-zd * wd + 1j * wd * np.sqrt(1 - zd**2), -zd * wd - 1j * wd * np.sqrt(1 - zd**2)])
err = match_error(np.linalg.eigvals(mat_d["A"]), want, abs)
check(err < 1e-8, f"lab, rigid mode dropped: eig(A) = the damped modal poles (max rel. {err:.1e})")
G = -mat_d["C"] @ np.linalg.solve(mat_d["A"], mat_d["B"]) + mat_d["D"]
Phi = mat_d["B"][10:, :].T  # inputs x modes
G_modal = Phi @ np.diag(1 / wd**2) @ Phi.T
check(np.max(np.abs(G - G_modal)) < 1e-9 * np.max(np.abs(G_modal)), "lab: DC gain = Phi W^-2 Phi^T (collocated)")
check(np.min(np.linalg.eigvalsh(0.5 * (G + G.T))) > -1e-12 * np.max(np.abs(G)), "lab: collocated DC gain positive semi-definite")
check(np.allclose(mat["frequencies_hz"].ravel(), result["frequencies_hz"], rtol=0, atol=0), "lab: frequencies as in the JSON")
# Collocation: C = [B^T, 0] for the default ports (displacement for a force, rotation for a moment).
Bm, Cm = mat["B"], mat["C"]
check(np.max(np.abs(Cm[:, :10] - Bm[10:, :].T)) < 1e-14 * np.max(np.abs(Bm)) and not Cm[:, 10:].any(), "lab: collocated C = [B^T, 0]")

print(f"{len(failures)} failed")
sys.exit(1 if failures else 0)
