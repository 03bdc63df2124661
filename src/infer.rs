//! The Bayesian posterior over goals (paper eq. 1) and GRIT-no-DT.
