//! CART decision trees for binary classification, mirroring scikit-learn's
//! `DecisionTreeClassifier` (version 1.9.1, dense data, `splitter='best'`) closely enough to
//! reproduce its trees node for node.
//!
//! What is mirrored (see `rust-implementation.md` §3 of the project notes):
//!
//! - X is cast to `f32` before fitting; thresholds are midpoints `a/2.0 + b/2.0` of
//!   consecutive distinct `f32` values widened to `f64`; values closer than
//!   [`FEATURE_THRESHOLD`] are the same split candidate, a feature whose range is within it is
//!   constant.
//! - The criterion (entropy with `ln(x)/ln(2)`, or Gini) is evaluated exactly as sklearn's
//!   `Criterion` does, including the update direction (forward from the current position, or
//!   reset to "all left" and subtract from the end, whichever is shorter), the order in which
//!   sample weights are summed (sklearn's introsort of the sample indices, its in-place
//!   partition after a split), and the children's impurity inherited from the parent's split.
//! - The leaf rule: depth, `min_samples_split` (effectively `max(min_samples_split,
//!   2·min_samples_leaf)`), and `impurity <= f64::EPSILON`.
//! - The feature visiting order: in [`FeatureOrder::SklearnCompat`] mode the Fisher–Yates draws
//!   of sklearn's xorshift `our_rand_r` from a given splitter seed, with the known-constant
//!   bookkeeping persisting across nodes; the first strictly better split wins. In
//!   [`FeatureOrder::Deterministic`] mode (the default) features are visited in index order, so
//!   the lowest feature index wins exact ties (the reference's ties depend on sklearn's random
//!   draws: Q7). `SklearnCompat` is a library option for replaying sklearn's trees; the CLI
//!   always trains in `Deterministic` mode.
//! - Nodes are numbered in pre-order (left = `x <= t` before right = `x > t`).
//!
//! Routing convention of the fitted [`CartTree`]: sklearn's, `(x as f32) as f64 <= t` → left
//! ([`CartTree::apply`]). The GRIT trees built from it ([`crate::tree::Tree`]) route with
//! `x > t` in `f64` (see [`crate::tree::likelihood`]).

use super::TreeError;

/// Values closer than this are not split apart (sklearn's `FEATURE_THRESHOLD`).
pub const FEATURE_THRESHOLD: f64 = 1e-7;

/// Splitter seed sklearn derives from `random_state=0`
/// (`RandomState(0).randint(0, 2**31 - 1)`).
pub const SKLEARN_SEED_RANDOM_STATE_0: u32 = 209_652_396;

/// The impurity criterion.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Criterion {
    /// Shannon entropy in bits, computed as sklearn does (`ln(x)/ln(2)`).
    Entropy,
    /// Gini impurity.
    Gini,
}

/// Sample weighting by class.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ClassWeight {
    /// All classes weigh 1 (times any given sample weights).
    None,
    /// sklearn's `class_weight='balanced'`: `w = n / (2 · count(class))`.
    Balanced,
}

/// The order in which features are tried at each node (which decides exact ties).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case", tag = "mode")]
pub enum FeatureOrder {
    /// Replays sklearn's random feature permutation from its splitter seed (the
    /// `rand_r_state` that sklearn draws as `random_state.randint(0, 2**31 - 1)`; see
    /// [`SKLEARN_SEED_RANDOM_STATE_0`]).
    SklearnCompat {
        /// The splitter seed.
        seed: u32,
    },
    /// Features in index order; the lowest feature index wins exact ties.
    Deterministic,
}

/// Unchecked CART hyper-parameters: a consuming builder in the linfa style, validated by
/// [`TreeParams::check`].
///
/// ```
/// use grit_sumo::tree::cart::{TreeParams, Criterion};
/// let p = TreeParams::new().criterion(Criterion::Entropy).max_depth(Some(7)).check().unwrap();
/// assert_eq!(p.max_depth(), Some(7));
/// assert!(TreeParams::new().min_samples_leaf(0).check().is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TreeParams {
    criterion: Criterion,
    class_weight: ClassWeight,
    max_depth: Option<usize>,
    min_samples_leaf: usize,
    min_samples_split: usize,
    ccp_alpha: f64,
    feature_order: FeatureOrder,
}

