//! Evaluation: metrics per fraction observed, tables and plots.
