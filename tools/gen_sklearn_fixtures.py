#!/usr/bin/env python3
"""Writes the scikit-learn oracle fixtures for tests/tree_sklearn.rs (run by hand; CI never runs it).

Pinned: scikit-learn==1.9.1, numpy==2.4.6 (Python 3.11). Set up with
    python3 -m venv venv && venv/bin/pip install scikit-learn==1.9.1 numpy==2.4.6
and run from the repository root:
    venv/bin/python tools/gen_sklearn_fixtures.py

Each fixture tests/data/sklearn/<name>.json holds X (row-major, float64 as generated; sklearn
casts it to float32 itself), y (0/1), the classifier parameters, random_state and the splitter
seed sklearn derives from it (RandomState(random_state).randint(0, 2**31 - 1)), the sklearn and
numpy versions, whether exact ties are expected ("tie_tolerant"), and the fitted tree_ arrays.
"""
import json
import os
import sys

import numpy as np
import sklearn
from sklearn.tree import DecisionTreeClassifier

OUT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests", "data", "sklearn")
RAND_R_MAX = 2**31 - 1


def splitter_seed(random_state):
    return int(np.random.RandomState(random_state).randint(0, RAND_R_MAX))


def write(name, X, y, params, random_state, tie_tolerant, note, sample_weight=None):
    clf = DecisionTreeClassifier(random_state=random_state, **params)
    clf.fit(X, y, sample_weight=sample_weight)
    unpruned = {k: v for k, v in params.items() if k != "ccp_alpha"}
    path = DecisionTreeClassifier(random_state=random_state, **unpruned).cost_complexity_pruning_path(
        X, y, sample_weight=sample_weight)
    t = clf.tree_
    doc = {
        "name": name,
        "note": note,
        "sklearn_version": sklearn.__version__,
        "numpy_version": np.__version__,
        "params": params,
        "random_state": random_state,
        "splitter_seed": splitter_seed(random_state),
        "tie_tolerant": tie_tolerant,
        "n_features": int(X.shape[1]),
        "X": [[float(v) for v in row] for row in X],
        "y": [int(v) for v in y],
        "sample_weight": None if sample_weight is None else [float(v) for v in sample_weight],
        "ccp_path": [float(v) for v in path.ccp_alphas],
        "tree": {
            "node_count": int(t.node_count),
            "feature": [int(v) for v in t.feature],
            "threshold": [float(v) for v in t.threshold],
            "children_left": [int(v) for v in t.children_left],
            "children_right": [int(v) for v in t.children_right],
            "n_node_samples": [int(v) for v in t.n_node_samples],
            "weighted_n_node_samples": [float(v) for v in t.weighted_n_node_samples],
            "impurity": [float(v) for v in t.impurity],
            "value": [[float(v) for v in t.value[i, 0, :]] for i in range(t.node_count)],
        },
    }
    os.makedirs(OUT, exist_ok=True)
    path = os.path.join(OUT, name + ".json")
    with open(path, "w") as f:
        json.dump(doc, f, separators=(",", ":"))
        f.write("\n")
    print(f"{path}: {t.node_count} nodes, depth {clf.get_depth()}")


def continuous(rng, n, d, noise):
    X = np.round(rng.normal(size=(n, d)) * 10.0, 4)
    s = X[:, 0] - 0.5 * X[:, 1] + 0.3 * X[:, 2] * X[:, min(3, d - 1)] / 10.0
    y = (s + rng.normal(scale=noise, size=n) > 1.0).astype(int)
    return X, y