/// Checked CART hyper-parameters (only obtainable through [`TreeParams::check`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ValidTreeParams(TreeParams);

impl Default for TreeParams {
    fn default() -> Self {
        Self::new()
    }
}

impl TreeParams {
    /// GRIT's defaults: entropy, balanced class weights, max depth 7, min_samples_leaf 1,
    /// min_samples_split 2, no pruning, deterministic feature order.
    pub fn new() -> Self {
        TreeParams {
            criterion: Criterion::Entropy,
            class_weight: ClassWeight::Balanced,
            max_depth: Some(7),
            min_samples_leaf: 1,
            min_samples_split: 2,
            ccp_alpha: 0.0,
            feature_order: FeatureOrder::Deterministic,
        }
    }
    /// Sets the criterion.
    pub fn criterion(mut self, c: Criterion) -> Self {
        self.criterion = c;
        self
    }
    /// Sets the class weighting.
    pub fn class_weight(mut self, w: ClassWeight) -> Self {
        self.class_weight = w;
        self
    }
    /// Sets the maximum depth (`None` = unlimited).
    pub fn max_depth(mut self, d: Option<usize>) -> Self {
        self.max_depth = d;
        self
    }
    /// Sets the minimum number of samples in a leaf (≥ 1).
    pub fn min_samples_leaf(mut self, n: usize) -> Self {
        self.min_samples_leaf = n;
        self
    }
    /// Sets the minimum number of samples to split a node (≥ 2).
    pub fn min_samples_split(mut self, n: usize) -> Self {
        self.min_samples_split = n;
        self
    }
    /// Sets the minimal cost-complexity pruning parameter (≥ 0, sklearn's meaning).
    pub fn ccp_alpha(mut self, a: f64) -> Self {
        self.ccp_alpha = a;
        self
    }
    /// Sets the feature visiting order.
    pub fn feature_order(mut self, o: FeatureOrder) -> Self {
        self.feature_order = o;
        self
    }
    /// Validates the parameters.
    pub fn check(self) -> Result<ValidTreeParams, TreeError> {
        if self.min_samples_leaf < 1 {
            return Err(TreeError::Param("min_samples_leaf must be at least 1".into()));
        }
        if self.min_samples_split < 2 {
            return Err(TreeError::Param("min_samples_split must be at least 2".into()));
        }
        if self.max_depth == Some(0) {
            return Err(TreeError::Param(
                "max_depth must be at least 1 (or unlimited)".into(),
            ));
        }
        if !(self.ccp_alpha.is_finite() && self.ccp_alpha >= 0.0) {
            return Err(TreeError::Param(format!(
                "ccp_alpha must be finite and non-negative, got {}",
                self.ccp_alpha
            )));
        }
        Ok(ValidTreeParams(self))
    }
}

impl ValidTreeParams {
    /// The criterion.
    pub fn criterion(&self) -> Criterion {
        self.0.criterion
    }
    /// The class weighting.
    pub fn class_weight(&self) -> ClassWeight {
        self.0.class_weight
    }
    /// The maximum depth.
    pub fn max_depth(&self) -> Option<usize> {
        self.0.max_depth
    }
    /// Minimum samples per leaf.
    pub fn min_samples_leaf(&self) -> usize {
        self.0.min_samples_leaf
    }
    /// Minimum samples to split, as given (sklearn uses `max(this, 2·min_samples_leaf)`).
    pub fn min_samples_split(&self) -> usize {
        self.0.min_samples_split
    }
    /// The pruning parameter.
    pub fn ccp_alpha(&self) -> f64 {
        self.0.ccp_alpha
    }
    /// The feature order.
    pub fn feature_order(&self) -> FeatureOrder {
        self.0.feature_order
    }
    /// The unchecked parameters (to modify and re-check).
    pub fn unchecked(&self) -> TreeParams {
        self.0
    }
}

