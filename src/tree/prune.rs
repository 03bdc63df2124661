//! Minimal cost-complexity pruning with scikit-learn's `ccp_alpha` meaning
//! (`_tree.pyx::_cost_complexity_prune`, version 1.9.1).
//!
//! The risk of a node is `R(t) = weighted_n(t) · impurity(t) / weighted_n(root)`; the risk of
//! a branch `R(T_t)` is the sum over its leaves. Repeatedly, the internal node with the smallest
//! effective alpha `(R(t) − R(T_t)) / (|leaves(T_t)| − 1)` (lowest index on ties) is collapsed
//! into a leaf, as long as that effective alpha is `<= ccp_alpha`. The pruned tree is
//! re-numbered in pre-order. Sums are accumulated in sklearn's order so that ties between
//! branches break the same way.

use super::cart::{CartNode, CartTree};

/// Which nodes of `tree` become leaves when pruned with `ccp_alpha` (`true` = leaf of the
/// pruned tree; nodes below a pruned leaf are `false` and not part of the pruned tree), and the
/// sequence of effective alphas at which branches were pruned.
pub fn pruned_leaves(tree: &CartTree, ccp_alpha: f64) -> (Vec<bool>, Vec<f64>) {
    let n = tree.nodes.len();
    let total = tree.nodes[0].weighted_n_node_samples;
    let r_node: Vec<f64> = tree
        .nodes
        .iter()
        .map(|nd| nd.weighted_n_node_samples * nd.impurity / total)
        .collect();
    let mut parent = vec![usize::MAX; n];
    let mut leaves_in_subtree = vec![false; n];
    // Parents via the same stack walk as sklearn (the order does not matter for parents).
    let mut stack = vec![(0usize, usize::MAX)];
    while let Some((i, p)) = stack.pop() {
        parent[i] = p;
        match tree.nodes[i].split {
            None => leaves_in_subtree[i] = true,
            Some(s) => {
                stack.push((s.left, i));
                stack.push((s.right, i));
            }
        }
    }
    let mut n_leaves = vec![0usize; n];
    let mut r_branch = vec![0f64; n];
    for leaf in 0..n {
        if !leaves_in_subtree[leaf] {
            continue;
        }
        r_branch[leaf] = r_node[leaf];
        let cur = r_node[leaf];
        let mut i = leaf;
        while i != 0 {
            let p = parent[i];
            r_branch[p] += cur;
            n_leaves[p] += 1;
            i = p;
        }
    }
    let mut candidate: Vec<bool> = leaves_in_subtree.iter().map(|&l| !l).collect();
    let mut in_subtree = vec![true; n];
    let mut alphas = Vec::new();
    while candidate[0] {
        let mut effective = f64::MAX;
        let mut pruned = 0usize;
        for i in 0..n {
            if !candidate[i] {
                continue;
            }
            let a = (r_node[i] - r_branch[i]) / (n_leaves[i] as f64 - 1.0);
            if a < effective {
                effective = a;
                pruned = i;
            }
        }
        if ccp_alpha < effective {
            break;
        }
        alphas.push(effective);
        let mut st = vec![pruned];
        while let Some(i) = st.pop() {
            if !in_subtree[i] {
                continue;
            }
            candidate[i] = false;
            leaves_in_subtree[i] = false;
            in_subtree[i] = false;
            if let Some(s) = tree.nodes[i].split {
                st.push(s.left);
                st.push(s.right);
            }
        }
        leaves_in_subtree[pruned] = true;
        in_subtree[pruned] = true;
        let n_pruned_leaves = n_leaves[pruned] - 1;
        n_leaves[pruned] = 0;
        let r_diff = r_node[pruned] - r_branch[pruned];
        r_branch[pruned] = r_node[pruned];
        let mut i = parent[pruned];
        while i != usize::MAX {
            n_leaves[i] -= n_pruned_leaves;
            r_branch[i] += r_diff;
            i = parent[i];
        }
    }
    (leaves_in_subtree, alphas)
}

/// Prunes `tree` with `ccp_alpha` (sklearn's meaning) and re-numbers the result in pre-order.
/// `ccp_alpha = 0` removes only branches whose effective alpha is `<= 0` — like sklearn,
/// [`super::cart::fit`] calls this only for `ccp_alpha > 0`.
pub fn prune(tree: &CartTree, ccp_alpha: f64) -> CartTree {
    let (leaf, _) = pruned_leaves(tree, ccp_alpha);
    let mut nodes: Vec<CartNode> = Vec::new();
    // (original id, parent new id, is_left)
    let mut stack = vec![(0usize, usize::MAX, false)];
    while let Some((orig, par, is_left)) = stack.pop() {
        let id = nodes.len();
        let mut nd = tree.nodes[orig].clone();
        if par != usize::MAX {
            if let Some(ps) = nodes[par].split.as_mut() {
                if is_left {
                    ps.left = id;
                } else {
                    ps.right = id;
                }
            }
        }
        let children = if leaf[orig] {
            None
        } else {
            nd.split.map(|s| (s.left, s.right))
        };
        if leaf[orig] {
            nd.split = None;
        }
        nodes.push(nd);
        if let Some((l, r)) = children {
            stack.push((r, id, false));
            stack.push((l, id, true));
        }
    }
    CartTree {
        nodes,
        n_features: tree.n_features,
    }
}

/// The effective alphas of sklearn's `cost_complexity_pruning_path` (without the leading 0):
/// the alpha at which each successive weakest branch is pruned, up to the root.
pub fn pruning_path(tree: &CartTree) -> Vec<f64> {
    pruned_leaves(tree, f64::MAX).1
}
