#!/usr/bin/python3
"""Golden data for tests/learning/sgd_golden_test.cc: scikit-learn's own SGDRegressor (and
StandardScaler) trained by partial_fit one sample at a time on stored streams.

Run with Debian's /usr/bin/python3 (python3-sklearn):

    /usr/bin/python3 tests/golden/learning/make_sgd_golden.py

writes tests/golden/learning/sgd_golden.json next to this script. Each case stores the stream
(X, y), the hyper-parameters and, after every sample, coef_, intercept_ and t_ (and for the
"pipeline" case the StandardScaler's mean_, var_, scale_ before the SGD step's transform).
"""
import json
import os

import numpy as np
import sklearn
from sklearn.linear_model import SGDRegressor
from sklearn.preprocessing import StandardScaler


def make_stream(rng, n, d, offset, scale, noise):
    X = rng.normal(size=(n, d)) * scale + offset
    w = rng.normal(size=d)
    y = X @ w + 0.3 + noise * rng.normal(size=n)
    return X, y


def run_case(name, X, y, alpha, eta0, power_t, fit_intercept, standardize):
    reg = SGDRegressor(loss="squared_error", penalty="l2", alpha=alpha,
                       learning_rate="invscaling", eta0=eta0, power_t=power_t,
                       fit_intercept=fit_intercept, average=False, shuffle=False)
    scaler = StandardScaler() if standardize else None
    coefs, intercepts, ts, means, variances, scales = [], [], [], [], [], []
    for i in range(X.shape[0]):
        xi = X[i:i + 1]
        if scaler is not None:
            scaler.partial_fit(xi)
            means.append(scaler.mean_.tolist())
            variances.append(scaler.var_.tolist())
            scales.append(scaler.scale_.tolist())
            xi = scaler.transform(xi)
        reg.partial_fit(xi, y[i:i + 1])
        coefs.append(reg.coef_.tolist())
        intercepts.append(float(reg.intercept_[0]))
        ts.append(float(reg.t_))
    case = {
        "name": name,
        "alpha": alpha, "eta0": eta0, "power_t": power_t,
        "fit_intercept": fit_intercept, "standardize": standardize,
        "X": X.tolist(), "y": y.tolist(),
        "coef": coefs, "intercept": intercepts, "t": ts,
    }
    if standardize:
        case.update({"scaler_mean": means, "scaler_var": variances, "scaler_scale": scales})
    return case


def main():
    rng = np.random.default_rng(20240611)
    cases = []
    # Raw features (no standardization): the bare SGD core.
    X, y = make_stream(rng, 300, 8, 0.0, 1.0, 0.05)
    cases.append(run_case("core", X, y, 1e-3, 0.05, 0.25, True, False))
    # Strong penalty: 1 − η α < 0 for the first steps, so sklearn's max(0, ·) clamps the shrink;
    # no intercept.
    X, y = make_stream(rng, 120, 5, 0.0, 1.0, 0.1)
    cases.append(run_case("strong_penalty_no_intercept", X, y, 20.0, 0.1, 0.5, False, False))
    # Online standardization in front: features with offsets, mixed scales, one constant feature.
    X, y = make_stream(rng, 300, 6, np.array([5.0, -2.0, 0.0, 100.0, 0.5, 0.0]),
                       np.array([0.01, 3.0, 1.0, 20.0, 0.2, 1.0]), 0.05)
    X[:, 5] = 1.25
    cases.append(run_case("pipeline", X, y, 1e-4, 0.01, 0.25, True, True))
    out = {"sklearn_version": sklearn.__version__, "numpy_version": np.__version__,
           "cases": cases}
    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "sgd_golden.json")
    with open(path, "w") as f:
        json.dump(out, f)
        f.write("\n")
    print(f"wrote {path} with sklearn {sklearn.__version__}")


if __name__ == "__main__":
    main()