/// The split of an internal [`CartNode`] (sklearn's convention).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CartSplit {
    /// Feature index.
    pub feature: usize,
    /// Threshold: left iff `(x as f32) as f64 <= threshold`.
    pub threshold: f64,
    /// Left child (`x <= t`).
    pub left: usize,
    /// Right child (`x > t`).
    pub right: usize,
}

/// A node of a fitted CART tree, with sklearn's `tree_` arrays as fields.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CartNode {
    /// The split, `None` for a leaf.
    pub split: Option<CartSplit>,
    /// Samples (with non-zero weight) reaching the node (`n_node_samples`).
    pub n_node_samples: usize,
    /// Their total weight (`weighted_n_node_samples`).
    pub weighted_n_node_samples: f64,
    /// The impurity (inherited from the parent's split computation, as sklearn stores it).
    pub impurity: f64,
    /// Weighted class sums `[class 0 (false), class 1 (true)]`; sklearn's `value` is these
    /// divided by `weighted_n_node_samples`.
    pub class_weight_sums: [f64; 2],
    /// Depth (root = 0).
    pub depth: usize,
}

/// A fitted CART tree; `nodes[0]` is the root, nodes in pre-order.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CartTree {
    /// The nodes.
    pub nodes: Vec<CartNode>,
    /// Number of features of the training data.
    pub n_features: usize,
}

impl CartTree {
    /// The leaf reached by `x` under sklearn's routing (`(x as f32) as f64 <= t` → left).
    pub fn apply(&self, x: &[f64]) -> usize {
        let mut i = 0;
        while let Some(s) = self.nodes[i].split {
            i = if (x[s.feature] as f32) as f64 <= s.threshold {
                s.left
            } else {
                s.right
            };
        }
        i
    }

    /// The number of leaves.
    pub fn n_leaves(&self) -> usize {
        self.nodes.iter().filter(|n| n.split.is_none()).count()
    }

    /// The maximum depth of a node.
    pub fn depth(&self) -> usize {
        self.nodes.iter().map(|n| n.depth).max().unwrap_or(0)
    }

    /// sklearn's `value` of a node: weighted class fractions.
    pub fn value(&self, node: usize) -> [f64; 2] {
        let n = &self.nodes[node];
        [
            n.class_weight_sums[0] / n.weighted_n_node_samples,
            n.class_weight_sums[1] / n.weighted_n_node_samples,
        ]
    }
}

/// Balanced class weights as sklearn computes them: `n / (2 · count(class))` per sample.
/// A class that is absent gets no weight entry (it has no samples).
pub fn balanced_weights(y: &[bool]) -> Vec<f64> {
    let n = y.len() as f64;
    let pos = y.iter().filter(|&&b| b).count() as f64;
    let neg = y.len() as f64 - pos;
    let w_pos = n / (2.0 * pos);
    let w_neg = n / (2.0 * neg);
    y.iter().map(|&b| if b { w_pos } else { w_neg }).collect()
}

/// sklearn's `log`: `ln(x) / ln(2)`.
#[inline]
fn sk_log(x: f64) -> f64 {
    x.ln() / std::f64::consts::LN_2
}

// ---------------------------------------------------------------------------------------------
// sklearn's introsort (3-way partition) of values with their sample indices.

#[inline]
fn swap(v: &mut [f32], s: &mut [usize], i: usize, j: usize) {
    v.swap(i, j);
    s.swap(i, j);
}

fn median3(v: &[f32]) -> f32 {
    let n = v.len();
    let (a, b, c) = (v[0], v[n / 2], v[n - 1]);
    if a < b {
        if b < c {
            b
        } else if a < c {
            c
        } else {
            a
        }
    } else if b < c {
        if a < c {
            a
        } else {
            c
        }
    } else {
        b
    }
}

fn insertion_sort(v: &mut [f32], s: &mut [usize]) {
    for i in 1..v.len() {
        let tv = v[i];
        let ti = s[i];
        let mut j = i;
        while j > 0 && v[j - 1] > tv {
            v[j] = v[j - 1];
            s[j] = s[j - 1];
            j -= 1;
        }
        v[j] = tv;
        s[j] = ti;
    }
}