def grit_shaped(rng, n):
    """Nine columns in GRIT's feature order with GRIT-like ranges and defaults."""
    path = np.round(rng.uniform(0, 90, n), 3)
    in_lane = rng.integers(0, 2, n).astype(float)
    speed = np.round(np.clip(rng.normal(7, 4, n), -0.2, 16), 3)
    acc = np.round(rng.normal(0, 1.2, n), 3)
    angle = np.round(rng.normal(0, 0.12, n), 4)
    has_front = rng.random(n) < 0.4
    front_d = np.where(has_front, np.round(rng.uniform(2, 60, n), 2), 100.0)
    front_v = np.where(has_front, np.round(rng.uniform(0, 14, n), 2), 20.0)
    has_onc = rng.random(n) < 0.3
    onc_d = np.where(has_onc, np.round(rng.uniform(-15, 90, n), 2), 100.0)
    onc_v = np.where(has_onc, np.round(rng.uniform(0, 14, n), 2), 20.0)
    X = np.column_stack([path, in_lane, speed, acc, angle, front_d, front_v, onc_d, onc_v])
    logit = 1.5 * in_lane - 0.25 * (speed - 7) + 8.0 * angle - 0.02 * path + 0.5 * (onc_d < 20)
    y = (rng.random(n) < 1 / (1 + np.exp(-logit))).astype(int)
    return X, y


def main():
    if sklearn.__version__ != "1.9.1":
        print(f"warning: fixtures are pinned to scikit-learn 1.9.1, found {sklearn.__version__}", file=sys.stderr)
    rng = np.random.default_rng(20261214)

    X, y = continuous(rng, 400, 5, 2.0)
    write("continuous_gini", X, y, {"criterion": "gini"}, 0, False,
          "400x5 continuous, Gini, unlimited depth, no class weights: exact match expected")

    X, y = continuous(rng, 800, 6, 3.0)
    base = {"criterion": "entropy", "max_depth": 7, "min_samples_leaf": 10, "class_weight": "balanced"}
    write("continuous_entropy_balanced", X, y, base, 1, False,
          "800x6 continuous, entropy, depth 7, min_samples_leaf 10, balanced: exact match expected")
    write("continuous_entropy_ccp", X, y, dict(base, ccp_alpha=0.005), 1, False,
          "same data with ccp_alpha 0.005: exact match expected")

    X, y = continuous(rng, 600, 4, 2.5)
    write("continuous_entropy_deep", X, y, {"criterion": "entropy", "class_weight": "balanced"}, 7, False,
          "600x4 continuous, entropy, balanced, unlimited depth (many pure-child splits): exact")

    Xc, yc = continuous(rng, 800, 5, 2.0)
    B = rng.integers(0, 2, size=(800, 3)).astype(float)
    yb = ((yc + B[:, 0] + B[:, 1] * B[:, 2]) >= 2).astype(int)
    yb = np.where(rng.random(800) < 0.1, 1 - yb, yb)
    Xb = np.column_stack([Xc[:, :2], B, Xc[:, 2:]])
    write("binary_features", Xb, yb,
          {"criterion": "entropy", "max_depth": 7, "class_weight": "balanced", "ccp_alpha": 0.002}, 3, True,
          "800x8 with 3 binary columns, ccp 0.002: exact ties possible (tie-tolerant)")

    # Few distinct values and random sample weights: the order in which weights are summed
    # (sklearn's introsort of equal values, its in-place partition) shows in the last bits.
    X = rng.integers(0, 12, size=(700, 4)).astype(float) / 4.0
    y = ((X[:, 0] + X[:, 1] * X[:, 2] / 3.0 + rng.normal(scale=1.0, size=700)) > 2.5).astype(int)
    sw = np.round(rng.uniform(0.1, 3.0, 700), 3)
    write("weighted_discrete", X, y, {"criterion": "entropy", "max_depth": 8, "class_weight": "balanced"}, 5, False,
          "700x4 with 12 levels per feature and random sample weights, entropy, depth 8, balanced",
          sample_weight=sw)

    X, y = grit_shaped(rng, 1500)
    grit = {"criterion": "entropy", "max_depth": 7, "min_samples_leaf": 1, "class_weight": "balanced"}
    write("grit_shaped", X, y, dict(grit, ccp_alpha=0.002976351441631319), 0, True,
          "GRIT-shaped: 9 features in GRIT order (column 1 binary, default-valued columns), "
          "entropy, depth 7, balanced, heckstrasse ccp_alpha")
    write("grit_shaped_unpruned", X, y, grit, 0, True,
          "the GRIT-shaped data without pruning (tie-tolerant)")


if __name__ == "__main__":
    main()
