#!/usr/bin/python3
"""Reference solutions of the discrete algebraic Riccati equation for tests/control.

Independent implementation: scipy.linalg.solve_discrete_are (generalized Schur / QZ method of the
symplectic pencil, Arnold & Laub 1984), and the gain K = (R + B^T X B)^-1 B^T X A with numpy.

Run from the repository root:
    /usr/bin/python3 tests/golden/control/make_dare_golden.py \
        > tests/golden/control/dare_golden.json
Seeded, so the output is reproducible for a given numpy/scipy (recorded in the file).
"""
import json
import sys

import numpy as np
import scipy
import scipy.linalg


def random_case(rng, n, m, unstable):
    A = rng.normal(size=(n, n))
    if unstable:
        A *= 1.5 / max(abs(np.linalg.eigvals(A)))  # spectral radius 1.5
    else:
        A *= 0.8 / max(abs(np.linalg.eigvals(A)))
    B = rng.normal(size=(n, m))
    C = rng.normal(size=(n, n))
    Q = C.T @ C
    D = rng.normal(size=(m, m))
    R = D.T @ D + 0.1 * np.eye(m)
    return A, B, Q, R


def drone_case(dt):
    """The drone's ZOH model (A^2 = 0 closed form) with the default LQR weights (Bryson's rule)."""
    m, g, thrust_max, tilt = 0.032, 9.81, 0.556788224, 0.35
    Ac = np.zeros((6, 6))
    Ac[0:3, 3:6] = np.eye(3)
    Bc = np.zeros((6, 3))
    Bc[3, 2], Bc[4, 1], Bc[5, 0] = g, -g, 1.0 / m
    A = np.eye(6) + Ac * dt
    B = (np.eye(6) * dt + Ac * dt * dt / 2.0) @ Bc
    hover = m * g
    Q = np.diag([1 / 0.2**2] * 3 + [1 / 0.5**2] * 3)
    R = np.diag([1 / min(thrust_max - hover, hover) ** 2, 1 / tilt**2, 1 / tilt**2])
    return A, B, Q, R


def solve(name, A, B, Q, R):
    X = scipy.linalg.solve_discrete_are(A, B, Q, R)
    X = 0.5 * (X + X.T)
    K = np.linalg.solve(R + B.T @ X @ B, B.T @ X @ A)
    residual = X - (A.T @ X @ A - A.T @ X @ B @ K + Q)
    rho = max(abs(np.linalg.eigvals(A - B @ K)))
    assert rho < 1.0, name
    return {
        "name": name,
        "A": A.tolist(), "B": B.tolist(), "Q": Q.tolist(), "R": R.tolist(),
        "X": X.tolist(), "K": K.tolist(),
        "scipy_relative_residual": float(np.linalg.norm(residual) / np.linalg.norm(X)),
        "closed_loop_spectral_radius": float(rho),
    }


def main():
    rng = np.random.default_rng(20040801)
    cases = []
    for i, (n, m) in enumerate([(1, 1), (2, 1), (3, 1), (3, 2), (4, 2), (5, 3), (6, 3), (8, 2)]):
        for unstable in (False, True):
            A, B, Q, R = random_case(rng, n, m, unstable)
            kind = "unstable" if unstable else "stable"
            cases.append(solve(f"random_{kind}_n{n}_m{m}", A, B, Q, R))
    # Rank-deficient Q (PSD, not PD) with a detectable pair.
    A = np.array([[1.1, 0.3], [0.0, 0.7]])
    B = np.array([[0.0], [1.0]])
    Q = np.array([[1.0, 0.0], [0.0, 0.0]])
    R = np.array([[0.5]])
    cases.append(solve("singular_q_unstable_a", A, B, Q, R))
    # Singular A (the doubling algorithm does not need A invertible).
    A = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [0.0, 0.0, 0.0]])
    B = np.array([[0.0], [0.0], [1.0]])
    cases.append(solve("singular_a_shift", A, B, np.eye(3), np.array([[2.0]])))
    for dt in (0.02, 0.01):
        A, B, Q, R = drone_case(dt)
        cases.append(solve(f"drone_default_weights_dt{dt}", A, B, Q, R))
    json.dump({
        "generator": "tests/golden/control/make_dare_golden.py",
        "numpy": np.__version__,
        "scipy": scipy.__version__,
        "cases": cases,
    }, sys.stdout, indent=1)
    sys.stdout.write("\n")


if __name__ == "__main__":
    main()