fn sift_down(v: &mut [f32], s: &mut [usize], start: usize, end: usize) {
    let mut root = start;
    loop {
        let child = root * 2 + 1;
        let mut maxind = root;
        if child < end && v[maxind] < v[child] {
            maxind = child;
        }
        if child + 1 < end && v[maxind] < v[child + 1] {
            maxind = child + 1;
        }
        if maxind == root {
            break;
        }
        swap(v, s, root, maxind);
        root = maxind;
    }
}

fn heapsort(v: &mut [f32], s: &mut [usize]) {
    let n = v.len();
    if n < 2 {
        return;
    }
    let mut start = (n - 2) / 2;
    loop {
        sift_down(v, s, start, n);
        if start == 0 {
            break;
        }
        start -= 1;
    }
    let mut end = n - 1;
    while end > 0 {
        swap(v, s, 0, end);
        sift_down(v, s, 0, end);
        end -= 1;
    }
}

fn introsort_3way(mut v: &mut [f32], mut s: &mut [usize], mut maxd: i64) {
    while v.len() > 15 {
        if maxd <= 0 {
            heapsort(v, s);
            return;
        }
        maxd -= 1;
        let pivot = median3(v);
        let (mut i, mut l, mut r) = (0usize, 0usize, v.len());
        while i < r {
            if v[i] < pivot {
                swap(v, s, i, l);
                i += 1;
                l += 1;
            } else if v[i] > pivot {
                r -= 1;
                swap(v, s, i, r);
            } else {
                i += 1;
            }
        }
        let (vl, vr) = std::mem::take(&mut v).split_at_mut(r);
        let (sl, sr) = std::mem::take(&mut s).split_at_mut(r);
        introsort_3way(&mut vl[..l], &mut sl[..l], maxd);
        v = vr;
        s = sr;
    }
    insertion_sort(v, s);
}

/// sklearn's `simultaneous_sort(..., use_three_way_partition=True)`.
fn simultaneous_sort(v: &mut [f32], s: &mut [usize]) {
    let n = v.len();
    if n == 0 {
        return;
    }
    let maxd = 2 * ((n as f64).log2() as i64);
    introsort_3way(v, s, maxd);
}

// ---------------------------------------------------------------------------------------------
// sklearn's xorshift RNG.

const RAND_R_MAX: u32 = 0x7FFF_FFFF;

fn our_rand_r(seed: &mut u32) -> u32 {
    if *seed == 0 {
        *seed = 1;
    }
    *seed ^= *seed << 13;
    *seed ^= *seed >> 17;
    *seed ^= *seed << 5;
    *seed % (RAND_R_MAX.wrapping_add(1))
}

fn rand_int(low: usize, high: usize, state: &mut u32) -> usize {
    low + (our_rand_r(state) as usize) % (high - low)
}

// ---------------------------------------------------------------------------------------------
// The criterion, for two classes.

struct Crit {
    kind: Criterion,
    start: usize,
    end: usize,
    pos: usize,
    sum_total: [f64; 2],
    sum_left: [f64; 2],
    sum_right: [f64; 2],
    wn_node: f64,
    wn_left: f64,
    wn_right: f64,
    wn_samples: f64,
}

