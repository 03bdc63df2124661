//! Interpretation of trees and predictions.