impl Crit {
    fn init(&mut self, samples: &[usize], y: &[u8], w: &[f64], start: usize, end: usize) {
        self.start = start;
        self.end = end;
        self.sum_total = [0.0; 2];
        self.wn_node = 0.0;
        for &i in &samples[start..end] {
            self.sum_total[y[i] as usize] += w[i];
            self.wn_node += w[i];
        }
        self.reset();
    }
    fn reset(&mut self) {
        self.pos = self.start;
        self.sum_left = [0.0; 2];
        self.sum_right = self.sum_total;
        self.wn_left = 0.0;
        self.wn_right = self.wn_node;
    }
    fn reverse_reset(&mut self) {
        self.pos = self.end;
        self.sum_right = [0.0; 2];
        self.sum_left = self.sum_total;
        self.wn_right = 0.0;
        self.wn_left = self.wn_node;
    }
    fn update(&mut self, new_pos: usize, samples: &[usize], y: &[u8], w: &[f64]) {
        let pos = self.pos;
        if new_pos - pos <= self.end - new_pos {
            for &i in &samples[pos..new_pos] {
                self.sum_left[y[i] as usize] += w[i];
                self.wn_left += w[i];
            }
        } else {
            self.reverse_reset();
            for p in (new_pos..self.end).rev() {
                let i = samples[p];
                self.sum_left[y[i] as usize] -= w[i];
                self.wn_left -= w[i];
            }
        }
        self.wn_right = self.wn_node - self.wn_left;
        for c in 0..2 {
            self.sum_right[c] = self.sum_total[c] - self.sum_left[c];
        }
        self.pos = new_pos;
    }
    fn impurity_of(&self, sums: &[f64; 2], wn: f64) -> f64 {
        match self.kind {
            Criterion::Entropy => {
                let mut e = 0.0;
                for &c in sums {
                    if c > 0.0 {
                        let p = c / wn;
                        e -= p * sk_log(p);
                    }
                }
                e
            }
            Criterion::Gini => {
                let mut sq = 0.0;
                for &c in sums {
                    sq += c * c;
                }
                1.0 - sq / (wn * wn)
            }
        }
    }
    fn node_impurity(&self) -> f64 {
        self.impurity_of(&self.sum_total, self.wn_node)
    }
    fn children_impurity(&self) -> (f64, f64) {
        (
            self.impurity_of(&self.sum_left, self.wn_left),
            self.impurity_of(&self.sum_right, self.wn_right),
        )
    }
    fn proxy(&self) -> f64 {
        let (il, ir) = self.children_impurity();
        -self.wn_right * ir - self.wn_left * il
    }
    fn improvement(&self, parent: f64, il: f64, ir: f64) -> f64 {
        (self.wn_node / self.wn_samples)
            * (parent - (self.wn_right / self.wn_node * ir) - (self.wn_left / self.wn_node * il))
    }
}

struct SplitRecord {
    feature: usize,
    pos: usize,
    threshold: f64,
    impurity_left: f64,
    impurity_right: f64,
    improvement: f64,
}

struct Splitter<'a> {
    /// Column-major f32 copy of X: `xf[f * n + i]`.
    xf: Vec<f32>,
    n: usize,
    y: &'a [u8],
    w: &'a [f64],
    samples: Vec<usize>,
    features: Vec<usize>,
    constant_features: Vec<usize>,
    feature_values: Vec<f32>,
    rand_state: u32,
    order: FeatureOrder,
    min_samples_leaf: usize,
    crit: Crit,
}

impl Splitter<'_> {
    #[inline]
    fn x(&self, i: usize, f: usize) -> f32 {
        self.xf[f * self.n + i]
    }

    fn sort_feature(&mut self, f: usize, start: usize, end: usize) {
        for p in start..end {
            self.feature_values[p] = self.xf[f * self.n + self.samples[p]];
        }
        simultaneous_sort(
            &mut self.feature_values[start..end],
            &mut self.samples[start..end],
        );
    }

    /// Evaluates all split positions of the (sorted) feature `f`; updates `best`.
    fn scan_feature(&mut self, f: usize, start: usize, end: usize, best: &mut (f64, SplitRecord)) {
        self.crit.reset();
        let mut p = start;
        while p < end {
            p += 1;
            while p < end
                && self.feature_values[p] as f64 <= self.feature_values[p - 1] as f64 + FEATURE_THRESHOLD
            {
                p += 1;
            }
            let p_prev = p - 1;
            if p == end {
                continue;
            }
            if p - start < self.min_samples_leaf || end - p < self.min_samples_leaf {
                continue;
            }
            self.crit.update(p, &self.samples, self.y, self.w);
            let proxy = self.crit.proxy();
            if proxy > best.0 {
                best.0 = proxy;
                best.1.feature = f;
                best.1.pos = p;
                best.1.threshold =
                    self.feature_values[p_prev] as f64 / 2.0 + self.feature_values[p] as f64 / 2.0;
            }
        }
    }

    fn is_constant(&self, start: usize, end: usize) -> bool {
        self.feature_values[end - 1] as f64 <= self.feature_values[start] as f64 + FEATURE_THRESHOLD
    }

    /// sklearn's `node_split_best`; `n_constant` is the parent's known-constant count in and
    /// this node's total out.
    fn node_split(&mut self, start: usize, end: usize, impurity: f64, n_constant: &mut usize) -> SplitRecord {
        let n_features = self.features.len();
        let mut best = (
            f64::NEG_INFINITY,
            SplitRecord {
                feature: 0,
                pos: end,
                threshold: 0.0,
                impurity_left: f64::INFINITY,
                impurity_right: f64::INFINITY,
                improvement: f64::NEG_INFINITY,
            },
        );
        let n_known_constants = *n_constant;
        let mut n_total_constants = n_known_constants;
        match self.order {
            FeatureOrder::SklearnCompat { .. } => {
                let max_features = n_features;
                let mut f_i = n_features;
                let mut n_visited = 0usize;
                let mut n_found_constants = 0usize;
                let mut n_drawn_constants = 0usize;
                while f_i > n_total_constants
                    && (n_visited < max_features || n_visited <= n_found_constants + n_drawn_constants)
                {
                    n_visited += 1;
                    let mut f_j = rand_int(n_drawn_constants, f_i - n_found_constants, &mut self.rand_state);
                    if f_j < n_known_constants {
                        self.features.swap(n_drawn_constants, f_j);
                        n_drawn_constants += 1;
                        continue;
                    }
                    f_j += n_found_constants;
                    let f = self.features[f_j];
                    self.sort_feature(f, start, end);
                    if self.is_constant(start, end) {
                        self.features.swap(f_j, n_total_constants);
                        n_found_constants += 1;
                        n_total_constants += 1;
                        continue;
                    }
                    f_i -= 1;
                    self.features.swap(f_i, f_j);
                    self.scan_feature(f, start, end, &mut best);
                }
                // Keep the known constants in their original order; record the new ones.
                self.features[..n_known_constants]
                    .copy_from_slice(&self.constant_features[..n_known_constants]);
                let (k, t) = (n_known_constants, n_total_constants);
                let newly: Vec<usize> = self.features[k..t].to_vec();
                self.constant_features[k..t].copy_from_slice(&newly);
            }
            FeatureOrder::Deterministic => {
                for f in 0..n_features {
                    self.sort_feature(f, start, end);
                    if self.is_constant(start, end) {
                        continue;
                    }
                    self.scan_feature(f, start, end, &mut best);
                }
            }
        }
        let mut rec = best.1;
        if rec.pos < end {
            // sklearn's partition_samples_final.
            let (mut ps, mut pe) = (start, end);
            while ps < pe {
                if self.x(self.samples[ps], rec.feature) as f64 <= rec.threshold {
                    ps += 1;
                } else {
                    pe -= 1;
                    self.samples.swap(ps, pe);
                }
            }
            self.crit.reset();
            self.crit.update(rec.pos, &self.samples, self.y, self.w);
            let (il, ir) = self.crit.children_impurity();
            rec.impurity_left = il;
            rec.impurity_right = ir;
            rec.improvement = self.crit.improvement(impurity, il, ir);
        }
        *n_constant = n_total_constants;
        rec
    }
}

/// Fits a CART tree to `x` (row-major, `n_features` columns), labels `y` and optional sample
/// weights (multiplied with the class weights of `params`). Applies minimal cost-complexity
/// pruning when `params.ccp_alpha() > 0`, as sklearn's `fit` does.
///
/// Errors: wrong lengths, non-finite values or values beyond the `f32` range in `x`, negative
/// or non-finite weights, no sample with positive weight.
pub fn fit(
    x: &[f64],
    n_features: usize,
    y: &[bool],
    sample_weight: Option<&[f64]>,
    params: &ValidTreeParams,
) -> Result<CartTree, TreeError> {
    let n = y.len();
    if n_features == 0 {
        return Err(TreeError::Data("no features".into()));
    }
    if x.len() != n * n_features {
        return Err(TreeError::Data(format!(
            "X has {} values, expected {} samples × {} features",
            x.len(),
            n,
            n_features
        )));
    }
    if n == 0 {
        return Err(TreeError::Data("no samples".into()));
    }
    let mut xf = vec![0f32; n * n_features];
    for i in 0..n {
        for f in 0..n_features {
            let v = x[i * n_features + f];
            if !v.is_finite() || (v as f32).is_infinite() {
                return Err(TreeError::Data(format!(
                    "sample {i} feature {f}: value {v:e} is not finite in float32"
                )));
            }
            xf[f * n + i] = v as f32;
        }
    }
    let mut w: Vec<f64> = match params.class_weight() {
        ClassWeight::None => vec![1.0; n],
        ClassWeight::Balanced => balanced_weights(y),
    };
    if let Some(sw) = sample_weight {
        if sw.len() != n {
            return Err(TreeError::Data(format!(
                "{} sample weights for {} samples",
                sw.len(),
                n
            )));
        }
        for (i, (wi, &s)) in w.iter_mut().zip(sw).enumerate() {
            if !(s.is_finite() && s >= 0.0) {
                return Err(TreeError::Data(format!(
                    "sample {i}: weight {s} is negative or not finite"
                )));
            }
            *wi *= s;
        }
    }
    let yb: Vec<u8> = y.iter().map(|&b| b as u8).collect();
    let mut samples = Vec::with_capacity(n);
    let mut wn_samples = 0.0;
    for (i, &wi) in w.iter().enumerate() {
        if wi != 0.0 {
            samples.push(i);
        }
        wn_samples += wi;
    }
    if samples.is_empty() {
        return Err(TreeError::Data("no sample has a positive weight".into()));
    }
    let n_used = samples.len();
    let seed = match params.feature_order() {
        FeatureOrder::SklearnCompat { seed } => seed,
        FeatureOrder::Deterministic => 0,
    };
    let mut sp = Splitter {
        xf,
        n,
        y: &yb,
        w: &w,
        samples,
        features: (0..n_features).collect(),
        constant_features: vec![0; n_features],
        feature_values: vec![0f32; n_used],
        rand_state: seed,
        order: params.feature_order(),
        min_samples_leaf: params.min_samples_leaf(),
        crit: Crit {
            kind: params.criterion(),
            start: 0,
            end: 0,
            pos: 0,
            sum_total: [0.0; 2],
            sum_left: [0.0; 2],
            sum_right: [0.0; 2],
            wn_node: 0.0,
            wn_left: 0.0,
            wn_right: 0.0,
            wn_samples,
        },
    };
    let max_depth = params.max_depth().unwrap_or(i32::MAX as usize);
    let msl = params.min_samples_leaf();
    let min_split = params.min_samples_split().max(2 * msl);

    struct Rec {
        start: usize,
        end: usize,
        depth: usize,
        parent: Option<(usize, bool)>,
        impurity: f64,
        n_constant: usize,
    }
    let mut nodes: Vec<CartNode> = Vec::new();
    let mut stack = vec![Rec {
        start: 0,
        end: n_used,
        depth: 0,
        parent: None,
        impurity: f64::INFINITY,
        n_constant: 0,
    }];
    let mut first = true;
    while let Some(r) = stack.pop() {
        let n_node = r.end - r.start;
        sp.crit.init(&sp.samples, sp.y, sp.w, r.start, r.end);
        let wn_node = sp.crit.wn_node;
        let sums = sp.crit.sum_total;
        let mut impurity = r.impurity;
        let mut is_leaf = r.depth >= max_depth || n_node < min_split || n_node < 2 * msl;
        if first {
            impurity = sp.crit.node_impurity();
            first = false;
        }
        is_leaf = is_leaf || impurity <= f64::EPSILON;
        let mut n_constant = r.n_constant;
        let mut split = None;
        if !is_leaf {
            let s = sp.node_split(r.start, r.end, impurity, &mut n_constant);
            is_leaf = s.pos >= r.end || s.improvement + f64::EPSILON < 0.0;
            if !is_leaf {
                split = Some(s);
            }
        }
        let id = nodes.len();
        if let Some((p, is_left)) = r.parent {
            if let Some(ps) = nodes[p].split.as_mut() {
                if is_left {
                    ps.left = id;
                } else {
                    ps.right = id;
                }
            }
        }
        nodes.push(CartNode {
            split: split.as_ref().map(|s| CartSplit {
                feature: s.feature,
                threshold: s.threshold,
                left: usize::MAX,
                right: usize::MAX,
            }),
            n_node_samples: n_node,
            weighted_n_node_samples: wn_node,
            impurity,
            class_weight_sums: sums,
            depth: r.depth,
        });
        if let Some(s) = split {
            stack.push(Rec {
                start: s.pos,
                end: r.end,
                depth: r.depth + 1,
                parent: Some((id, false)),
                impurity: s.impurity_right,
                n_constant,
            });
            stack.push(Rec {
                start: r.start,
                end: s.pos,
                depth: r.depth + 1,
                parent: Some((id, true)),
                impurity: s.impurity_left,
                n_constant,
            });
        }
    }
    let tree = CartTree { nodes, n_features };
    if params.ccp_alpha() > 0.0 {
        Ok(super::prune::prune(&tree, params.ccp_alpha()))
    } else {
        Ok(tree)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rand_r_matches_xorshift_by_hand() {
        // 1 << 13 = 8192; 8193 >> 17 = 0; 8193 ^ (8193 << 5) = 8193 ^ 262176 = 270369.
        let mut s = 1u32;
        assert_eq!(our_rand_r(&mut s), 270369);
        // A zero seed is replaced by 1, as sklearn's DEFAULT_SEED.
        let mut z = 0u32;
        assert_eq!(our_rand_r(&mut z), 270369);
    }

    #[test]
    fn sort_sorts_values_with_indices() {
        let mut v: Vec<f32> = (0..100).map(|i| ((i * 37) % 23) as f32).collect();
        let mut s: Vec<usize> = (0..100).collect();
        let orig = v.clone();
        simultaneous_sort(&mut v, &mut s);
        assert!(v.windows(2).all(|w| w[0] <= w[1]));
        for (k, &i) in s.iter().enumerate() {
            assert_eq!(orig[i], v[k]);
        }
        let mut h = orig.clone();
        let mut hs: Vec<usize> = (0..100).collect();
        heapsort(&mut h, &mut hs);
        assert_eq!(h, v);
    }

    #[test]
    fn perfect_split_on_one_feature() {
        // Feature 1 separates the classes at 0.5; feature 0 is noise.
        let x = vec![0.3, 0.0, 0.1, 0.0, 0.9, 1.0, 0.5, 1.0, 0.2, 1.0];
        let y = vec![false, false, true, true, true];
        let p = TreeParams::new().check().unwrap();
        let t = fit(&x, 2, &y, None, &p).unwrap();
        assert_eq!(t.nodes.len(), 3);
        let s = t.nodes[0].split.unwrap();
        assert_eq!(s.feature, 1);
        assert_eq!(s.threshold, 0.5);
        assert_eq!((s.left, s.right), (1, 2));
        assert_eq!(t.nodes[1].n_node_samples, 2);
        assert_eq!(t.nodes[2].n_node_samples, 3);
        // Balanced weights: 5/(2·2) = 1.25 for negatives, 5/(2·3) for positives; root entropy 1 bit.
        assert!((t.nodes[0].impurity - 1.0).abs() < 1e-15);
        assert_eq!(t.nodes[1].class_weight_sums, [2.5, 0.0]);
    }

    #[test]
    fn rejects_nan_and_bad_params() {
        let p = TreeParams::new().check().unwrap();
        assert!(fit(&[f64::NAN, 1.0], 1, &[true, false], None, &p).is_err());
        assert!(fit(&[1e300, 1.0], 1, &[true, false], None, &p).is_err());
        assert!(fit(&[1.0], 1, &[true, false], None, &p).is_err());
        assert!(TreeParams::new().ccp_alpha(-1.0).check().is_err());
        assert!(TreeParams::new().min_samples_split(1).check().is_err());
        assert!(TreeParams::new().max_depth(Some(0)).check().is_err());
    }
}
